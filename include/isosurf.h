/*
 * isosurf.h - the public API of libisosurf, the only header users include.
 *
 * isosurf turns a 3-D scalar field sampled on a regular grid into a triangle
 * mesh of the level set f = level.
 *
 * Conventions shared by every entry point:
 *   - Grid: dims = {nx, ny, nz}; x varies fastest in memory. Sample (i, j, k)
 *     sits at the world point origin + (i*sx, j*sy, k*sz). All mesh
 *     coordinates are world coordinates.
 *   - Inside is f >= level. Triangles wind counter-clockwise seen from outside
 *     (the f < level side); normals point outward, along -grad f. The INVERT
 *     flag swaps the sides. NaN samples count as outside.
 *   - Errors: every fallible call returns an isosurf_status (ISOSURF_OK = 0)
 *     and, when `err` is not NULL, fills it with a message that names the
 *     file, the field and the value.
 *   - Memory: every call that allocates takes an optional allocator; NULL
 *     means the default allocator (malloc/free, and direct mappings for
 *     large blocks: isosurf_allocator). Each object has one *_free.
 *   - Threads: every entry point is reentrant and may be called from several
 *     threads at once on different outputs. The one process-wide state is
 *     the default allocator's cache of freed mappings, which is thread safe
 *     (isosurf_set_mapping_cache).
 *
 * Index of the entry points, by section:
 *
 *   Version, status, allocator
 *     isosurf_version                   the runtime version string
 *     isosurf_status_name               a status's short name
 *     isosurf_set_mapping_cache         limit (0: off) the cache of freed mappings
 *     isosurf_release_cached_memory     unmap every cached mapping now
 *     isosurf_memory_budget_init        an allocator that keeps a limit
 *   Volume view
 *     isosurf_dtype_size                bytes per sample of a dtype
 *     isosurf_dtype_name                "u8", "f32", ...
 *     isosurf_dtype_parse               a dtype from its name
 *     isosurf_volume_init               a contiguous view with default geometry
 *     isosurf_volume_validate           check a view
 *     isosurf_volume_sample             the physical value of one sample
 *     isosurf_volume_data_alloc         zeroed library-owned samples
 *     isosurf_volume_data_free          free them
 *   Mesh
 *     isosurf_mesh_alloc                a mesh's arrays for given counts
 *     isosurf_mesh_free                 free them
 *   Extraction
 *     isosurf_method_name               "mc", "mc33", "sn", "mt", "dc", "mdc"
 *     isosurf_method_parse              a method from its name
 *     isosurf_extract                   the level set as a mesh (docs/methods.md)
 *     isosurf_extract_estimate_memory   what isosurf_extract will allocate
 *     isosurf_volume_index_build        per-block min/max for repeated extraction
 *     isosurf_volume_index_range        the smallest and largest sample
 *     isosurf_volume_index_bytes        the index's size
 *     isosurf_volume_index_free         free it
 *     isosurf_extractor_new             one volume, indexed once, many levels
 *     isosurf_extractor_extract         its mesh at one level
 *     isosurf_extractor_extract_with    the same with other options
 *     isosurf_extractor_range           its sample range
 *     isosurf_extractor_free            free it
 *   Analysis
 *     isosurf_mesh_check                topology, area, volume, bounding box
 *     isosurf_mesh_check_part           the same for a piece of a split mesh
 *     isosurf_mesh_triangle_terms       the check's area and volume terms
 *     isosurf_mesh_report_finish        closed, euler, genus from the counts
 *     isosurf_volume_stats_compute      count, min, max, mean of a volume
 *     isosurf_volume_histogram          a histogram of physical values
 *     isosurf_otsu_levels               isovalues by multi-level Otsu
 *   World coordinates
 *     isosurf_volume_world_affine       the index-to-world 4x4 matrix
 *     isosurf_mesh_to_world             map a mesh into the scanner's world
 *     isosurf_world_map_init            the same map, for parts of a mesh
 *     isosurf_world_map_apply           apply it to vertex and triangle ranges
 *     isosurf_space_name                "RAS", "LPS", "other", "unknown"
 *   Mesh processing
 *     isosurf_mesh_compute_normals      area-weighted vertex normals
 *     isosurf_mesh_add_volume_attribute a second volume sampled at the vertices
 *     isosurf_mesh_smooth               Taubin or Laplacian smoothing
 *     isosurf_mesh_weld                 merge vertices within a tolerance
 *     isosurf_mesh_remove_degenerate    drop degenerate and duplicate triangles
 *     isosurf_mesh_orient               consistent, outward winding
 *     isosurf_mesh_filter_components    drop small or all but the largest parts
 *     isosurf_mesh_decimate             quadric-error edge collapse
 *     isosurf_mesh_self_intersections   count intersecting triangle pairs
 *   Synthetic fields
 *     isosurf_field_parse               a field kind from its name
 *     isosurf_field_get_info            a field's analytic facts
 *     isosurf_field_generate            sample a field on an n^3 grid
 *     isosurf_field_eval                a field's exact value and gradient
 *   Volume pre-processing
 *     isosurf_volume_gaussian           Gaussian blur in voxels (--presmooth)
 *     isosurf_volume_fill_holes         fill cavities at a level (--fill-holes)
 *   Volume files
 *     isosurf_read_volume               raw, NRRD, NIfTI, NumPy, MetaImage, VTK,
 *                                       TIFF, DICOM
 *     isosurf_write_volume              raw, NRRD, NIfTI, NumPy, MetaImage
 *     isosurf_write_volume_level        the same, with the level stored (NRRD)
 *     isosurf_read_volume_level         the level a NRRD file stores
 *   Mesh files
 *     isosurf_mesh_format_from_path     a mesh format from an extension
 *     isosurf_mesh_format_name          "stl", "obj", "ply", ...
 *     isosurf_write_mesh                STL, OBJ, PLY, GLB, VTP, GIfTI, OFF, VTK
 *     isosurf_mesh_stream_open          a PLY written while the mesh is extracted
 *     isosurf_mesh_stream_begin         its writer starts on a mesh
 *     isosurf_mesh_stream_ready         vertex and triangle ranges are final
 *     isosurf_mesh_stream_abandon       stop using the mesh
 *     isosurf_mesh_stream_hooks         the hooks for isosurf_extract_options
 *     isosurf_mesh_stream_commit        wait, sync, rename into place
 *     isosurf_mesh_stream_abort         discard the file
 *     isosurf_read_mesh                 STL, OBJ, PLY, OFF, VTK
 *   Label maps
 *     isosurf_extract_labels            every interface of a label volume
 *     isosurf_label_mesh_free           free a label mesh
 *     isosurf_label_surface             one label's closed surface
 *     isosurf_label_surfaces            every label's, in one pass
 *     isosurf_write_label_mesh          a mesh with per-triangle label pairs
 *     isosurf_read_label_mesh           read one back
 *   Rendering
 *     isosurf_label_color               the palette color of a label
 *     isosurf_render                    a shaded RGB image of a mesh
 *     isosurf_image_free                free it
 *     isosurf_write_png                 write it as PNG
 *   Browser viewer
 *     isosurf_write_html_view           a self-contained WebGL page of a mesh
 *     isosurf_write_html_volume_view    a page of a volume with a live level slider
 *   Threads and small utilities
 *     isosurf_thread_count              the threads a `threads` option runs
 *     isosurf_format_bytes              a byte count for a message ("1.5 GiB")
 *   Extraction in parts (one mesh from many processes; docs/mpi.md)
 *     isosurf_part_planes               the planes a part's view must hold
 *     isosurf_extract_part              one range of z-layers of a larger grid
 *     isosurf_extract_part_estimate     its counts, without the mesh
 *     isosurf_read_volume_planes        some z-planes of a volume file
 *     isosurf_field_generate_planes     some z-planes of a synthetic field
 *     isosurf_ply_part_header           the PLY header of the whole mesh
 *     isosurf_ply_part_vertex_bytes     bytes per vertex record
 *     isosurf_ply_part_vertices         a part's vertex records
 *     isosurf_ply_part_faces            a part's face records, indices offset
 *   Volumes larger than memory (issue 26; docs/formats.md)
 *     isosurf_volume_source_open        a volume file read a range of planes at a time
 *     isosurf_volume_source_geometry    its whole grid (no samples)
 *     isosurf_volume_source_reader      its planes as an isosurf_plane_reader
 *     isosurf_volume_source_close       close it
 *     isosurf_volume_source_time_steps  a 4-D source's steps
 *     isosurf_volume_source_set_time    read another step
 *     isosurf_extract_planes            extract from a plane reader, slab by slab
 *     isosurf_list_datasets             the datasets of an HDF5 file
 *     isosurf_dataset_list_free         free that list
 *     isosurf_list_variables            the variables of a NetCDF file or Zarr store
 *     isosurf_variable_list_free        free that list
 *   Unstructured grids (tetrahedra, hexahedra, wedges, pyramids; docs/unstructured.md)
 *     isosurf_unstructured_validate     check ids, cell types, points and cell shapes
 *     isosurf_extract_unstructured      the level set of point values on such a grid
 *     isosurf_unstructured_sniff        is a file a .vtu, legacy VTK UNSTRUCTURED_GRID or .msh?
 *     isosurf_read_unstructured         read one, with its point and cell arrays
 *     isosurf_unstructured_find_array   an array by name (NULL: the first point scalar)
 *     isosurf_unstructured_cell_to_point  a cell array averaged to the points
 *     isosurf_unstructured_data_free    free what the reader returned
 */
#ifndef ISOSURF_H
#define ISOSURF_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------------ */
/* Version, status, allocator                                               */
/* ------------------------------------------------------------------------ */

#define ISOSURF_VERSION_MAJOR 0
#define ISOSURF_VERSION_MINOR 1
#define ISOSURF_VERSION_PATCH 0
/* The one place the version is written: CMake (cmake/version.cmake) and the
 * Python package (python/setup.py) read the three numbers above. */
#define ISOSURF__STRINGIFY(x) #x
#define ISOSURF__VERSION_TEXT(a, b, c)                                                       \
    ISOSURF__STRINGIFY(a) "." ISOSURF__STRINGIFY(b) "." ISOSURF__STRINGIFY(c)
#define ISOSURF_VERSION_STRING                                                               \
    ISOSURF__VERSION_TEXT(ISOSURF_VERSION_MAJOR, ISOSURF_VERSION_MINOR, ISOSURF_VERSION_PATCH)

/* The runtime version, "MAJOR.MINOR.PATCH". */
const char *isosurf_version(void);

/* Values are never renumbered; new ones are added at the end. */
typedef enum isosurf_status {
    ISOSURF_OK = 0,
    ISOSURF_ERR_INVALID_ARGUMENT = 1, /* the caller broke the contract */
    ISOSURF_ERR_NO_MEMORY = 2,        /* an allocation failed */
    ISOSURF_ERR_IO = 3,               /* open/read/write/rename failed */
    ISOSURF_ERR_FORMAT = 4,           /* a file is malformed or truncated */
    ISOSURF_ERR_UNSUPPORTED = 5,      /* valid but not supported (yet) */
    ISOSURF_ERR_TOO_LARGE = 6,        /* sizes overflow or exceed a limit */
    ISOSURF_ERR_CANCELLED = 7         /* the progress callback asked to stop */
} isosurf_status;

/* A short constant name for a status, e.g. "format error". */
const char *isosurf_status_name(isosurf_status status);

/* Caller-owned error record. `message` is always NUL-terminated. */
typedef struct isosurf_error {
    isosurf_status status;
    char message[512];
} isosurf_error;

/* Custom allocator. `alloc` returns NULL on failure; `free` accepts NULL.
 * Either function NULL, or the whole allocator pointer NULL, means the
 * library's default allocator: malloc/free for blocks under 2 MiB; larger
 * blocks are mapped directly (on Linux: 2 MiB-aligned anonymous mappings
 * offered as transparent huge pages), and a freed one is kept in the
 * process-wide mapping cache below for the next large block it fits. The
 * allocator must be thread safe when a call runs with several threads. */
typedef struct isosurf_allocator {
    void *(*alloc)(void *user, size_t size);
    void (*free)(void *user, void *ptr);
    void *user;
} isosurf_allocator;

/*
 * The mapping cache: the default allocator's freed large mappings, kept so
 * that a repeated extraction (a level slider, a loop) writes into pages
 * already faulted in instead of fresh ones the kernel must zero. It is the
 * library's only process-wide state: it holds memory the process no longer
 * uses, up to 64 mappings and a byte limit (1 GiB by default) in all; a
 * request takes the smallest kept mapping of its size to twice it.
 * A caller's own allocator never sees it. Both functions are thread safe
 * and may run while other threads allocate.
 *
 * isosurf_set_mapping_cache sets the byte limit (0: off, every freed large
 * block is unmapped at once; SIZE_MAX: only the 64 slots limit it), unmaps
 * kept mappings until the cache is within the new limit, and returns the
 * previous limit. isosurf_release_cached_memory unmaps every kept mapping
 * now (the limit stays) and returns the bytes given back. Builds without
 * the large mappings (other systems, sanitizer builds) have no cache: both
 * return 0 and do nothing.
 */
size_t isosurf_set_mapping_cache(size_t max_bytes);
size_t isosurf_release_cached_memory(void);

/*
 * A memory budget: an allocator over the default one that counts the bytes
 * it holds and refuses (returns NULL, so the call fails with NO_MEMORY) a
 * request that would take them past `limit`. Pass &budget.allocator to
 * every call of a pipeline (a mesh remembers its allocator, so the steps
 * after the extraction count too) to keep the whole pipeline within one
 * limit; afterwards `refused` says whether the budget was what failed.
 * Thread safe. The fields are read after the calls, not during them.
 */
typedef struct isosurf_memory_budget {
    isosurf_allocator allocator; /* hands out and takes back; user = the budget */
    size_t limit;                /* bytes it may hold at once; 0: no limit */
    size_t used;                 /* bytes held now */
    size_t peak;                 /* the most held at once */
    size_t refused;              /* the first refused request's size; 0: none */
    size_t refused_used;         /* bytes held when it was refused */
} isosurf_memory_budget;

void isosurf_memory_budget_init(isosurf_memory_budget *budget, size_t limit);

/* ------------------------------------------------------------------------ */
/* Volume view                                                              */
/* ------------------------------------------------------------------------ */

typedef enum isosurf_dtype {
    ISOSURF_U8 = 0,
    ISOSURF_I8 = 1,
    ISOSURF_U16 = 2,
    ISOSURF_I16 = 3,
    ISOSURF_U32 = 4,
    ISOSURF_I32 = 5,
    ISOSURF_F32 = 6,
    ISOSURF_F64 = 7
} isosurf_dtype;

#define ISOSURF_DTYPE_COUNT 8

/* Bytes per sample (1, 2, 4 or 8); 0 for an unknown value. */
size_t isosurf_dtype_size(isosurf_dtype dtype);
/* "u8", "i8", "u16", "i16", "u32", "i32", "f32", "f64"; "?" if unknown. */
const char *isosurf_dtype_name(isosurf_dtype dtype);
/* Parses the names above (also "uint8", "float32", "float", "double", ...).
 * Returns 1 on success, 0 if the name is unknown. */
int isosurf_dtype_parse(const char *name, isosurf_dtype *out);

/*
 * A view of samples the caller owns; nothing is copied. Samples are read in
 * their native type and in native byte order.
 *
 *   data     first sample, (0, 0, 0)
 *   strides  byte step between neighbours along x, y, z. All zero means
 *            contiguous with x fastest: {size, size*nx, size*nx*ny}. Strides
 *            may be negative (a flipped numpy view) but must not overlap.
 *   spacing  world distance between neighbouring samples; a zero component
 *            means 1. Must be finite and positive.
 *   origin   world position of sample (0, 0, 0).
 *   value_scale, value_offset
 *            the physical value of a sample is value_scale * raw + value_offset
 *            (NIfTI scl_slope/scl_inter, DICOM rescale). Levels, statistics and
 *            histograms are in physical values. value_scale 0 means 1.
 */
typedef struct isosurf_volume {
    const void *data;
    isosurf_dtype dtype;
    size_t dims[3];
    ptrdiff_t strides[3];
    double spacing[3];
    double origin[3];
    double value_scale;
    double value_offset;
} isosurf_volume;

/* Fills a contiguous view: default strides, spacing 1, origin 0, scale 1. */
void isosurf_volume_init(isosurf_volume *volume, const void *data, isosurf_dtype dtype,
                         size_t nx, size_t ny, size_t nz);

/* The grid geometry the library accepts (isosurf_volume_validate): world
 * coordinates at most ISOSURF_MAX_COORDINATE in magnitude, every spacing at
 * least ISOSURF_MIN_SPACING and at least 2^-20 of the largest coordinate, so
 * that vertices stay finite and distinct in the mesh's float32. */
#define ISOSURF_MAX_COORDINATE 1e30
#define ISOSURF_MIN_SPACING 1e-18

/* Checks a view: data not NULL, known dtype, every dim >= 1, sample count
 * and byte extent representable, spacing finite and positive, and the
 * geometry above (origin + (dims - 1) * spacing). */
isosurf_status isosurf_volume_validate(const isosurf_volume *volume, isosurf_error *err);

/* The physical value of sample (i, j, k) as a double (no bounds check). */
double isosurf_volume_sample(const isosurf_volume *volume, size_t i, size_t j, size_t k);

/* World conventions: +x, +y, +z point Right, Anterior, Superior (NIfTI,
 * 3D Slicer's RAS) or Left, Posterior, Superior (DICOM, ITK's LPS). */
typedef enum isosurf_space {
    ISOSURF_SPACE_UNKNOWN = 0,
    ISOSURF_SPACE_RAS = 1,
    ISOSURF_SPACE_LPS = 2,
    /* Oriented, in a world frame that names no anatomical convention (NRRD
     * "space dimension: 3" without "space", VTK XML ImageData's Direction):
     * `direction` applies, but no RAS/LPS conversion is possible. */
    ISOSURF_SPACE_OTHER = 3
} isosurf_space;

/* A volume whose samples the library owns (readers and generators return
 * these). `view` points into `data`. Free with isosurf_volume_data_free. */
typedef struct isosurf_volume_data {
    isosurf_volume view;
    void *data;
    size_t data_size;
    isosurf_allocator allocator;
    /* Non-NULL when the samples were mapped from their file in place
     * (ISOSURF_READ_MAP): `data` points into this private mapping of
     * `mapping_size` bytes, which isosurf_volume_data_free unmaps. */
    void *mapping;
    size_t mapping_size;
    /* Where the grid sits in the scanner's world, for readers that know it
     * (NIfTI sform/qform, NRRD space directions, MetaImage TransformMatrix,
     * DICOM). With `space` other than ISOSURF_SPACE_UNKNOWN,
     * sample (i, j, k) sits at the world point
     *     view.origin + direction * (i*sx, j*sy, k*sz)
     * in that convention, column a of `direction` (direction[0][a],
     * direction[1][a], direction[2][a]) being the unit world vector of index
     * axis a. ISOSURF_SPACE_UNKNOWN (a zeroed struct): no orientation is
     * known and `direction` is ignored (the grid is axis-aligned). Readers
     * give unit columns with a determinant of magnitude above 1e-6 (else a
     * FORMAT error naming the field); a non-orthogonal (sheared) matrix is
     * kept as it is, so the file's affine is reproduced exactly. The
     * extractors ignore these fields: they work in the axis-aligned frame
     * of `view`; isosurf_mesh_to_world maps their meshes into this world. */
    isosurf_space space;
    double direction[3][3];
} isosurf_volume_data;

/* Allocates zeroed contiguous samples for a volume of the given size and
 * fills `out->view` with isosurf_volume_init's defaults. */
isosurf_status isosurf_volume_data_alloc(isosurf_volume_data *out, isosurf_dtype dtype, size_t nx,
                                         size_t ny, size_t nz, const isosurf_allocator *allocator,
                                         isosurf_error *err);
/* Frees the samples and zeroes the struct; NULL and zeroed structs are fine. */
void isosurf_volume_data_free(isosurf_volume_data *volume);

/* ------------------------------------------------------------------------ */
/* Mesh                                                                     */
/* ------------------------------------------------------------------------ */

/*
 * An indexed triangle mesh owned by the library.
 *   positions  3 * vertex_count floats, world coordinates
 *   normals    3 * vertex_count floats, unit length, outward; NULL if absent
 *   indices    3 * triangle_count vertex indices; counter-clockwise seen from
 *              outside
 * Limits: indices are uint32_t, so vertex_count is at most 2^32 - 1 (every
 * producer fails with TOO_LARGE past it). triangle_count is bounded only by
 * memory, but the mesh processing and isosurf_mesh_check take at most
 * 715827882 = (2^31 - 1) / 3 triangles, isosurf_mesh_self_intersections
 * 2^31 - 1, binary STL 2^32 - 1 (TOO_LARGE past them).
 * Free with isosurf_mesh_free.
 */
/* Named values per vertex carried with a mesh: the point arrays interpolated
 * onto an isosurface (--attribute), a PLY's vertex colours. `components`
 * floats per vertex, vertex-major (values[v * components + c]), allocated
 * with the mesh's allocator and freed by isosurf_mesh_free. */
typedef struct isosurf_vertex_attribute {
    char name[64];       /* NUL-terminated */
    unsigned components; /* 1 to 4 */
    float *values;
} isosurf_vertex_attribute;

typedef struct isosurf_mesh {
    float *positions;
    float *normals;
    uint32_t *indices;
    size_t vertex_count;
    size_t triangle_count;
    isosurf_allocator allocator;
    /* The space of positions and normals: set by isosurf_mesh_to_world;
     * UNKNOWN (zero) is the extraction frame. The writers name RAS and LPS
     * in the file where the format allows (isosurf_write_mesh). */
    isosurf_space space;
    /* attribute_count named per-vertex arrays (NULL and 0: none); a mesh
     * operation that cannot carry them drops them and says so. The array
     * and each values buffer come from the mesh's allocator. */
    isosurf_vertex_attribute *attributes;
    size_t attribute_count;
} isosurf_mesh;

/* Allocates positions, indices and (if with_normals) normals for the given
 * counts. Contents are uninitialised. Errors: TOO_LARGE (vertex_count above
 * 2^32 - 1, or a byte size that overflows), NO_MEMORY. */
isosurf_status isosurf_mesh_alloc(isosurf_mesh *out, size_t vertex_count, size_t triangle_count,
                                  int with_normals, const isosurf_allocator *allocator,
                                  isosurf_error *err);
/* Frees the buffers and zeroes the struct; NULL and zeroed meshes are fine. */
void isosurf_mesh_free(isosurf_mesh *mesh);

/* ------------------------------------------------------------------------ */
/* Extraction                                                               */
/* ------------------------------------------------------------------------ */

typedef enum isosurf_method {
    ISOSURF_METHOD_DEFAULT = 0, /* currently ISOSURF_METHOD_MC33 */
    ISOSURF_METHOD_MC = 1,      /* marching cubes, face-consistent table */
    ISOSURF_METHOD_MC33 = 2,    /* topologically correct marching cubes: in every cell
                                   the topology of the trilinear interpolant */
    ISOSURF_METHOD_SN = 3,      /* surface nets (Gibson 1998): one vertex per cell with a
                                   sign change, at the mean of its edge crossings; one
                                   quad (two triangles) per crossed grid edge */
    ISOSURF_METHOD_MT = 4,      /* marching tetrahedra (Doi & Koide 1991): every cell split
                                   into six tetrahedra around its main diagonal; one
                                   vertex per crossed grid edge or face/body diagonal */
    ISOSURF_METHOD_DC = 5,      /* dual contouring (Ju et al. 2002): one vertex per cell
                                   with a sign change, at the minimizer of the QEF of its
                                   Hermite data; the quads of sn */
    ISOSURF_METHOD_MDC = 6      /* manifold dual contouring (Schaefer, Ju & Warren 2007):
                                   dc with one vertex per surface piece of a cell;
                                   manifold on a closed level set */
} isosurf_method;

/* "mc", "mc33", "sn", "mt", "dc", "mdc"; NULL for an unknown method. */
const char *isosurf_method_name(isosurf_method method);
/* Parses a method name, ignoring ASCII case ("MC33" is mc33). Returns 1 on
 * success, 0 if unknown. */
int isosurf_method_parse(const char *name, isosurf_method *out);

enum {
    ISOSURF_EXTRACT_NO_NORMALS = 1u << 0, /* leave mesh.normals NULL */
    ISOSURF_EXTRACT_INVERT = 1u << 1,     /* inside is f < level instead */
    /* mc and mc33 only (others: UNSUPPORTED): close the surface where it
     * leaves the grid. On each of the grid's six faces the inside region is
     * triangulated (marching squares on the face's samples, ambiguous
     * squares cut as the method cuts that cell face) and joined to the mesh
     * along its boundary, so every output is closed and manifold; the cap
     * triangles are the mesh's last ones, oriented like the rest (outward,
     * here out of the grid), their new vertices (inside samples on the
     * faces) after the others, with the face's outward normal. */
    ISOSURF_EXTRACT_CAP = 1u << 2
};

/* Called between z-layers from one thread with the fraction done in [0, 1].
 * Return nonzero to cancel (the call then returns ISOSURF_ERR_CANCELLED). */
typedef int (*isosurf_progress_fn)(void *user, double fraction);

/* An exact field for dual contouring's Hermite data: returns the physical
 * value f(p) at world point p (the samples' field, not rounded to their
 * type) and writes its gradient, in physical units per world unit, to
 * `gradient`. Called from several threads at once; must not fail (return
 * NaN where it cannot say: that edge then keeps the sampled data). */
typedef double (*isosurf_field_fn)(void *user, const double p[3], double gradient[3]);

/*
 * Hooks that see the mesh while it is built, so that a writer can start on
 * it before the extraction ends (isosurf_mesh_stream_open). `begin` is
 * called once, from the calling thread, when the mesh is allocated at its
 * final counts and before any `ready`: for mc, mc33 and mt without
 * ISOSURF_EXTRACT_CAP right after their count pass, for the others (and an
 * empty mesh) when it is complete. A nonzero return cancels the call
 * (ISOSURF_ERR_CANCELLED). `ready` is then called, from any of the
 * extraction's threads and possibly from several at once, each time
 * vertices [v0, v1) (positions and normals) and triangles [t0, t1) hold
 * their final values; the ranges of all calls are disjoint and cover the
 * mesh by the time isosurf_extract returns ISOSURF_OK. It may change the
 * values in its ranges in place (a map to world coordinates, say) but must
 * not read or write others. When the call fails after `begin`, `abandon`
 * is called before the mesh's memory is released and must end every use of
 * it before it returns. isosurf_extract_estimate_memory calls none of them.
 */
typedef struct isosurf_extract_stream {
    int (*begin)(void *user, const isosurf_mesh *mesh);
    void (*ready)(void *user, isosurf_mesh *mesh, size_t v0, size_t v1, size_t t0, size_t t1);
    void (*abandon)(void *user);
    void *user;
} isosurf_extract_stream;

/* Options of surface nets (ISOSURF_METHOD_SN; the other methods ignore
 * them). All-zero means the defaults. */
typedef struct isosurf_sn_options {
    unsigned relax_iterations; /* Gibson's constrained relaxation; 0: none */
} isosurf_sn_options;

/* Options of dual contouring (ISOSURF_METHOD_DC and MDC; the other methods
 * ignore them). All-zero means the defaults. */
typedef struct isosurf_dc_options {
    double threshold;          /* QEF singular values below this fraction of the
                                  largest are dropped, in [0, 1]; 0: 0.1 */
    int clamp;                 /* nonzero: every vertex kept inside its cell */
    double adaptive_tolerance; /* dc only (mdc ignores it): > 0 builds the octree
                                  and collapses nodes whose QEF residual is below
                                  it, in world units squared; 0: uniform grid */
    isosurf_field_fn field;    /* exact Hermite data; NULL: from the samples */
    void *field_user;          /* passed to `field` */
} isosurf_dc_options;

/*
 * Where the level crosses a grid edge (every method on the grid: mc, mc33 and
 * mt place their vertices there, sn, dc and mdc take those crossings for
 * their cells' vertices). Only positions and normals depend on it: the same
 * edges are crossed, and the triangles and indices are the same.
 *   LINEAR  the root of the line through the edge's two samples; normals from
 *           central-difference gradients at its ends, interpolated.
 *   CUBIC   the root inside the edge of the cubic through four samples along
 *           the grid line (the edge's and one beyond each end; one-sided at
 *           the grid border, a quadratic with three samples, linear with two),
 *           the one nearest the linear root where the cubic has several; kept
 *           ISOSURF_EDGE_MARGIN off the samples like the linear one. Normals:
 *           the cubic's derivative along the edge and fourth-order differences
 *           across it. About h^4 instead of h^2 from the level set on smooth
 *           fields (docs/methods.md); mc33's vertices inside cells stay where
 *           the trilinear interpolant puts them. An edge with a NaN or
 *           infinite sample among the four keeps the linear vertex.
 */
typedef enum isosurf_interp {
    ISOSURF_INTERP_LINEAR = 0,
    ISOSURF_INTERP_CUBIC = 1
} isosurf_interp;

/* All-zero means the defaults. */
typedef struct isosurf_extract_options {
    isosurf_method method;             /* 0: default method */
    int threads;                       /* 0: all cores; 1: serial */
    unsigned flags;                    /* ISOSURF_EXTRACT_* */
    const isosurf_allocator *allocator; /* NULL: the default allocator */
    isosurf_progress_fn progress;      /* NULL: none */
    void *progress_user;
    size_t max_memory;                 /* bytes the call may allocate, mesh included
                                          (isosurf_extract_estimate_memory): 0: no limit */
    const struct isosurf_volume_index *index; /* built from this volume
                                          (isosurf_volume_index_build): skips the
                                          samples of blocks the level does not cross;
                                          NULL: none. Same output either way. */
    size_t *cap_triangles;             /* if not NULL, set to the number of cap triangles
                                          (ISOSURF_EXTRACT_CAP: the mesh's last ones;
                                          0 without it or on error) */
    const isosurf_extract_stream *stream; /* NULL: none */
    isosurf_sn_options sn;             /* sn only */
    isosurf_dc_options dc;             /* dc and mdc only */
    isosurf_interp interp;             /* where a crossed edge's vertex goes; 0: linear */
    /* isosurf_extract_unstructured only: point arrays carried onto the surface
     * as mesh attributes (isosurf_point_attribute); NULL and 0: none. */
    const struct isosurf_point_attribute *point_attributes;
    size_t point_attribute_count;
} isosurf_extract_options;

/*
 * Extracts the level set f = level of `volume` into `out` (which the caller
 * frees with isosurf_mesh_free; on error it is left zeroed).
 *
 * docs/methods.md describes each method, what it guarantees, its options and
 * the paper it implements; this is the short form.
 *
 * Every method: welded vertices, world coordinates, outward normals, samples
 * at the level inside, output byte-identical for every thread count. The
 * table is said of a closed level set (one that does not reach the grid
 * border; where it does the mesh is open there, unless ISOSURF_EXTRACT_CAP
 * closes it: mc and mc33 only); closed: no boundary edge, and consistently
 * oriented; sharp: vertices on sharp edges and corners of the field.
 *
 *   method  closed  manifold          topology             vertices          sharp  0-area
 *   mc      yes     yes               face-consistent      1 per crossed     no     none
 *                                     table                grid edge
 *   mc33    yes     yes               each cell's is the   mc's, plus some   no     none
 *                                     trilinear one's      in cell interiors
 *   mt      yes     yes               6 tetrahedra a cell  1 per crossed     no     none
 *                                                          tetrahedron edge
 *   sn      yes     no, where a cell  1 vertex joins a     1 per cell with   no     none
 *                   has 2 pieces      cell's pieces        a sign change
 *   dc      yes     as sn             as sn                as sn             yes    possible
 *   dc with yes     as dc             as dc, no cracks     1 per merged      yes    possible
 *   adaptive_tolerance > 0                                 octree node
 *   mdc     yes     yes, at the       the dual of mc's     1 per mc polygon  yes    possible
 *                   border too        mesh                 piece in a cell
 *
 * dc and mdc: a vertex may leave its cell (dc.clamp keeps it in) and
 * triangles may fold (self-intersect). sn.relax_iterations moves sn's
 * vertices and keeps its triangles. Where a crossing would fall exactly on
 * a sample, the vertex is moved along its edge by at most
 * ISOSURF_EDGE_MARGIN of the edge length, so that no two vertices coincide.
 *
 * Errors: INVALID_ARGUMENT (bad view, NaN level, dc.threshold outside
 * [0, 1], dc.adaptive_tolerance negative or NaN, an index of another view),
 * UNSUPPORTED (ISOSURF_EXTRACT_CAP with another method than mc or mc33),
 * TOO_LARGE (more than 2^32 - 1 vertices, the most uint32 indices address;
 * max_memory exceeded), NO_MEMORY, CANCELLED.
 */
isosurf_status isosurf_extract(const isosurf_volume *volume, double level,
                               const isosurf_extract_options *options, isosurf_mesh *out,
                               isosurf_error *err);

/* Fraction of an edge by which a vertex is kept away from the edge's
 * endpoints (see isosurf_extract). */
#define ISOSURF_EDGE_MARGIN (1.0 / 1024.0)

/* ---- Memory estimate and limit, volume index --------------------------- */

/* What an extraction will allocate. */
typedef struct isosurf_extract_estimate {
    size_t vertices;    /* exactly what isosurf_extract returns (may exceed 2^32 - 1,
                           where isosurf_extract fails with TOO_LARGE) */
    size_t triangles;   /* exactly what isosurf_extract returns */
    size_t mesh_bytes;  /* positions, normals (unless NO_NORMALS) and indices */
    size_t work_bytes;  /* an upper bound on everything else the call allocates:
                           per-thread plane buffers, per-layer counts, sn relaxation */
    size_t total_bytes; /* mesh_bytes + work_bytes (SIZE_MAX if that overflows) */
} isosurf_extract_estimate;

/*
 * Computes, without building the mesh, what isosurf_extract(volume, level,
 * options) would allocate: it runs the extraction's first pass (which
 * counts each layer's vertices and triangles; about a third of the work of
 * a full extraction) and allocates only that pass's working memory, not the
 * mesh. The volume itself is not counted. options->max_memory is ignored
 * here. isosurf_extract does the same count before it allocates the mesh,
 * and fails with TOO_LARGE ("extract: needs ... more than the memory limit")
 * when options->max_memory is set and total_bytes exceeds it; a limit below
 * the working memory alone fails before the first pass.
 * Errors: those of isosurf_extract except TOO_LARGE, CANCELLED (the progress
 * callback is called during the count).
 */
isosurf_status isosurf_extract_estimate_memory(const isosurf_volume *volume, double level,
                                               const isosurf_extract_options *options,
                                               isosurf_extract_estimate *out, isosurf_error *err);

/*
 * A volume index: the minimum and maximum of every block of 64 x 4 x 4
 * samples (64 along x: one word of the methods' bit masks), built in one
 * pass over the volume and kept by the caller to extract the same volume
 * again at other levels (an interactive level slider, several levels in a
 * row). With options->index, every method classifies a block whose range
 * the level does not cross without reading its samples, so on a sparse
 * volume a second extraction costs little more than its output. The output
 * is byte-identical with and without the index. NaN samples (never inside)
 * are recorded, so a block holding one is never taken as all inside.
 *
 * The index describes the samples as they were when it was built: rebuild
 * it after changing them. isosurf_extract checks that it was built for a
 * view with the same data pointer, dims, strides and sample type
 * (INVALID_ARGUMENT otherwise); it cannot see changed values.
 */
typedef struct isosurf_volume_index isosurf_volume_index;

/* Builds the index of `volume` with `threads` threads (0: all cores),
 * allocating with `allocator` (NULL: the default allocator). Errors:
 * INVALID_ARGUMENT (a bad view), NO_MEMORY. */
isosurf_status isosurf_volume_index_build(const isosurf_volume *volume, int threads,
                                          const isosurf_allocator *allocator,
                                          isosurf_volume_index **out, isosurf_error *err);
/* The smallest and largest non-NaN raw sample (+inf and -inf when every
 * sample is NaN). */
void isosurf_volume_index_range(const isosurf_volume_index *index, double *min, double *max);
/* Bytes the index holds (32 per block of 1024 samples). */
size_t isosurf_volume_index_bytes(const isosurf_volume_index *index);
/* Frees the index; NULL is fine. */
void isosurf_volume_index_free(isosurf_volume_index *index);

/* ---- Extractor: one volume, many levels -------------------------------- */

/*
 * An extractor is built once per volume and asked for many levels (a level
 * slider, `isosurf extract -l L1,L2,...`): it builds the volume index
 * (isosurf_volume_index) when it is made and hands it to every extraction,
 * so that a level visits only the blocks whose sample range contains it;
 * the working buffers of successive extractions are reused through the
 * allocator's cache of freed mappings. Every extraction's mesh is
 * byte-identical with isosurf_extract(volume, level, options) for the same
 * level and options.
 *
 * The extractor keeps `volume` (the view, not a copy of the samples: they
 * must stay valid and unchanged while it is used) and a copy of `options`
 * (NULL: the defaults): its method, threads, flags and allocator are used
 * for every isosurf_extractor_extract, and its threads and allocator build
 * the index. options->index must be NULL (the extractor makes its own).
 * Pointers in the options (allocator, progress, stream) must outlive the
 * extractor. Errors: INVALID_ARGUMENT (a bad view, negative threads, an
 * index given), NO_MEMORY.
 *
 * An extractor is not changed by extracting: several threads may extract
 * from one extractor at once.
 */
typedef struct isosurf_extractor isosurf_extractor;

isosurf_status isosurf_extractor_new(const isosurf_volume *volume,
                                     const isosurf_extract_options *options,
                                     isosurf_extractor **out, isosurf_error *err);
/* The level set f = level as isosurf_extract with the extractor's options
 * (out: as isosurf_extract's; the caller frees it). Errors: isosurf_extract's. */
isosurf_status isosurf_extractor_extract(const isosurf_extractor *extractor, double level,
                                         isosurf_mesh *out, isosurf_error *err);
/* The same with `options` for this call (NULL: the extractor's), its index
 * replaced by the extractor's (a method change, a stream per level). */
isosurf_status isosurf_extractor_extract_with(const isosurf_extractor *extractor, double level,
                                              const isosurf_extract_options *options,
                                              isosurf_mesh *out, isosurf_error *err);
/* The smallest and largest non-NaN raw sample (isosurf_volume_index_range);
 * NaN for a NULL extractor. */
void isosurf_extractor_range(const isosurf_extractor *extractor, double *min, double *max);
/* Frees the extractor and its index; NULL is fine. */
void isosurf_extractor_free(isosurf_extractor *extractor);

/* ------------------------------------------------------------------------ */
/* Analysis                                                                 */
/* ------------------------------------------------------------------------ */

/* What isosurf_mesh_check measures. Counts refer to referenced vertices and
 * undirected edges. */
typedef struct isosurf_mesh_report {
    size_t vertices;             /* vertices referenced by a triangle */
    size_t unreferenced_vertices;/* vertices no triangle uses */
    size_t triangles;
    size_t edges;                /* distinct undirected edges */
    size_t boundary_edges;       /* edges used by exactly one triangle */
    size_t nonmanifold_edges;    /* edges used by three or more triangles */
    size_t nonmanifold_vertices; /* vertices whose triangle fan is not one disk
                                    or half-disk */
    size_t components;           /* connected through shared vertices */
    size_t degenerate_triangles; /* repeated index or zero area */
    int oriented;                /* 1 if every manifold edge is used in
                                    opposite directions by its two triangles */
    int closed;                  /* 1 if no boundary or non-manifold edge */
    long long euler;             /* V - E + F */
    long long genus;             /* sum over components of (2 - chi_i) / 2 when
                                    closed, oriented and manifold; else -1 */
    double area;                 /* total surface area */
    double volume;               /* signed enclosed volume (divergence
                                    theorem); positive for outward winding */
    double bbox_min[3], bbox_max[3]; /* of referenced vertices; 0 if empty */
} isosurf_mesh_report;

/* Measures a mesh in O(V + F) time (plus sorting each vertex's link).
 * An edge between a vertex and itself (a triangle with a repeated index) is
 * not counted; an empty mesh is closed and oriented with euler 0, genus 0 and
 * 0 components. `allocator` (NULL: the default allocator) provides O(V + F)
 * scratch.
 * Errors: FORMAT for an index out of range ("mesh: triangle T has index I but
 * there are N vertices"), TOO_LARGE past 2^32-1 vertices or 715827882
 * triangles, NO_MEMORY. */
isosurf_status isosurf_mesh_check(const isosurf_mesh *mesh, isosurf_mesh_report *report,
                                  const isosurf_allocator *allocator, isosurf_error *err);

/* A piece of a mesh split across processes (isosurf-mpi's --check): the
 * piece owns the vertices [vertex_begin, vertex_end) and the triangles
 * [triangle_begin, triangle_end) of `mesh`, which holds besides them every
 * other triangle that uses an owned vertex and the vertices those use,
 * numbered in the whole mesh's order (a piece's part of a larger mesh
 * renumbered monotonically). */
typedef struct isosurf_mesh_check_range {
    size_t vertex_begin, vertex_end;
    size_t triangle_begin, triangle_end;
    uint32_t *components; /* NULL, or vertex_count entries: each vertex's
                             component among the owned triangles (a vertex
                             index, the same for the whole component),
                             UINT32_MAX where no owned triangle uses it */
} isosurf_mesh_check_range;

/* isosurf_mesh_check's counts that belong to a piece, so that the pieces'
 * sums are the whole mesh's: vertices, unreferenced_vertices,
 * nonmanifold_vertices and bbox over the owned vertices (referenced by any
 * triangle of `mesh`); edges, boundary_edges, nonmanifold_edges, oriented
 * and closed over the edges whose smaller end is owned (every use of them
 * is in `mesh`); triangles and components over the owned triangles. The
 * rest (degenerate_triangles, area, volume, euler, genus) is 0: see
 * isosurf_mesh_triangle_terms. Errors: those of isosurf_mesh_check, and
 * INVALID_ARGUMENT for a range outside the mesh. */
isosurf_status isosurf_mesh_check_part(const isosurf_mesh *mesh,
                                       const isosurf_mesh_check_range *range,
                                       isosurf_mesh_report *report,
                                       const isosurf_allocator *allocator, isosurf_error *err);

/* The terms isosurf_mesh_check sums for triangles [t0, t1): area[t - t0] =
 * the triangle's area, volume[t - t0] = six times its signed volume
 * relative to `centre` (the check uses the bbox's centre, and reports the
 * volume sum / 6). Adding them in triangle order from 0 gives the check's
 * area and volume to the bit. Returns the number of degenerate triangles
 * among them. The indices must be valid (not checked). */
size_t isosurf_mesh_triangle_terms(const isosurf_mesh *mesh, size_t t0, size_t t1,
                                   const double centre[3], double *area, double *volume);

/* Sets closed, euler and genus from a report's counts as isosurf_mesh_check
 * does (for a report summed from isosurf_mesh_check_part's pieces). */
void isosurf_mesh_report_finish(isosurf_mesh_report *report);

/* Summary statistics of a volume's physical values, NaN samples skipped. */
typedef struct isosurf_volume_stats {
    size_t count;     /* finite samples */
    size_t nan_count; /* NaN samples */
    size_t inf_count; /* infinite samples (excluded from min/max/mean) */
    double min, max, mean;
} isosurf_volume_stats;

/* min/max/mean are NaN when count is 0. Errors: those of
 * isosurf_volume_validate. */
isosurf_status isosurf_volume_stats_compute(const isosurf_volume *volume,
                                            isosurf_volume_stats *stats, isosurf_error *err);

/* Histogram of physical values over [lo, hi] with `bins` equal bins; values
 * outside are clamped into the end bins, NaN/Inf skipped. counts has `bins`
 * entries, caller-owned. Value x goes to bin floor((x - lo) * bins / (hi - lo))
 * clamped to [0, bins - 1]; hi == lo puts everything in bin 0. Errors:
 * INVALID_ARGUMENT for bins 0 or lo/hi not finite or hi < lo, and those of
 * isosurf_volume_validate. */
isosurf_status isosurf_volume_histogram(const isosurf_volume *volume, double lo, double hi,
                                        size_t bins, uint64_t *counts, isosurf_error *err);

/* Suggests `count` (1 to 8) isovalues by multi-level Otsu thresholding of a
 * histogram with `bins` bins over [lo, hi] (bin centers are used as values);
 * levels ascending. The optimum is exact; a threshold between bins b and b+1
 * is the level lo + (b+1) * (hi - lo) / bins, and one inside a run of empty
 * bins is put in the middle of the run. Time O(count * bins * log bins);
 * scratch from the default allocator. Errors: INVALID_ARGUMENT (count not
 * 1..8, bins < count + 1, bad range, empty histogram), NO_MEMORY. */
isosurf_status isosurf_otsu_levels(const uint64_t *counts, size_t bins, double lo, double hi,
                                   size_t count, double *levels, isosurf_error *err);

/* ------------------------------------------------------------------------ */
/* World coordinates                                                        */
/* ------------------------------------------------------------------------ */

/*
 * The extractors place sample (i, j, k) at view.origin + (i*sx, j*sy, k*sz):
 * the axis-aligned extraction frame. A volume read from a file that knows
 * its orientation (isosurf_volume_data.space and .direction) sits in the
 * scanner's world at O + D (i*sx, j*sy, k*sz) instead (O = view.origin).
 *
 * `target` picks the convention of the result: ISOSURF_SPACE_RAS or
 * ISOSURF_SPACE_LPS convert between the two (x and y negated: a rotation by
 * 180 degrees about z) when the volume's space is the other one;
 * ISOSURF_SPACE_UNKNOWN keeps the volume's own convention. A volume of
 * space UNKNOWN stays axis-aligned, one of space OTHER gets its direction
 * and no conversion, whatever the target.
 */

/* The 4x4 matrix that takes (i, j, k, 1) to the world point of that sample
 * in the target convention, and the space it is in (the volume's, or
 * `target` after a conversion). With space UNKNOWN: diag(sx, sy, sz) and
 * view.origin. Reentrant; no errors (a zero spacing counts as 1). */
isosurf_space isosurf_volume_world_affine(const isosurf_volume_data *volume, isosurf_space target,
                                          double affine[4][4]);

/*
 * Maps a mesh extracted from volume->view into world coordinates in place:
 * every position p becomes T + M (p - O), M = F D and T = F O, F the
 * RAS/LPS flip (or the identity); normals become M^-T n normalised (the
 * outward side stays outward, also for a sheared D); when det M < 0 (a
 * mirrored grid) every triangle's winding is reversed, so triangles stay
 * counter-clockwise seen from outside and the signed volume positive.
 * Rotations keep areas and volumes; a sheared D scales volumes by |det D|.
 * Positions are computed in double and rounded to float once. Sets
 * mesh->space to the result's space; an identity map (space UNKNOWN, or D
 * the identity with no conversion) leaves the arrays untouched. Errors:
 * INVALID_ARGUMENT (NULL arguments, `target` not UNKNOWN/RAS/LPS, a mesh
 * already in world space, a direction that is not finite or singular).
 */
isosurf_status isosurf_mesh_to_world(isosurf_mesh *mesh, const isosurf_volume_data *volume,
                                     isosurf_space target, isosurf_error *err);

/* isosurf_mesh_to_world in parts: init checks `target` and the direction
 * (the same errors) and fixes the map, apply maps vertices [v0, v1) and
 * triangles [t0, t1) in place (the parts of a mesh in any order, from any
 * threads, give the bytes isosurf_mesh_to_world gives); the caller then
 * sets mesh->space to map.space. For meshes mapped while they are
 * extracted (isosurf_extract_stream). */
typedef struct isosurf_world_map {
    double m[3][3], o[3], t[3]; /* positions: p -> t + m (p - o) */
    double normal[3][3];        /* normals: n -> normal n, normalised */
    int moves;                  /* 0: the arrays stay as they are */
    int reverse;                /* mirrored: every triangle's winding reversed */
    isosurf_space space;        /* the space of the result */
} isosurf_world_map;
isosurf_status isosurf_world_map_init(isosurf_world_map *map, const isosurf_volume_data *volume,
                                      isosurf_space target, isosurf_error *err);
void isosurf_world_map_apply(const isosurf_world_map *map, isosurf_mesh *mesh, size_t v0,
                             size_t v1, size_t t0, size_t t1);

/* "RAS", "LPS", "other" or "unknown". */
const char *isosurf_space_name(isosurf_space space);

/* ------------------------------------------------------------------------ */
/* Mesh processing                                                          */
/* ------------------------------------------------------------------------ */

/*
 * Post-processing of an indexed triangle mesh, in place. Every function
 * keeps the mesh's own allocator for the buffers it replaces and takes an
 * optional allocator for scratch (NULL: the mesh's allocator). On error the
 * mesh is left as it was, except where noted. Output is byte-identical for
 * every thread count. Errors common to all: FORMAT for an index out of
 * range ("mesh: triangle T has index I but there are N vertices"),
 * TOO_LARGE past 2^32-1 vertices or 715827882 triangles ((2^31-1)/3, so
 * that the 3 corners of every triangle have 31-bit ids), NO_MEMORY.
 */

/* Area-weighted vertex normals: each vertex gets the normalised sum of the
 * (unnormalised) cross products of its triangles, so a triangle counts in
 * proportion to its area and the normal points to the side from which the
 * triangles wind counter-clockwise. A vertex with no triangle of nonzero
 * area gets (0, 0, 0). Allocates mesh->normals (from the mesh's allocator)
 * when it is NULL. `threads`: 0 all cores, 1 serial. */
isosurf_status isosurf_mesh_compute_normals(isosurf_mesh *mesh, int threads,
                                            const isosurf_allocator *allocator,
                                            isosurf_error *err);

/* Adds to the mesh's attributes one named `name` (1 to 63 bytes, a name it
 * does not have yet): `values`, a volume of the same dims, spacing and
 * origin as `grid` (the view the mesh was extracted from), sampled at each
 * vertex, whose positions must be in the extraction's frame (origin +
 * index * spacing: before isosurf_mesh_to_world). A vertex on a grid edge
 * (mc, mc33, mt up to float rounding) gets the two samples mixed with the
 * weight of its position along the edge, any other the trilinear mix of
 * its cell. Physical values (value_scale and value_offset), rounded to
 * float. `threads`: 0 all cores, 1 serial; the same bytes for any.
 * Errors: INVALID_ARGUMENT (another grid, naming both; a bad name), those
 * of isosurf_volume_validate, NO_MEMORY. */
isosurf_status isosurf_mesh_add_volume_attribute(isosurf_mesh *mesh, const isosurf_volume *grid,
                                                 const isosurf_volume *values, const char *name,
                                                 int threads, isosurf_error *err);

typedef enum isosurf_smooth_method {
    ISOSURF_SMOOTH_TAUBIN = 0,   /* Taubin 1995 lambda|mu: nearly volume-preserving */
    ISOSURF_SMOOTH_LAPLACIAN = 1 /* uniform Laplacian: shrinks convex parts */
} isosurf_smooth_method;

/* All-zero means the defaults. */
typedef struct isosurf_smooth_options {
    isosurf_smooth_method method; /* 0: Taubin */
    unsigned iterations;         /* 0: 10. For Taubin one iteration is a lambda
                                    step followed by a mu step */
    double lambda;               /* 0: 0.5; step factor of the (first) step */
    double mu;                   /* Taubin only; 0: -0.53; must be < -lambda */
    double max_displacement;     /* > 0: no vertex ends farther than this (world
                                    units) from where it started; 0: unbounded */
    int threads;                 /* 0: all cores; 1: serial */
    const isosurf_allocator *allocator; /* scratch; NULL: the mesh's */
    /* NULL: none. Called from the calling thread with the fraction of the
     * iterations done, at most ~257 times; nonzero cancels (CANCELLED, the
     * mesh unchanged). */
    isosurf_progress_fn progress;
    void *progress_user;
} isosurf_smooth_options;

/*
 * Smooths the vertex positions with the umbrella operator of uniform
 * weights: each step moves every vertex v by factor * (mean of its edge
 * neighbours - v), all vertices from the previous step's positions (Jacobi),
 * so the result does not depend on the thread count. Laplacian runs
 * `iterations` steps of lambda; Taubin runs `iterations` pairs of a lambda
 * and a mu step, whose low-pass filter keeps the volume of a closed
 * surface. With max_displacement > 0, after every step a vertex farther
 * than that from its starting position is pulled back onto the sphere of
 * that radius around it. Vertices on a boundary or non-manifold edge (used
 * by one, or by three or more, triangles) stay fixed, so open meshes keep
 * their rims; unreferenced vertices stay where they are. Triangles are not
 * changed. If mesh->normals is not NULL they are recomputed afterwards
 * (isosurf_mesh_compute_normals). Errors: INVALID_ARGUMENT (unknown
 * method, lambda not in (0, 1], mu not in [-1, -lambda), max_displacement
 * negative or not finite), CANCELLED (by the progress callback), and the
 * common ones.
 */
isosurf_status isosurf_mesh_smooth(isosurf_mesh *mesh, const isosurf_smooth_options *options,
                                   isosurf_error *err);

/* What the clean-up functions removed or changed. */
typedef struct isosurf_clean_report {
    size_t welded_vertices;        /* vertices merged into another one */
    size_t degenerate_triangles;   /* repeated index or zero area, removed */
    size_t duplicate_triangles;    /* same three vertices as an earlier one */
    size_t flipped_triangles;      /* winding reversed by isosurf_mesh_orient */
    size_t nonorientable_components; /* components with no consistent winding */
    size_t removed_components;     /* dropped by isosurf_mesh_filter_components */
    size_t removed_triangles;      /* triangles of those components */
    size_t unreferenced_vertices;  /* vertices no triangle uses any more, removed */
} isosurf_clean_report;

/* Merges vertices closer than `tolerance` (world units, Chebyshev distance:
 * each coordinate differs by at most tolerance; 0: only identical
 * positions, with -0 equal to 0). Vertices are taken in index order; each
 * joins the first kept vertex within the tolerance, else is kept itself, so
 * kept vertices keep their positions and normals and their order. Triangles
 * are renumbered; vertices left unused are removed. Triangles that become
 * degenerate are kept (see isosurf_mesh_remove_degenerate). `report` may be
 * NULL; its welded_vertices and unreferenced_vertices are added to.
 * Errors: INVALID_ARGUMENT (tolerance negative or not finite). */
isosurf_status isosurf_mesh_weld(isosurf_mesh *mesh, double tolerance,
                                 const isosurf_allocator *allocator,
                                 isosurf_clean_report *report, isosurf_error *err);

/* Removes triangles with a repeated index or zero area (cross product of two
 * edges exactly zero in double), and triangles whose three vertices are
 * those of an earlier triangle, in any order (the first is kept). The
 * order of the remaining triangles is kept; vertices are unchanged.
 * `report` may be NULL. */
isosurf_status isosurf_mesh_remove_degenerate(isosurf_mesh *mesh,
                                              const isosurf_allocator *allocator,
                                              isosurf_clean_report *report,
                                              isosurf_error *err);

/* Makes the winding consistent within each component of triangles joined
 * through manifold edges (edges of exactly two triangles): a breadth-first
 * walk from the component's first triangle flips each neighbour that uses
 * the shared edge in the same direction. Then a component that is closed
 * (no boundary or non-manifold edge) with a negative signed volume is
 * flipped as a whole, so closed surfaces wind outward. A component with no
 * consistent winding (a Moebius strip) keeps the walk's result and is
 * counted in nonorientable_components. If any triangle was flipped and
 * mesh->normals is not NULL, the normals are recomputed
 * (isosurf_mesh_compute_normals). `report` may be NULL. */
isosurf_status isosurf_mesh_orient(isosurf_mesh *mesh, const isosurf_allocator *allocator,
                                   isosurf_clean_report *report, isosurf_error *err);

/* Removes components (triangles connected through shared vertices) with
 * fewer than `min_triangles` triangles and, when keep_largest > 0, all but
 * the keep_largest components with the most triangles (ties: the one whose
 * first triangle comes first). Kept triangles keep their order; vertices
 * left unused are removed (the rest keep their order). `report` may be
 * NULL. */
isosurf_status isosurf_mesh_filter_components(isosurf_mesh *mesh, size_t min_triangles,
                                              size_t keep_largest,
                                              const isosurf_allocator *allocator,
                                              isosurf_clean_report *report,
                                              isosurf_error *err);

/* Options of isosurf_mesh_decimate. At least one of target_ratio,
 * target_triangles and max_error must be set; the collapses stop at the
 * first target reached. */
typedef struct isosurf_decimate_options {
    double target_ratio;     /* > 0: stop at ratio * triangle_count triangles (rounded up) */
    size_t target_triangles; /* > 0: stop at this many triangles */
    double max_error;        /* > 0: stop before a collapse whose error (below) exceeds
                                this distance, in world units */
    const isosurf_allocator *allocator; /* scratch; NULL: the mesh's */
    int collapse_boundary;   /* nonzero: boundary edges may collapse too (below) */
    int threads;             /* 0: all cores; 1: serial. The result is the same for every
                                thread count (the parallel steps only cost edges) */
    struct isosurf_decimate_report *report; /* not NULL: filled with what happened (below),
                                also when the mesh is already at or under the target */
    isosurf_progress_fn progress; /* NULL: none; called from the calling thread with the
                                fraction of the collapses to the target done */
    void *progress_user;
} isosurf_decimate_options;

/* Why isosurf_mesh_decimate stopped. */
typedef enum isosurf_decimate_stop {
    ISOSURF_DECIMATE_STOP_TARGET = 0,      /* the target triangle count was reached */
    ISOSURF_DECIMATE_STOP_NO_COLLAPSE = 1, /* no allowed collapse is left: each would break
                                              the topology (genus, manifoldness, boundary
                                              loops), flip a triangle or move a locked
                                              vertex */
    ISOSURF_DECIMATE_STOP_MAX_ERROR = 2    /* the next collapse would exceed max_error */
} isosurf_decimate_stop;

/* What isosurf_mesh_decimate did (isosurf_decimate_options.report). */
typedef struct isosurf_decimate_report {
    size_t triangles_before;  /* the input's triangle count */
    size_t target_triangles;  /* from target_ratio / target_triangles; 0: max_error only */
    size_t triangles;         /* the result's triangle count */
    size_t collapses;         /* edge collapses done (each removes two triangles, one on a
                                 boundary) */
    isosurf_decimate_stop stopped;
} isosurf_decimate_report;

/*
 * Simplifies a mesh in place by quadric-error edge collapse (Garland &
 * Heckbert 1997). Every vertex carries the area-weighted sum of the plane
 * quadrics of its original triangles; an edge collapses to the point that
 * minimises the summed quadric (the best point of the edge itself when that
 * point is ill-conditioned or far from the edge), and edges collapse
 * cheapest first, in passes (each pass sorts the cheapest third of the live
 * edges by cost; see src/mesh/decimate.c). The error of a collapse is the
 * square root of the area-weighted mean squared distance of
 * that point from the planes, a distance in world units.
 *
 * A collapse is refused if it would break the topology or the shape: the
 * two endpoints must share exactly the two vertices opposite the edge (the
 * link condition, which keeps the mesh manifold and a closed mesh closed with
 * its genus), no triangle around it may flip (its normal turning by more
 * than 90 degrees) or become degenerate, and neither endpoint may lie on a
 * non-manifold edge. By default no endpoint may lie on a boundary edge
 * either, so boundaries are kept exactly. With collapse_boundary, boundary
 * edges collapse too: each adds the plane through it perpendicular to its
 * triangle to its endpoints' quadrics, with a heavy weight, so the outline
 * is kept approximately; an interior edge joining two boundary vertices
 * never collapses, no boundary loop shrinks below three edges, and the
 * number of boundary loops stays the same (vertices where two boundary
 * loops touch stay locked). Triangle winding is kept. The result is
 * deterministic. Unreferenced vertices are removed; positions are
 * rounded to float once at the end; normals, if present, are recomputed
 * (isosurf_mesh_compute_normals). The target may not be reached when no
 * allowed collapse is left (a closed mesh of high genus cannot go below
 * about 4 * genus triangles, and a noisy one stops where every cheap
 * collapse would fold a triangle): options->report says why it stopped
 * (smoothing first, dropping small components or filling handles reaches
 * further). Edges are costed in parallel on options->threads threads; the
 * collapses themselves are serial, so the result is byte-identical for
 * every thread count. options->progress is called a few hundred times at
 * most; when it returns nonzero the call returns ISOSURF_ERR_CANCELLED and
 * the mesh is unchanged.
 * Errors: INVALID_ARGUMENT (no target, target_ratio not in (0, 1],
 * max_error negative or not finite), and the common ones.
 */
isosurf_status isosurf_mesh_decimate(isosurf_mesh *mesh, const isosurf_decimate_options *options,
                                     isosurf_error *err);

/* Pairs of triangles that intersect beyond what they share. */
#define ISOSURF_SELF_INTERSECTION_EXAMPLES 8
typedef struct isosurf_self_intersection_report {
    size_t count;          /* intersecting pairs */
    size_t example_count;  /* min(count, ISOSURF_SELF_INTERSECTION_EXAMPLES) */
    uint32_t examples[ISOSURF_SELF_INTERSECTION_EXAMPLES][2]; /* the smallest
                              pairs (a < b) in lexicographic order */
    int capped;            /* 1: a cell of the broad phase held so many overlapping
                              triangles (e.g. thousands stacked in one plane) that
                              its scan stopped at ISOSURF_SELF_INTERSECTION_CELL_HITS
                              intersecting pairs or ISOSURF_SELF_INTERSECTION_CELL_TESTS
                              pair tests: `count` is then a lower bound (the same
                              for any thread count) and the examples the smallest
                              pairs found */
} isosurf_self_intersection_report;

/* The per-cell limits behind isosurf_self_intersection_report.capped: they
 * bound the time on meshes whose triangles pile up, where the exact count
 * has no use beyond "very many". */
#define ISOSURF_SELF_INTERSECTION_CELL_HITS 1000000u
#define ISOSURF_SELF_INTERSECTION_CELL_TESTS 100000000u

/*
 * Counts the pairs of triangles that intersect beyond what they share: the
 * pairs CGAL's Polygon_mesh_processing::self_intersections reports. Two
 * triangles with no common vertex index count when they touch at all; two
 * with one common vertex when the edge of either opposite it meets the
 * other (they meet elsewhere too); two with a common edge when they are
 * coplanar and fold onto each other; the same three indices twice always.
 * Every decision is exact (filtered orientation signs with an exact
 * fallback; coordinates are floats). Broad phase: a uniform grid over the
 * mesh's bounding box (cell size from the mean triangle extent).
 * Degenerate triangles (zero area, exactly) and triangles with a
 * non-finite coordinate are skipped (CGAL reports a degenerate face as a
 * pair with itself). The count and the examples do not depend on `threads`
 * (0: all cores, 1: serial). Scratch from `allocator` (NULL: the default
 * allocator). Errors: FORMAT (an index out of range), TOO_LARGE past
 * 2^31-1 triangles or 2^32-1 triangle-cell entries of the grid, NO_MEMORY.
 */
isosurf_status isosurf_mesh_self_intersections(const isosurf_mesh *mesh, int threads,
                                               const isosurf_allocator *allocator,
                                               isosurf_self_intersection_report *report,
                                               isosurf_error *err);

/* Options of isosurf_mesh_self_intersections_with; all-zero means defaults. */
typedef struct isosurf_self_intersection_options {
    int threads;                        /* 0: all cores, 1: serial */
    const isosurf_allocator *allocator; /* scratch; NULL: the default allocator */
    /* NULL: none. Called from one thread with the fraction of the grid's
     * cells scanned, at most ~257 times; nonzero cancels (CANCELLED, the
     * report zeroed). */
    isosurf_progress_fn progress;
    void *progress_user;
} isosurf_self_intersection_options;

/* isosurf_mesh_self_intersections with options (a progress callback). */
isosurf_status isosurf_mesh_self_intersections_with(const isosurf_mesh *mesh,
                                                    const isosurf_self_intersection_options *o,
                                                    isosurf_self_intersection_report *report,
                                                    isosurf_error *err);

/* ------------------------------------------------------------------------ */
/* Volume pre-processing (before extraction; issue 33)                      */
/* ------------------------------------------------------------------------ */

/* Options of isosurf_volume_gaussian; all-zero except sigma means defaults. */
typedef struct isosurf_gaussian_options {
    double sigma;                       /* the standard deviation in voxels, (0, 64] */
    int threads;                        /* 0: all cores; 1: serial (same bytes) */
    const isosurf_allocator *allocator; /* the output and the scratch; NULL: default */
    /* NULL: none. Called from one thread with the fraction done (a few times
     * per thread); nonzero cancels (CANCELLED, nothing allocated is left). */
    isosurf_progress_fn progress;
    void *progress_user;
} isosurf_gaussian_options;

/*
 * A separable Gaussian blur of `in` (sigma in voxels along every axis, the
 * same whatever the spacing) into a new f32 volume `out` (free with
 * isosurf_volume_data_free): kernel exp(-x^2 / (2 sigma^2)) over
 * |x| <= floor(4 sigma + 0.5), normalised; edges reflected (the edge sample
 * repeats), as scipy.ndimage.gaussian_filter(a, sigma) computes it. The
 * output holds the blurred stored values with in's spacing, origin,
 * value_scale and value_offset, so a level means the same as before. Streamed
 * in z-slabs: the scratch is (2 r + 2) planes of doubles per thread, r the
 * kernel radius. The bytes do not depend on `threads`. Errors:
 * INVALID_ARGUMENT (sigma), TOO_LARGE, NO_MEMORY, CANCELLED.
 */
isosurf_status isosurf_volume_gaussian(const isosurf_volume *in,
                                       const isosurf_gaussian_options *options,
                                       isosurf_volume_data *out, isosurf_error *err);

/*
 * Fills cavities: the samples outside the surface at `level` (physical
 * values below it; with invert, at or above it) that no 6-connected path of
 * outside samples joins to the border of the grid are set to the largest
 * finite sample (the smallest with invert), so the surface at `level` has no
 * inner shells. `out` is a contiguous copy of `in` (same dtype, spacing,
 * origin, scale; free with isosurf_volume_data_free); `filled` (may be NULL)
 * gets the number of samples changed. NaN samples count as outside. Serial;
 * scratch: 1 + sizeof(size_t) bytes per sample. Errors: INVALID_ARGUMENT (a
 * level that is not finite), TOO_LARGE, NO_MEMORY.
 */
isosurf_status isosurf_volume_fill_holes(const isosurf_volume *in, double level, int invert,
                                         const isosurf_allocator *allocator,
                                         isosurf_volume_data *out, size_t *filled,
                                         isosurf_error *err);

/* ------------------------------------------------------------------------ */
/* Synthetic fields                                                         */
/* ------------------------------------------------------------------------ */

/*
 * Synthetic f32 fields on an n^3 grid covering [-1, 1]^3 (spacing 2/(n-1),
 * origin -1; sample i sits at p = -1 + 2*i/(n-1) on each axis), object =
 * high values:
 *   sphere     0.75 - |p|                       level 0: radius 0.75
 *   torus      0.25 - dist to circle r=0.55     level 0: R 0.55, r 0.25
 *   gyroid     sin x cos y + sin y cos z + sin z cos x, x = 4*pi*(p+1)
 *              (4 periods across the grid)      level 0: reaches the border
 *   metaballs  sum of 6 seeded Gaussians         level 0.5: closed
 *   saddle     x^2 - y^2 - z                    level 0: reaches the border
 *   noise      seeded smooth value noise, 8 lattice cells per axis, in [-1, 1]
 *              level 0: reaches the border
 *   box        minus the signed distance to the box with center
 *              (0.0123, -0.0217, 0.0311) and half-widths
 *              (0.4571, 0.5523, 0.4933)      level 0: sharp edges and corners
 *   csg        box union sphere: max(box, 0.3 - |p - s|), the sphere centered
 *              at s = (0.4694, -0.0217, 0.0311), the center of the box's +x
 *              face                           level 0: area box + pi 0.3^2,
 *              volume box + half ball; sharp edges, corners and a concave
 *              circular crease where sphere and face meet
 */
typedef enum isosurf_field_kind {
    ISOSURF_FIELD_SPHERE = 0,
    ISOSURF_FIELD_TORUS = 1,
    ISOSURF_FIELD_GYROID = 2,
    ISOSURF_FIELD_METABALLS = 3,
    ISOSURF_FIELD_SADDLE = 4,
    ISOSURF_FIELD_NOISE = 5,
    ISOSURF_FIELD_BOX = 6,
    ISOSURF_FIELD_CSG = 7
} isosurf_field_kind;

#define ISOSURF_FIELD_COUNT 8

/* Analytic facts of a field at its natural level; NaN where unknown. */
typedef struct isosurf_field_info {
    const char *name;
    double level;   /* the natural level */
    double area;    /* analytic surface area at that level, or NaN */
    double volume;  /* analytic enclosed volume, or NaN */
    int genus;      /* genus of the closed surface, or -1 */
    int closed;     /* 1 if the level set stays inside the grid */
} isosurf_field_info;

/* Parses "sphere", "torus", ... Returns 1 on success, 0 if unknown. */
int isosurf_field_parse(const char *name, isosurf_field_kind *out);
/* Facts about a field; NULL for an unknown kind. */
const isosurf_field_info *isosurf_field_get_info(isosurf_field_kind kind);

/* Samples a field on an n^3 grid (n >= 2). `seed` varies metaballs and noise
 * (0 is a valid seed). Output is the same bytes for the same kind, n and seed
 * (any thread count).
 *   metaballs: exp(-|p - c|^2 / (2 s^2)) summed over 6 balls with centers c
 *              uniform in |c| <= 0.45 and s uniform in [0.12, 0.2], drawn from
 *              splitmix64(seed); the sum is below 0.14 on the border.
 *   noise:     9^3 lattice values uniform in [-1, 1) from splitmix64, on the
 *              points -1 + l/4, interpolated trilinearly with the quintic fade
 *              6t^5 - 15t^4 + 10t^3.
 * Errors: INVALID_ARGUMENT (n < 2, unknown kind), TOO_LARGE (n^3 overflows),
 * NO_MEMORY. */
isosurf_status isosurf_field_generate(isosurf_field_kind kind, size_t n, uint64_t seed,
                                      isosurf_volume_data *out,
                                      const isosurf_allocator *allocator, isosurf_error *err);

/* The exact value of a field at any world point p (the generator samples the
 * same formula at the grid points, rounded to float) and, when `gradient` is
 * not NULL, its exact gradient (for Hermite data: see the dc method). Where
 * the gradient jumps (the box's edges, corners and medial planes, the
 * sphere's center) it is one of the one-sided gradients. Reentrant; metaballs
 * redraw their balls from `seed` on every call. Errors: INVALID_ARGUMENT
 * (unknown kind, p or value NULL), UNSUPPORTED for noise (a lattice, with no
 * closed form). */
isosurf_status isosurf_field_eval(isosurf_field_kind kind, uint64_t seed, const double p[3],
                                  double *value, double gradient[3], isosurf_error *err);

/* ------------------------------------------------------------------------ */
/* Volume files                                                             */
/* ------------------------------------------------------------------------ */

typedef enum isosurf_volume_format {
    ISOSURF_VOLUME_FORMAT_AUTO = 0, /* from the extension / magic bytes */
    ISOSURF_VOLUME_FORMAT_RAW = 1,
    ISOSURF_VOLUME_FORMAT_NRRD = 2, /* .nrrd, .nhdr */
    ISOSURF_VOLUME_FORMAT_NIFTI = 3, /* .nii, .nii.gz (NIfTI-1 and -2) */
    ISOSURF_VOLUME_FORMAT_NPY = 4,  /* .npy */
    /* Read only, except .mha, which is also written. */
    ISOSURF_VOLUME_FORMAT_METAIMAGE = 5, /* .mha, .mhd (MetaImage) */
    ISOSURF_VOLUME_FORMAT_VTK = 6,       /* .vtk (VTK legacy STRUCTURED_POINTS) */
    ISOSURF_VOLUME_FORMAT_VTI = 7,       /* .vti (VTK XML ImageData) */
    ISOSURF_VOLUME_FORMAT_TIFF = 8,      /* .tif, .tiff (multi-page stack, or a folder of
                                            slices; needs libtiff) */
    ISOSURF_VOLUME_FORMAT_DICOM = 9,     /* a folder of DICOM slices, or one .dcm file
                                            (needs DCMTK) */
    ISOSURF_VOLUME_FORMAT_HDF5 = 10,     /* .h5, .hdf5: one 3-D dataset (needs libhdf5,
                                            loaded on first use) */
    ISOSURF_VOLUME_FORMAT_NETCDF = 11,   /* .nc (NetCDF-3/4), a .zarr folder (Zarr v2): one
                                            3-D variable (needs libnetcdf, loaded on first
                                            use) */
    ISOSURF_VOLUME_FORMAT_SEGY = 12      /* .sgy, .segy: a post-stack cube, inline x crossline
                                            x sample (needs libsegyio, loaded on first use) */
} isosurf_volume_format;

/* Options for raw files (ignored by self-describing formats unless noted).
 * All-zero means: format from the extension, no raw layout. */
typedef struct isosurf_read_options {
    isosurf_volume_format format;
    size_t raw_dims[3];         /* required for raw */
    isosurf_dtype raw_dtype;    /* used when raw_dims is set */
    int raw_big_endian;         /* 0: little endian */
    uint64_t raw_offset;        /* bytes skipped before the samples */
    const isosurf_allocator *allocator;
    size_t max_bytes;           /* 0: no limit; else a file whose samples need more
                                   fails with TOO_LARGE before anything is allocated */
    unsigned flags;             /* ISOSURF_READ_* */
    /* HDF5: the dataset's path in the file ("/group/data"). NULL: the part
     * of `path` after "FILE.h5:" ("scan.h5:/group/data"), else the file's
     * only 3-D numeric dataset. NetCDF and Zarr: the variable's name (NULL:
     * the only 3-D variable that is not a coordinate variable). */
    const char *dataset;
    /* With ISOSURF_READ_TIME in flags: the step read from a 4-D input (a
     * NetCDF/Zarr variable or HDF5 dataset of dims (t, z, y, x), a NIfTI
     * with dim[4] > 1); 0-based. Without the flag a 4-D input with more
     * than one step is an error naming its step count; with it, a 3-D input
     * is one (no time axis). */
    size_t time;
} isosurf_read_options;

/* ISOSURF_READ_MAP: where a file stores its samples uncompressed, in the
 * host's byte order, at an offset that is a multiple of the sample size (raw,
 * NRRD raw encoding, .npy, NIfTI), map them from the file (a private,
 * copy-on-write mapping) instead of copying them into allocated memory: no
 * read pass, and no fresh pages to fault in and zero. Other files are read as
 * usual. The mapping reads the file as it is when touched: a file truncated
 * by another process while mapped makes the next access fault (SIGBUS), so
 * map only files nobody rewrites meanwhile (the CLI maps its inputs). */
enum { ISOSURF_READ_MAP = 1u << 0 };
/* ISOSURF_READ_TIME: read step isosurf_read_options.time of a 4-D input. */
enum { ISOSURF_READ_TIME = 1u << 1 };

/* Reads a volume file into library-owned samples converted to native byte
 * order. Every header field is checked against the file size and against
 * overflow before anything is allocated. NIfTI scl_slope/scl_inter go to
 * value_scale/value_offset. Errors: IO, FORMAT, UNSUPPORTED, TOO_LARGE,
 * NO_MEMORY; the message names the file and the field.
 * NumPy axis order: a C-order array of shape (a, b, c) is nz = a, ny = b,
 * nx = c (the last axis is x); a Fortran-order one is nx = a, ny = b, nz = c
 * (the first axis is x). 2-D shapes give nz = 1, 1-D shapes ny = nz = 1.
 * Orientation (out->space, out->direction; view.origin is the world point
 * of sample (0, 0, 0)):
 *   NIfTI-1/-2: RAS. The sform when sform_code > 0 (spacing: the norms of
 *     the columns of its 3x3 part, direction: the columns normalised, so a
 *     sheared sform is reproduced exactly), else the qform when
 *     qform_code > 0 (the quaternion's rotation, its third column times
 *     qfac = pixdim[0] (-1, else 1); spacing |pixdim[1..3]|), else UNKNOWN.
 *   NRRD: "space" RAS / LPS (and the -time variants) as such, LAS converted
 *     to RAS (x negated); other spaces, or "space dimension: 3" alone,
 *     OTHER; spacing and direction from "space directions", origin from
 *     "space origin". No space field: UNKNOWN, as before.
 *   MetaImage: LPS (ITK's convention), direction from TransformMatrix
 *     (aliases Rotation, Orientation; the first NDims numbers are axis 0's
 *     world vector, as ITK writes them), identity without one;
 *     AnatomicalOrientation is informative and not applied.
 *   VTK XML ImageData: OTHER with its Direction (row major, VTK 9) when the
 *     file has one, else UNKNOWN. A .vti extent that does not start at 0
 *     moves the origin to the first sample: origin + D (extent_min * spacing).
 *   DICOM: LPS, direction from ImageOrientationPatient (below).
 *   VTK legacy, NumPy, raw, TIFF: UNKNOWN.
 * A direction that is not finite, has a zero column or is singular is a
 * FORMAT error naming the file and the field. TIFF: page k is slice
 * z = k, spacing 1, origin 0; UNSUPPORTED in builds without libtiff.
 * A folder `path` is a stack of slice files, DICOM or TIFF by its files'
 * magic bytes: TIFF files in the natural order of their names; DICOM
 * slices sorted by ImagePositionPatient along their normal (README:
 * Formats), with space LPS, `direction` from ImageOrientationPatient and
 * RescaleSlope/Intercept as value_scale/value_offset; UNSUPPORTED in builds
 * without DCMTK. Errors name the offending file. */
isosurf_status isosurf_read_volume(const char *path, const isosurf_read_options *options,
                                   isosurf_volume_data *out, isosurf_error *err);

/* Writes a volume (any view; strides honoured) in the format given or taken
 * from the extension: .raw (samples only), .nrrd (raw encoding), .nrrd with
 * gzip when path ends in .nrrd and ISOSURF_WRITE_GZIP is set, .nii, .nii.gz,
 * .npy. The file is written to a temporary name in the same folder and renamed
 * on success, so a failed write leaves no file and never clobbers an existing
 * one. value_scale/value_offset are stored where the format allows (NIfTI);
 * other formats fail with UNSUPPORTED unless they are 1 and 0.
 * Samples are written little endian; .raw and .npy store no spacing or
 * origin; .nrrd with ISOSURF_WRITE_ASCII writes ascii samples; .mha is
 * MetaImage with LOCAL raw data (.mhd, .vtk, .vti and TIFF are read only:
 * UNSUPPORTED). */
enum {
    ISOSURF_WRITE_GZIP = 1u << 0,
    ISOSURF_WRITE_ASCII = 1u << 1,
    /* isosurf_mesh_stream_open only: the mesh's memory is given back to the
     * system as its parts are written (whole 2 MiB pages of its arrays,
     * madvise MADV_DONTNEED), for a caller that needs no more of the mesh
     * than its counts: the arrays' contents are undefined afterwards. The
     * page cache then reuses that memory, which on a VM is cheaper than
     * memory touched for the first time. */
    ISOSURF_WRITE_RELEASE_MESH = 1u << 2,
    /* Mesh, label mesh and volume writers and isosurf_mesh_stream_open: the
     * commit does not wait for the disk (no fsync, no early writeback). The
     * file is still renamed into place only once the system has all of its
     * bytes, so a failed or killed writer leaves no partial file; but a
     * crash of the system soon after may leave it empty or cut short. For
     * output that can be made again, on disks where the wait is long. */
    ISOSURF_WRITE_NO_SYNC = 1u << 3
};

isosurf_status isosurf_write_volume(const char *path, const isosurf_volume *volume,
                                    isosurf_volume_format format, unsigned flags,
                                    isosurf_error *err);

/* As isosurf_write_volume, and stores `level` (the isovalue the volume is
 * meant for, e.g. a synthetic field's natural level) with the samples where
 * the format has a place for it: NRRD, as the key/value line
 * "isosurf level:=LEVEL" (%.17g; other readers skip key/value lines). Other
 * formats are written exactly as by isosurf_write_volume, without it.
 * Errors: those of isosurf_write_volume; INVALID_ARGUMENT for a level that
 * is not finite. */
isosurf_status isosurf_write_volume_level(const char *path, const isosurf_volume *volume,
                                          isosurf_volume_format format, unsigned flags,
                                          double level, isosurf_error *err);
/* The level isosurf_write_volume_level stored in the NRRD file `path`: 1 with
 * *level set, or 0 when there is none (not a NRRD file, no such line in its
 * header, unreadable). Reads only the header. */
int isosurf_read_volume_level(const char *path, double *level);

/* ------------------------------------------------------------------------ */
/* Mesh files                                                               */
/* ------------------------------------------------------------------------ */

typedef enum isosurf_mesh_format {
    ISOSURF_MESH_FORMAT_AUTO = 0, /* from the extension */
    ISOSURF_MESH_FORMAT_STL = 1,
    ISOSURF_MESH_FORMAT_OBJ = 2,
    ISOSURF_MESH_FORMAT_PLY = 3,
    ISOSURF_MESH_FORMAT_GLB = 4,  /* binary glTF 2.0 (write only) */
    ISOSURF_MESH_FORMAT_VTP = 5,  /* VTK XML PolyData (write only) */
    ISOSURF_MESH_FORMAT_GIFTI = 6, /* GIfTI surface .gii (write only) */
    ISOSURF_MESH_FORMAT_OFF = 7,   /* Geomview OFF, ASCII (read and write) */
    ISOSURF_MESH_FORMAT_VTK = 8    /* legacy VTK PolyData .vtk (read and write) */
} isosurf_mesh_format;

/* The format named by a path's extension (.stl .obj .ply .glb .vtp .gii,
 * any case); ISOSURF_MESH_FORMAT_AUTO when it is none of them. */
isosurf_mesh_format isosurf_mesh_format_from_path(const char *path);
/* "stl", "obj", "ply", "glb", "vtp", "gii", "off", "vtk"; NULL for others. */
const char *isosurf_mesh_format_name(isosurf_mesh_format format);

/* Writes a mesh: STL (binary, or ASCII with ISOSURF_WRITE_ASCII; facet
 * normals from the triangle), OBJ (v, vn if normals, f with v//vn), PLY
 * (binary little endian, or ASCII; nx ny nz if normals). Atomic like
 * isosurf_write_volume. ASCII floats are printed with "%.9g" and read back
 * bit-exact. A mesh whose `space` is RAS or LPS names it as 3D Slicer
 * reads it: "SPACE=LPS" in the STL header (after "solid" in ASCII),
 * "comment SPACE=LPS" in PLY, "# SPACE=LPS" in the OBJ's first comment
 * lines, a field data string array SPACE in VTP, asset.extras.SPACE in GLB,
 * GIfTI's CoordinateSystemTransformMatrix (RAS: NIFTI_XFORM_SCANNER_ANAT;
 * LPS: NIFTI_XFORM_UNKNOWN with diag(-1, -1, 1, 1) to scanner space);
 * "# SPACE=LPS" after OFF's keyword line;
 * other meshes are written exactly as before. A mesh attribute "color" (3
 * or 4 components in [0, 1]) is written to PLY as uchar red green blue
 * [alpha]. OFF: "OFF", the counts, "x y z" lines, "3 a b c" lines.
 * Legacy VTK PolyData (.vtk): version 3.0, BINARY (big-endian) or ASCII,
 * POINTS float, POLYGONS, POINT_DATA NORMALS; "SPACE=LPS" in the title.
 * Errors: UNSUPPORTED (unknown extension with FORMAT_AUTO, or
 * ISOSURF_WRITE_GZIP), FORMAT (an index >= vertex_count; checked before any
 * file is created), TOO_LARGE (STL with more than 2^32-1 triangles), IO,
 * NO_MEMORY (the output buffer comes from mesh->allocator). */
isosurf_status isosurf_write_mesh(const char *path, const isosurf_mesh *mesh,
                                  isosurf_mesh_format format, unsigned flags, isosurf_error *err);

/*
 * A mesh written while it is extracted: binary PLY with the bytes
 * isosurf_write_mesh gives the finished mesh, put in place as the
 * extraction reports its parts, so that writing overlaps the extraction
 * and the wait after it is for the last part only. Open it, pass
 * isosurf_mesh_stream_hooks(stream) as isosurf_extract_options.stream (or
 * call begin and ready from hooks of your own, after a map to world
 * coordinates say), then commit once isosurf_extract has returned
 * ISOSURF_OK, or abort. Atomic like isosurf_write_mesh: a temporary file
 * beside `path`, renamed over it at the commit; an abort or a failed commit
 * removes it and leaves `path` as it was. Two threads of its own write
 * and flush to the disk as they go.
 * open: format PLY or AUTO with a .ply path; flags 0,
 * ISOSURF_WRITE_RELEASE_MESH, ISOSURF_WRITE_NO_SYNC. Errors: UNSUPPORTED
 * (another format, ISOSURF_WRITE_ASCII or GZIP, a path that is a device or
 * FIFO: write those with isosurf_write_mesh), IO, NO_MEMORY.
 * begin: the mesh at its final counts, `space` as the file should name it
 * (isosurf_write_mesh); its arrays must stay in place until the commit.
 * Returns nonzero if the writer cannot start (the commit then fails).
 * ready: vertices [v0, v1) and triangles [t0, t1) are final; any thread.
 * abandon: stop using the mesh at once (the commit then fails).
 * commit: waits for the writes, syncs, renames. Errors: IO (naming the
 * path and the cause), INVALID_ARGUMENT (parts of the mesh never
 * reported). Frees the stream either way; so does abort (NULL is a no-op).
 */
typedef struct isosurf_mesh_stream isosurf_mesh_stream;
isosurf_status isosurf_mesh_stream_open(const char *path, isosurf_mesh_format format,
                                        unsigned flags, isosurf_mesh_stream **out,
                                        isosurf_error *err);
int isosurf_mesh_stream_begin(isosurf_mesh_stream *stream, const isosurf_mesh *mesh);
void isosurf_mesh_stream_ready(isosurf_mesh_stream *stream, size_t v0, size_t v1, size_t t0,
                               size_t t1);
void isosurf_mesh_stream_abandon(isosurf_mesh_stream *stream);
isosurf_extract_stream isosurf_mesh_stream_hooks(isosurf_mesh_stream *stream);
isosurf_status isosurf_mesh_stream_commit(isosurf_mesh_stream *stream, isosurf_error *err);
void isosurf_mesh_stream_abort(isosurf_mesh_stream *stream);

/* Reads an STL (binary or ASCII; the triangle soup is welded by exact
 * position), OBJ (v/vt/vn forms, polygons fan-triangulated, negative indices)
 * or PLY (ascii, binary little and big endian; vertex x y z [nx ny nz], face
 * vertex_indices lists of any integer type, polygons fan-triangulated).
 * FORMAT_AUTO takes the extension, else sniffs PLY and STL contents.
 * Normals: none for STL; for OBJ only when every face corner names a vn and
 * each vertex gets a single normal. `out` is owned by the caller (free with
 * isosurf_mesh_free) and zeroed on error. Errors: IO, FORMAT (the message
 * names the file, the element or line, and the value), UNSUPPORTED,
 * TOO_LARGE, NO_MEMORY. Text numbers are parsed in the "C" locale's
 * format, so keep LC_NUMERIC at "C".
 * Also read: OFF (ASCII, [ST][C][N]OFF keyword optional, polygons
 * fan-triangulated, per-vertex normals and colours read past) and legacy
 * VTK PolyData (ASCII or BINARY, POINTS float or double, POLYGONS and
 * TRIANGLE_STRIPS in the classic or version-5 OFFSETS/CONNECTIVITY layout,
 * POINT_DATA NORMALS; other datasets are FORMAT errors). The SPACE
 * tag the writers put in the file (isosurf_write_mesh: RAS or LPS, as 3D
 * Slicer writes it) sets out->space; files without one read as UNKNOWN.
 * A PLY's vertex colours (red green blue [alpha]) become the attribute
 * "color" (3 or 4 components in [0, 1]; integer channels divided by 255,
 * ushort by 65535). */
isosurf_status isosurf_read_mesh(const char *path, isosurf_mesh_format format,
                                 const isosurf_allocator *allocator, isosurf_mesh *out,
                                 isosurf_error *err);

/* ------------------------------------------------------------------------ */
/* Label maps                                                               */
/* ------------------------------------------------------------------------ */

/* All-zero means the defaults. */
typedef struct isosurf_label_options {
    int threads;                        /* <= 0: every processor; the same bytes for any */
    const isosurf_allocator *allocator; /* NULL: the default allocator */
    int32_t background;                 /* the label that is no object; 0 by default */
    const int32_t *labels;              /* only these labels (others count as background);
                                           NULL: every label but the background */
    size_t label_count;                 /* entries of `labels` */
    unsigned relax_iterations;          /* constrained relaxation (below); 0: none */
} isosurf_label_options;

/* One welded mesh of every interface of a label map. `mesh` has no normals.
 * triangle_labels holds 2 labels per triangle: [2t] the label in front of
 * triangle t (on the side its normal points to, the counter-clockwise
 * side) and [2t + 1] the label behind it (inside). Against the background
 * the background is in front; between two labels the smaller one is behind.
 * `labels` lists the labels that have a surface, ascending (the background
 * never). Free with isosurf_label_mesh_free. */
typedef struct isosurf_label_mesh {
    isosurf_mesh mesh;
    int32_t *triangle_labels;
    int32_t *labels;
    size_t label_count;
} isosurf_label_mesh;

/*
 * Extracts the surfaces of an integer label volume (u8, i8, u16, i16, u32,
 * i32; raw values, value_scale and value_offset ignored) by multi-label
 * surface nets: one polygon per grid edge whose two samples carry different
 * labels, around the edge, joining dual vertices of the four cells around
 * it. Outside the grid counts as background, so labels touching the border
 * are closed there too. Guarantees (tests/test_labels.c):
 *   - the surface of a label L (the triangles whose pair holds L, flipped
 *     where L is in front; isosurf_label_surface) is closed, manifold (no
 *     non-manifold edge) and oriented outward;
 *   - neighbouring labels share their interface: one triangle serves both,
 *     so their surfaces have the same vertices there, with no gap or
 *     overlap; no triangle has two equal labels;
 *   - output is the same bytes for every thread count.
 * Construction: in each cell the crossed edges are grouped into vertices by
 * joining, on each of the six faces, the crossed sides of the face, except
 * where two diagonal corners carry the same label and the two others do not
 * (the face's crossings then form two pairs, each around one of the other
 * corners, so the diagonal label stays connected through the face; where
 * both diagonals qualify, the diagonal of the smaller label wins, and a
 * foreground label always wins against the background). A cell gets one
 * vertex per group, at the mean of the midpoints of its edges; a face split
 * into two pairs gets one vertex per pair on the face (the mean of its two
 * sides' midpoints), inserted into the polygons that cross the face, and a
 * polygon with such face vertices is fanned around the midpoint of its
 * grid edge. Other polygons are quads, cut along the diagonal giving the
 * better-shaped pair of triangles. With relax_iterations > 0, that many
 * iterations of constrained relaxation follow (as sn's: every vertex to the
 * mean of its neighbours along triangle edges, from the previous iteration's
 * positions, then a cell vertex clamped into its cell shrunk by
 * ISOSURF_EDGE_MARGIN, a face vertex onto its face, an edge midpoint onto its
 * edge), smoothing the terraces; the triangles stay the same, so do the
 * guarantees. Not guaranteed: no non-manifold vertex
 * (a cell vertex may join two pieces of one label's surface at one point).
 * Memory: an int32 copy of the labels with its padding (4 bytes a sample),
 * two layers of cell records, and the mesh. Serial: `threads` is accepted
 * and does not change the output.
 * Errors: INVALID_ARGUMENT (a bad view, a float sample type, a u32 label
 * above 2147483647), TOO_LARGE (more than 2^32 - 1 vertices), NO_MEMORY.
 */
isosurf_status isosurf_extract_labels(const isosurf_volume *volume,
                                      const isosurf_label_options *options,
                                      isosurf_label_mesh *out, isosurf_error *err);
/* Frees the buffers and zeroes the struct; NULL and zeroed structs are fine. */
void isosurf_label_mesh_free(isosurf_label_mesh *mesh);

/* The surface of one label from any mesh with per-triangle label pairs (2
 * per triangle, [front, back] as above): the triangles whose pair holds
 * `label`, flipped where it is the front label, so the result winds outward
 * from the label; its vertices are those the triangles use, in their order
 * in `mesh`. Normals are not copied. `out` (from `allocator`, NULL: the
 * default allocator) is zeroed on error. An absent label gives an empty mesh. Errors: FORMAT
 * (an index out of range), NO_MEMORY. */
isosurf_status isosurf_label_surface(const isosurf_mesh *mesh, const int32_t *triangle_labels,
                                     int32_t label, const isosurf_allocator *allocator,
                                     isosurf_mesh *out, isosurf_error *err);

/* isosurf_label_surfaces hands each surface to this; it may take the
 * surface's arrays over (then zero *surface), else they are freed after the
 * call. A status other than ISOSURF_OK stops the walk and is returned. */
typedef isosurf_status (*isosurf_label_surface_fn)(void *user, size_t index, int32_t label,
                                                   isosurf_mesh *surface, isosurf_error *err);

/* The surfaces of labels[0, label_count), each exactly as
 * isosurf_label_surface gives it, handed to `each` in that order: one pass
 * buckets the triangles by label, so all of them cost about one pass over
 * the mesh (not one per label). Errors as isosurf_label_surface, and those
 * of `each`. */
isosurf_status isosurf_label_surfaces(const isosurf_mesh *mesh, const int32_t *triangle_labels,
                                      const int32_t *labels, size_t label_count,
                                      isosurf_label_surface_fn each, void *user,
                                      const isosurf_allocator *allocator, isosurf_error *err);

/* Writes a label mesh: PLY (binary or ASCII with ISOSURF_WRITE_ASCII) with
 * face properties "int label_front" and "int label_back" after the indices;
 * VTP with CellData Int32 arrays label_front and label_back; the other
 * formats (STL, OBJ, GLB, GIfTI) hold the geometry only, written as
 * isosurf_write_mesh does. Atomic, errors as isosurf_write_mesh. */
isosurf_status isosurf_write_label_mesh(const char *path, const isosurf_label_mesh *mesh,
                                        isosurf_mesh_format format, unsigned flags,
                                        isosurf_error *err);

/* Reads a mesh as isosurf_read_mesh does and, from a PLY whose face element
 * has integer properties label_front and label_back, the label pairs:
 * triangle_labels (a polygon's pair on each of its triangles) and `labels`,
 * every distinct label of the file ascending (the file does not say which
 * one is the background). Without them triangle_labels and labels are NULL.
 * Free with isosurf_label_mesh_free. Errors: those of isosurf_read_mesh. */
isosurf_status isosurf_read_label_mesh(const char *path, const isosurf_allocator *allocator,
                                       isosurf_label_mesh *out, isosurf_error *err);

/* ------------------------------------------------------------------------ */
/* Rendering                                                                */
/* ------------------------------------------------------------------------ */

typedef enum isosurf_view {
    ISOSURF_VIEW_ISO = 0,   /* from (+x, -y, +z), z up: the default */
    ISOSURF_VIEW_FRONT = 1, /* from -y, z up */
    ISOSURF_VIEW_SIDE = 2,  /* from +x, z up */
    ISOSURF_VIEW_TOP = 3,   /* from +z, y up */
    ISOSURF_VIEW_ALL = 4    /* a 2x2 sheet: iso, front, side, top */
} isosurf_view;

typedef enum isosurf_color {
    ISOSURF_COLOR_PLAIN = 0, /* one color, shaded */
    ISOSURF_COLOR_NORMAL = 1, /* the world normal as RGB (0.5 + 0.5 n), shaded */
    ISOSURF_COLOR_LABEL = 2,  /* each triangle in the color of the label behind it
                                 (triangle_labels[2t + 1]; isosurf_label_color), shaded
                                 flat with the face normal */
    ISOSURF_COLOR_ATTRIBUTE = 3 /* the mesh's attribute color_attribute (a vector's
                                 length) through the viridis map, its finite range
                                 from end to end, shaded; a colour bar at the right
                                 with the range written (isosurf_render only) */
} isosurf_color;

typedef struct isosurf_render_options {
    int width, height;                  /* pixels; 0: 1024 x 768 */
    isosurf_view view;
    isosurf_color color;
    const isosurf_allocator *allocator; /* NULL: the default allocator */
    const int32_t *triangle_labels;     /* 2 per triangle, [front, back] (isosurf_label_mesh);
                                           needed by ISOSURF_COLOR_LABEL; NULL: none */
    const char *color_attribute;        /* ISOSURF_COLOR_ATTRIBUTE: the attribute's name */
} isosurf_render_options;

/* The color ISOSURF_COLOR_LABEL gives a label, before shading: a fixed
 * palette walking the hue by the golden ratio (hue = frac(0.1 + 0.618034
 * label), saturation 0.6, value 0.95), so neighbouring label numbers get
 * distinct colors and a label the same color in every picture. */
void isosurf_label_color(int32_t label, uint8_t rgb[3]);

/* An RGB image, rows top to bottom, 3 bytes a pixel. `scale` and
 * `center` say where the framing put the world (single views): a world
 * point p maps to pixel coordinates center + scale * (p . right, -p . up)
 * relative to the bounding box's center. */
typedef struct isosurf_image {
    int width, height;
    uint8_t *rgb;
    double scale;      /* pixels per world unit */
    double center[2];  /* pixel coordinates of the bounding box's center */
    isosurf_allocator allocator;
    double color_min, color_max; /* ISOSURF_COLOR_ATTRIBUTE: the bar's range; else 0 */
} isosurf_image;

/*
 * Renders a mesh with a z-buffer rasterizer: orthographic projection framed
 * on the bounding box (5% margin), Lambert shading with a headlight plus
 * ambient light (two-sided), vertex normals interpolated when the mesh has
 * them (else face normals), 2x2 supersampling, white background. The same
 * mesh and options give the same bytes. Errors: INVALID_ARGUMENT (sizes
 * outside 16..16384, bad enums, ISOSURF_COLOR_LABEL without
 * triangle_labels, ISOSURF_COLOR_ATTRIBUTE naming no attribute of the
 * mesh), NO_MEMORY.
 */
isosurf_status isosurf_render(const isosurf_mesh *mesh, const isosurf_render_options *options,
                              isosurf_image *out, isosurf_error *err);
void isosurf_image_free(isosurf_image *image);
/* Writes an image as PNG (8-bit RGB, through libpng), atomically like the
 * mesh writers. Errors: IO. */
isosurf_status isosurf_write_png(const char *path, const isosurf_image *image,
                                 isosurf_error *err);

/* ------------------------------------------------------------------------ */
/* Browser viewer                                                           */
/* ------------------------------------------------------------------------ */

typedef struct isosurf_html_view_options {
    isosurf_view view;   /* the first (and reset) view: iso, front, side or top */
    isosurf_color color; /* plain or normal, as in isosurf_render */
    const char *title;   /* the page title and info line, e.g. the file name; NULL: "mesh" */
    const int32_t *triangle_labels; /* 2 per triangle, [front, back]; needed by
                                       ISOSURF_COLOR_LABEL (as in isosurf_render) */
} isosurf_html_view_options;

/*
 * Writes one self-contained HTML page that shows the mesh in a browser with
 * WebGL: no server, no network, no external scripts or fonts. The mesh is
 * embedded as base64 of little-endian Float32 positions (and normals, when
 * the mesh has them; else the page computes area-weighted ones) and Uint32
 * indices. Drag orbits, the wheel zooms, right- or shift-drag pans,
 * double-click or R resets; orthographic, framed on the bounding box like
 * isosurf_render, headlight Lambert plus ambient shading, two-sided.
 * Written atomically (a temporary file renamed on success). Errors:
 * INVALID_ARGUMENT (an index out of range, a non-finite position, a bad
 * enum or ISOSURF_VIEW_ALL, ISOSURF_COLOR_LABEL without triangle_labels), TOO_LARGE (a buffer longer than a browser
 * string holds: more than 33 554 430 vertices or triangles), IO.
 */
isosurf_status isosurf_write_html_view(const char *path, const isosurf_mesh *mesh,
                                       const isosurf_html_view_options *options,
                                       isosurf_error *err);

/* A level the page of a volume marks over its histogram (a suggestion). */
typedef struct isosurf_html_level_mark {
    const char *name; /* "otsu", "bone", ... */
    double level;     /* a physical value */
} isosurf_html_level_mark;

/* The samples a volume page holds at most unless max_samples says more:
 * 2^25 (a 322^3 grid), whose mesh the browser re-extracts in well under a
 * second. */
#define ISOSURF_HTML_VOLUME_MAX_SAMPLES ((size_t)1 << 25)
/* The most samples max_samples may allow: 2^28 (1 GiB of float samples in
 * the page's WebAssembly memory of at most 4 GiB, beside the mesh). */
#define ISOSURF_HTML_VOLUME_HARD_MAX_SAMPLES ((size_t)1 << 28)

/* All-zero means the defaults. */
typedef struct isosurf_html_volume_options {
    isosurf_view view;      /* the first (and reset) view */
    const char *title;      /* the page title, e.g. the file name; NULL: "volume" */
    isosurf_method method;  /* the first method: mc33 (0), mc or sn */
    int have_level;         /* nonzero: `level` is the first level; else the first
                               mark's, else the middle of the value range */
    double level;           /* a physical value */
    size_t max_samples;     /* 0: ISOSURF_HTML_VOLUME_MAX_SAMPLES */
    const uint64_t *histogram; /* histogram_bins counts over [histogram_min,
                               histogram_max] drawn under the slider; NULL: none */
    size_t histogram_bins;
    double histogram_min, histogram_max;
    const isosurf_html_level_mark *marks; /* mark_count marks; NULL: none */
    size_t mark_count;
} isosurf_html_volume_options;

/*
 * Writes one self-contained HTML page that re-extracts the volume's
 * isosurface in the browser as a level slider moves: the samples (their
 * type, deflate-compressed), the extraction core compiled to WebAssembly
 * (wasm/), and the viewer of isosurf_write_html_view (orbit, zoom, pan,
 * reset); a method choice (mc33, mc, sn), the counts and the time of each
 * extraction, and PLY and GLB downloads of the mesh as isosurf_extract
 * followed by isosurf_mesh_to_world (LPS) and isosurf_write_mesh give it.
 * docs/browser.md describes the page and its scripting hook
 * (window.isosurfView). The page goes through an atomic file.
 * Errors: UNSUPPORTED (this library was built without emscripten, so it has
 * no WebAssembly core), TOO_LARGE (more samples than max_samples, or a
 * max_samples above ISOSURF_HTML_VOLUME_HARD_MAX_SAMPLES), INVALID_ARGUMENT
 * (a bad view, method or level; a non-finite mark), NO_MEMORY, IO.
 */
isosurf_status isosurf_write_html_volume_view(const char *path, const isosurf_volume_data *volume,
                                              const isosurf_html_volume_options *options,
                                              isosurf_error *err);

/* ------------------------------------------------------------------------ */
/* Threads and small utilities                                              */
/* ------------------------------------------------------------------------ */

/* The most threads one call runs; a larger `threads` option runs this many
 * (output is the same for every thread count, so nothing else changes). */
#define ISOSURF_MAX_THREADS 1024

/*
 * The number of threads the library runs for a `threads` option of
 * `requested`: `requested` itself when it is positive, at most
 * ISOSURF_MAX_THREADS; for 0 or a negative value, every processor OpenMP
 * sees (omp_get_num_procs(), at least 1, at most ISOSURF_MAX_THREADS). A
 * build without OpenMP always runs one thread and returns 1. Thread safe.
 */
int isosurf_thread_count(int requested);

/*
 * Writes `bytes` for a message into buf, in binary units: "512 bytes",
 * "1.5 KiB", "2.0 GiB" (one decimal above 1023 bytes). Returns buf. Thread
 * safe; never fails.
 */
const char *isosurf_format_bytes(size_t bytes, char buf[32]);

/* ------------------------------------------------------------------------ */
/* Extraction in parts (issue 25): one mesh from many processes             */
/* ------------------------------------------------------------------------ */

/*
 * Every method but dc's adaptive octree runs in two passes over the
 * z-layers of cells (layer k: the cells between sample planes k and k + 1;
 * a grid of nz planes has nz - 1 layers), and the whole mesh is the
 * concatenation of the layers' vertices and triangles in layer order. A part is a range of layers
 * [z0, z1); the parts of a split of [0, nz - 1) into consecutive ranges,
 * extracted anywhere (other processes, other machines: the library knows
 * no transport) and concatenated in order, give byte for byte the mesh
 * isosurf_extract gives for the whole grid, with the same options and any
 * thread counts.
 *
 *   nz        samples along z of the whole grid
 *   view_z    the whole grid's plane number of the view's first plane
 *   z0, z1    the part's layers, 0 <= z0 <= z1 <= nz - 1 (z0 == z1: empty)
 *   vertex_offset
 *             added to every index of the part's triangles: the number of
 *             vertices of all parts before this one (0: indices relative
 *             to the part's first vertex)
 */
typedef struct isosurf_part {
    size_t nz;
    size_t view_z;
    size_t z0, z1;
    size_t vertex_offset;
} isosurf_part;

/*
 * The sample planes [*p0, *p1) of the whole grid that the view of a part
 * must hold (with or without normals: one rule). mc, mc33, mt: the part's
 * planes, those of the layer after it (whose vertex numbers its triangles
 * refer to), and two below and three above for the normals' differences
 * and ISOSURF_INTERP_CUBIC's samples beyond the edges (one rule for every
 * interp): [z0 - 2, z1 + 3). sn, dc, mdc: the layer before the part
 * too (its triangles join the previous part's vertices), and the planes
 * dc's gradients reach: [z0 - 3, z1 + 3). Clamped to [0, nz). An unknown
 * method: UNSUPPORTED.
 */
isosurf_status isosurf_part_planes(isosurf_method method, const isosurf_part *part, size_t *p0,
                                   size_t *p1, isosurf_error *err);

/*
 * Extracts one part. `view` holds planes [view_z, view_z + view->dims[2])
 * of the whole grid, at least isosurf_part_planes' range; its dims[0],
 * dims[1], strides, sample type and values are the whole grid's, and its
 * spacing and origin too: origin is the world point of the WHOLE grid's
 * sample (0, 0, 0), not of the view's first sample, so that every part
 * computes the positions the whole extraction computes. Only planes in the
 * view are read; the grid's borders (one-sided gradients) are at planes 0
 * and nz - 1 of the whole grid. An empty part (z0 == z1) reads nothing:
 * `view` may then be NULL.
 *
 * `out` gets the vertices the part owns (positions, normals unless
 * NO_NORMALS) and the triangles its layers emit, with every index that of
 * the whole mesh when vertex_offset is right: a triangle may use vertices
 * of the next part (mc, mc33, mt: its last layer's) or of the previous one
 * (sn, dc, mdc: its first layer's). So the indices may exceed
 * out->vertex_count: the mesh is a piece of another one, for writers that
 * place it (isosurf_ply_part_faces), not for isosurf_write_mesh. With
 * vertex_offset 0, indices of the previous part's vertices are negative,
 * kept modulo 2^32: adding the offset later, modulo 2^32, gives the whole
 * mesh's; a nonzero vertex_offset smaller than they need is
 * INVALID_ARGUMENT.
 *
 * A stream (options->stream) sees the part's mesh as isosurf_extract's
 * stream sees the whole one (mc, mc33, mt: each slab as it is emitted;
 * others: the finished part), begin being called exactly once when the
 * call succeeds; vertex_offset must then be 0.
 *
 * Options as for isosurf_extract, except: no index and no
 * ISOSURF_EXTRACT_CAP (INVALID_ARGUMENT); sn's relaxation and dc's
 * adaptive octree, which work on the whole mesh, are UNSUPPORTED. Errors
 * also: INVALID_ARGUMENT for a part outside the grid or a view that does
 * not hold its planes, TOO_LARGE when an index would pass 2^32 - 1.
 */
isosurf_status isosurf_extract_part(const isosurf_volume *view, double level,
                                    const isosurf_extract_options *options,
                                    const isosurf_part *part, isosurf_mesh *out,
                                    isosurf_error *err);

/*
 * The part's counts without its mesh (the first pass only, as
 * isosurf_extract_estimate_memory): out->vertices and out->triangles are
 * exactly isosurf_extract_part's, so a caller can place every part before
 * extracting any (sum the counts of the parts before it).
 */
isosurf_status isosurf_extract_part_estimate(const isosurf_volume *view, double level,
                                             const isosurf_extract_options *options,
                                             const isosurf_part *part,
                                             isosurf_extract_estimate *out, isosurf_error *err);

/*
 * Planes [p0, p1) of a volume file, for the process that extracts a part:
 * `dims` gets the whole grid's dims, out->view holds the planes (dims
 * {nx, ny, p1 - p0}) with the whole grid's spacing, origin (the world point
 * of the whole grid's sample (0, 0, 0)), values and orientation, as
 * isosurf_extract_part wants them. Only those planes' bytes are read (or
 * mapped, with ISOSURF_READ_MAP), and only they are checked against the
 * file's size: a file cut short fails (FORMAT) where the planes are
 * missing. p0 == p1 reads the header only (out->view.data NULL).
 * Formats: raw, NRRD with raw encoding (attached or detached, without
 * "line skip"), uncompressed NIfTI and .npy; others, and compressed or
 * text samples, UNSUPPORTED with a message that names these. The format
 * comes from options->format, the extension, or raw_dims (raw).
 */
isosurf_status isosurf_read_volume_planes(const char *path, const isosurf_read_options *options,
                                          size_t p0, size_t p1, size_t dims[3],
                                          isosurf_volume_data *out, isosurf_error *err);

/* Planes [k0, k1) of isosurf_field_generate(kind, n, seed), the same bytes,
 * with the whole grid's spacing and origin (as isosurf_read_volume_planes). */
isosurf_status isosurf_field_generate_planes(isosurf_field_kind kind, size_t n, uint64_t seed,
                                             size_t k0, size_t k1, isosurf_volume_data *out,
                                             const isosurf_allocator *allocator,
                                             isosurf_error *err);

/*
 * The pieces of the binary little-endian PLY file isosurf_write_mesh (and
 * the mesh stream) write, for writers that put each part's records at
 * their place in one file: the header, then vertex_count vertex records of
 * isosurf_ply_part_vertex_bytes(mesh) bytes (x y z, and nx ny nz with
 * normals, float32), then triangle_count face records of
 * ISOSURF_PLY_PART_FACE_BYTES (a count byte 3, three uint32 indices).
 * _header writes the text (NUL-terminated, less than 512 bytes) into buf
 * and returns its length; `space` is the isosurf_space the header names
 * (mesh->space). _vertices writes the records of vertices [v0, v1) of the
 * mesh, _faces those of triangles [t0, t1) with index_offset added to every
 * index (a part's vertex offset), into `out`.
 */
#define ISOSURF_PLY_PART_FACE_BYTES 13
size_t isosurf_ply_part_header(char *buf, size_t size, size_t vertex_count, size_t triangle_count,
                               int with_normals, int space);
size_t isosurf_ply_part_vertex_bytes(const isosurf_mesh *mesh);
void isosurf_ply_part_vertices(const isosurf_mesh *mesh, size_t v0, size_t v1, void *out);
void isosurf_ply_part_faces(const isosurf_mesh *mesh, size_t t0, size_t t1, uint32_t index_offset,
                            void *out);

/* ------------------------------------------------------------------------ */
/* Volumes larger than memory (issue 26)                                    */
/* ------------------------------------------------------------------------ */

/*
 * A source of z-planes: the whole grid's geometry and a callback that reads
 * planes [p0, p1) of it. `geometry` is the whole grid's view with data NULL
 * (dims, dtype, spacing, origin, value scale and offset; its strides are
 * ignored). read() writes nx * ny * (p1 - p0) samples of `geometry.dtype`,
 * x fastest, in the host's byte order, into dst; it is called with
 * increasing, non-overlapping ranges within one pass, and again from plane 0
 * for the next pass. `align` (0: none) is the plane count the source reads
 * best in multiples of (an HDF5 dataset's chunk depth); requests then start
 * at multiples of it where they can.
 */
typedef struct isosurf_plane_reader {
    isosurf_volume geometry;
    size_t align;
    isosurf_status (*read)(void *user, size_t p0, size_t p1, void *dst, isosurf_error *err);
    void *user;
} isosurf_plane_reader;

/*
 * Extracts the level set of a grid that need not fit in memory: layer
 * ranges of about `slab_layers` layers (0: 64) are extracted one after
 * another with isosurf_extract_part, each from the planes it needs
 * (isosurf_part_planes) and no others, so the samples held at once are one
 * slab's planes plus the few planes either side, kept from one slab to the
 * next and never read twice within a pass. Two passes, each reading the
 * planes once: the first counts every part (isosurf_extract_part_estimate),
 * so the mesh is allocated once at its final size; the second extracts each
 * part into its place. `out` is byte for byte the mesh isosurf_extract gives
 * for the whole grid. With options->stream, begin is called once with the
 * allocated mesh and ready for each part in order (so a PLY is written, and
 * with ISOSURF_WRITE_RELEASE_MESH its memory given back, while the next part
 * is extracted). options->max_memory applies to each part's extraction (the
 * caller accounts for the slab's planes). Options as for
 * isosurf_extract_part (no index, no caps, no sn relaxation, no adaptive
 * dc: INVALID_ARGUMENT or UNSUPPORTED). Errors also those of read(), with
 * its message.
 */
isosurf_status isosurf_extract_planes(const isosurf_plane_reader *reader, double level,
                                      const isosurf_extract_options *options, size_t slab_layers,
                                      isosurf_mesh *out, isosurf_error *err);

/*
 * A volume file read a range of z-planes at a time, for isosurf_extract_planes
 * on volumes larger than memory: HDF5 datasets (hyperslab reads, chunk by
 * chunk), NetCDF variables and Zarr arrays (nc_get_vara), the formats
 * isosurf_read_volume_planes reads (raw, NRRD raw, .nii,
 * .npy: only the planes' bytes) and gzip-compressed NIfTI and NRRD (.nii.gz,
 * NRRD gzip encoding: inflated layer by layer, from the start again for a
 * second pass). The header is checked on open as isosurf_read_volume checks
 * it (same messages); options->max_bytes does not apply. Other formats:
 * UNSUPPORTED naming those that are. Not thread safe: one thread reads a
 * source at a time. Close with isosurf_volume_source_close (NULL: no-op).
 */
typedef struct isosurf_volume_source isosurf_volume_source;
isosurf_status isosurf_volume_source_open(const char *path, const isosurf_read_options *options,
                                          isosurf_volume_source **out, isosurf_error *err);
/* The whole grid: view (data NULL), space and direction as
 * isosurf_read_volume gives them; data and data_size 0. */
const isosurf_volume_data *isosurf_volume_source_geometry(const isosurf_volume_source *source);
/* The source's planes as a plane reader (valid while the source is open). */
isosurf_plane_reader isosurf_volume_source_reader(isosurf_volume_source *source);
void isosurf_volume_source_close(isosurf_volume_source *source);
/* The time steps of a source opened with ISOSURF_READ_TIME (a 4-D input),
 * else 1; and the step its reads return from now on (the one opened with at
 * first): the next time series step without opening the file again.
 * INVALID_ARGUMENT for a step past the last. */
size_t isosurf_volume_source_time_steps(const isosurf_volume_source *source);
isosurf_status isosurf_volume_source_set_time(isosurf_volume_source *source, size_t step,
                                              isosurf_error *err);

/* One dataset of an HDF5 file, as isosurf_list_datasets describes it. */
typedef struct isosurf_dataset_info {
    char path[256];         /* "/group/data" */
    int rank;               /* dimensions (at most 8 are described) */
    size_t dims[8];         /* HDF5's order: the first is the slowest (z for a volume) */
    char dtype[16];         /* "u8" ... "f64" as read, "i64", "u64", "f16", "string",
                               "compound", "enum", "other" */
    int readable;           /* 1: a volume isosurf_read_volume reads (3-D, numeric) */
    size_t chunk[8];        /* chunk dims, rank of them; all 0: contiguous */
    char compression[64];   /* the filters, e.g. "shuffle+gzip"; "" for none */
    double element_size[3]; /* element_size_um (z, y, x) when present, else 0 */
} isosurf_dataset_info;

/* Every dataset of an HDF5 file (in link-name order), in a list the caller
 * frees with isosurf_dataset_list_free. UNSUPPORTED when libhdf5 cannot be
 * loaded (the message says why), FORMAT for a file HDF5 cannot open. */
isosurf_status isosurf_list_datasets(const char *path, isosurf_dataset_info **list,
                                     size_t *count, isosurf_error *err);
void isosurf_dataset_list_free(isosurf_dataset_info *list);

/* One variable of a NetCDF file or Zarr store, as isosurf_list_variables
 * describes it (the fields past their counts are zero). */
#define ISOSURF_VARIABLE_MAX_ATTRIBUTES 16
typedef struct isosurf_variable_info {
    char name[256];
    int rank;               /* dimensions (at most 8 are described) */
    size_t dims[8];         /* the variable's order: the first is the slowest */
    char dim_names[8][64];
    char dtype[16];         /* "u8" ... "f64", "i64", "u64" as stored; "text", "string" */
    int readable;           /* 1: a volume (3-D numeric); 2: a time series (4-D
                               numeric, t z y x: --time); 0: neither */
    int coordinate;         /* 1-D and named as its dimension (CF) */
    size_t time_steps;      /* readable 2: dims[0]; else 0 */
    size_t chunk[8];        /* chunk dims, rank of them; all 0: contiguous */
    char compression[64];   /* "shuffle+zlib(4)", a Zarr compressor's id ("blosc"); "" none */
    int attribute_count;    /* at most ISOSURF_VARIABLE_MAX_ATTRIBUTES kept */
    char attribute_names[ISOSURF_VARIABLE_MAX_ATTRIBUTES][64];
    /* text attributes as they are (cut at 159 bytes); numbers as %.17g
     * separated by ", " (at most 8 of them) */
    char attribute_values[ISOSURF_VARIABLE_MAX_ATTRIBUTES][160];
    int attribute_numeric[ISOSURF_VARIABLE_MAX_ATTRIBUTES];
} isosurf_variable_info;

/* Every variable of a NetCDF-3/4 file or Zarr v2 store (netCDF-C's order),
 * in a list the caller frees with isosurf_variable_list_free. UNSUPPORTED
 * when libnetcdf cannot be loaded, FORMAT for a file it cannot open. */
isosurf_status isosurf_list_variables(const char *path, isosurf_variable_info **list,
                                      size_t *count, isosurf_error *err);
void isosurf_variable_list_free(isosurf_variable_info *list);

/* ------------------------------------------------------------------------ */
/* Unstructured grids (issue 27; docs/unstructured.md)                      */
/* ------------------------------------------------------------------------ */

/* Cell types, numbered and ordered as VTK's linear cells (vtkCellType.h):
 *   TETRA       4 nodes; (0, 1, 2) counter-clockwise seen from node 3
 *   HEXAHEDRON  8 nodes; bottom 0-3 counter-clockwise seen from the top 4-7,
 *               node 4 + q above node q
 *   WEDGE       6 nodes; (0, 1, 2) clockwise seen from the top (3, 4, 5),
 *               node 3 + q above node q (VTK's order; Gmsh's prism is
 *               (0, 2, 1, 3, 5, 4) of it, and the .msh reader reorders it)
 *   PYRAMID     5 nodes; base 0-3 counter-clockwise seen from the apex 4 */
typedef enum isosurf_cell_type {
    ISOSURF_CELL_TETRA = 10,
    ISOSURF_CELL_HEXAHEDRON = 12,
    ISOSURF_CELL_WEDGE = 13,
    ISOSURF_CELL_PYRAMID = 14
} isosurf_cell_type;

/*
 * A view of an unstructured grid the caller owns (nothing is copied):
 *   points        3 * point_count doubles, x y z of each point, world units
 *   cell_types    cell_count isosurf_cell_type values
 *   offsets       cell_count + 1 entries, offsets[0] = 0: cell c's nodes are
 *                 connectivity[offsets[c] .. offsets[c + 1]) (point indices)
 */
typedef struct isosurf_unstructured_grid {
    const double *points;
    size_t point_count;
    const uint8_t *cell_types;
    const int64_t *offsets;
    const int64_t *connectivity;
    size_t cell_count;
} isosurf_unstructured_grid;

/* Checks a grid: offsets start at 0 and grow by the node count of each
 * cell's type, every index is a point, every point is finite, and every
 * cell has a positive volume (the sum of its corner tetrahedra; a cell
 * whose volume is below 1e-12 of its longest edge cubed is degenerate, one
 * with a negative volume inverted). Errors: FORMAT, with a message naming
 * the cell or point and the value ("cell 12 (hexahedron) is inverted: volume
 * -0.125"), UNSUPPORTED for another cell type ("cell 3 has type 42: only
 * tetra (10), hexahedron (12), wedge (13) and pyramid (14) are read"),
 * INVALID_ARGUMENT for NULL arrays. */
isosurf_status isosurf_unstructured_validate(const isosurf_unstructured_grid *grid,
                                             isosurf_error *err);

/*
 * Extracts the level set values = level of point values on an unstructured
 * grid (linear cells; values[p] belongs to point p; inside is values >=
 * level, NaN outside; ISOSURF_EXTRACT_INVERT swaps the sides). Tetrahedra
 * by marching tetrahedra; hexahedra as mc33 cuts a grid cell (each cell has
 * the topology of its trilinear interpolant; ambiguous faces by the
 * asymptotic decider), so a hexahedral grid that is a regular grid gives
 * mc33's grid mesh; wedges and pyramids as hexahedra with collapsed edges,
 * their quadrilateral faces decided as the hexahedra's and each surface
 * polygon of the cell triangulated. Every shared face is cut alike by both
 * cells, so the mesh is closed and manifold wherever the level set does not
 * reach the grid's boundary.
 *
 * Vertices: one per crossed grid edge (numbered in the order of the sorted
 * pair of its point indices), at the linear crossing kept
 * ISOSURF_EDGE_MARGIN off the points, then mc33's vertices inside
 * hexahedra, by cell. Triangles by cell, in cell order; wound
 * counter-clockwise seen from outside; normals area-weighted, pointing to
 * decreasing values. Positions are the grid's coordinates, rounded to float.
 * The same bytes for every thread count.
 *
 * Options: threads, flags (NO_NORMALS, INVERT), allocator,
 * point_attributes (the mesh's attributes, in that order); method must be
 * DEFAULT or MC33 and ISOSURF_EXTRACT_CAP is not supported (UNSUPPORTED);
 * the others are ignored. A point attribute with no name, a name of 64
 * bytes or more, NULL values or components outside 1..4 is
 * INVALID_ARGUMENT. The grid is validated first
 * (isosurf_unstructured_validate). Errors: those of the validation,
 * INVALID_ARGUMENT (NULL values, NaN level), TOO_LARGE (more than 2^32 - 1
 * vertices), NO_MEMORY.
 */
/* A point array to carry onto an unstructured grid's surface
 * (isosurf_extract_options.point_attributes): `components` doubles per
 * point, point after point. The mesh's attribute of the same name and
 * components holds, at each edge vertex, the array at the edge's two points
 * mixed with the weight of the vertex's position (a + t (b - a), t the same
 * as the position's), and at mc33's vertices inside a hexahedron the
 * trilinear mix of its corners; so a linear field is reproduced at every
 * vertex up to float rounding. */
typedef struct isosurf_point_attribute {
    const char *name;     /* 1 to 63 bytes */
    const double *values; /* point_count * components */
    unsigned components;  /* 1 to 4 */
} isosurf_point_attribute;

isosurf_status isosurf_extract_unstructured(const isosurf_unstructured_grid *grid,
                                            const double *values, double level,
                                            const isosurf_extract_options *options,
                                            isosurf_mesh *out, isosurf_error *err);

/* A named array of a file's points or cells, converted to double:
 * tuple_count * components values, tuple after tuple. */
typedef struct isosurf_unstructured_array {
    char name[128];
    size_t components;
    size_t tuple_count; /* point_count or cell_count */
    int cell_data;      /* 1: one tuple per cell; 0: per point */
    double *data;
} isosurf_unstructured_array;

/* What isosurf_read_unstructured returns: `grid` points into the arrays
 * below, which the library owns. */
typedef struct isosurf_unstructured_data {
    isosurf_unstructured_grid grid;
    double *points;
    uint8_t *cell_types;
    int64_t *offsets;
    int64_t *connectivity;
    isosurf_unstructured_array *arrays; /* point arrays first, in file order */
    size_t array_count;
    const char *format; /* "vtu", "vtk" or "msh" */
    isosurf_allocator allocator;
} isosurf_unstructured_data;

/* 1 when `path` names an unstructured grid file: a .vtu or .msh name, or a
 * .vtk file whose DATASET is UNSTRUCTURED_GRID; else 0 (no error). */
int isosurf_unstructured_sniff(const char *path);

/*
 * Reads an unstructured grid: VTK XML UnstructuredGrid (.vtu: ascii,
 * binary (base64) and appended (raw or base64) arrays, vtkZLibDataCompressor
 * blocks, UInt32 or UInt64 headers, either byte order), legacy VTK
 * UNSTRUCTURED_GRID (.vtk, ASCII or BINARY, versions 2 to 5.1) and Gmsh
 * .msh 4.1 (ascii or binary; $NodeData views become point arrays,
 * $ElementData cell arrays). Cells other than tetra, hexahedron, wedge and
 * pyramid are UNSUPPORTED, naming the first. The grid is validated
 * (isosurf_unstructured_validate) and every message names the file.
 * Errors: IO, FORMAT, UNSUPPORTED, TOO_LARGE, NO_MEMORY. Free with
 * isosurf_unstructured_data_free (also after an error).
 */
isosurf_status isosurf_read_unstructured(const char *path, const isosurf_allocator *allocator,
                                         isosurf_unstructured_data *out, isosurf_error *err);

/* The array called `name` (NULL: the first one-component point array), or
 * NULL when there is none. */
const isosurf_unstructured_array *
isosurf_unstructured_find_array(const isosurf_unstructured_data *data, const char *name);

/* The mean of cell array `cells` (one component) over the cells around
 * each point, into values[point_count] (caller-owned); NaN at points no
 * cell uses. Errors: INVALID_ARGUMENT (not a one-component cell array),
 * NO_MEMORY. */
isosurf_status isosurf_unstructured_cell_to_point(const isosurf_unstructured_data *data,
                                                  const isosurf_unstructured_array *cells,
                                                  double *values, isosurf_error *err);

/* Frees the arrays and zeroes the struct; NULL and zeroed structs are fine. */
void isosurf_unstructured_data_free(isosurf_unstructured_data *data);

#ifdef __cplusplus
}
#endif

#endif /* ISOSURF_H */
