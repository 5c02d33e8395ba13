"""isosurf: isosurface extraction from numpy volumes, on the isosurf C library.

Two entry points:

``extract(volume, level, ...)``
    The library's own interface: returns a :class:`Mesh` in world
    coordinates, with the library's conventions.

``marching_cubes(volume, level=None, ...)``
    A drop-in for ``skimage.measure.marching_cubes``: the same arguments and
    the same ``(verts, faces, normals, values)`` shapes, dtypes, axis order and
    orientation.

Axis convention of ``extract`` (the library's, and numpy's for images): a
volume is indexed ``volume[z, y, x]``, so in C order x varies fastest. Mesh
vertices are ``(x, y, z)``: vertex column 0 runs along numpy axis 2. ``spacing``
and ``origin`` are given as ``(sx, sy, sz)`` and ``(ox, oy, oz)``, and sample
``volume[k, j, i]`` sits at ``origin + (i*sx, j*sy, k*sz)``. This is the order
the CLI uses for the same ``.npy`` file, so a mesh saved from Python and one
written by ``isosurf extract`` agree. ``marching_cubes`` instead follows
skimage: vertices and spacing in array index order (axis 0 first), so for
unit spacing ``marching_cubes(v, l, method='lorensen')[0]`` equals
``extract(v, l, method='mc').vertices[:, ::-1]``.

Inside is ``f >= level``; triangles wind counter-clockwise seen from outside
(the ``f < level`` side) in the right-handed ``(x, y, z)`` frame; normals
point outward, along ``-grad f``. ``invert=True`` swaps the sides.

No copies: any numpy array of a supported dtype (uint8, int8, uint16, int16,
uint32, int32, float32, float64, and bool read as uint8) in native byte order
is read through its own strides (slices, transposes, flips, Fortran order).
Returned arrays share the library's buffers. The GIL is released while the
library works, so several threads can extract at once.
"""

import os as _os

import numpy as _np  # private names: `isosurf.np` and `isosurf.os` are not API

from . import _isosurf

__all__ = ["Mesh", "Volume", "VolumeIndex", "Extractor", "extract", "marching_cubes", "load_volume",
           "load_mesh", "__version__"]
__all__ += ["UnstructuredGrid", "extract_unstructured", "load_unstructured"]
__all__ += ["presmooth", "fill_holes"]

__version__ = _isosurf.version()

_METHODS = ("mc33", "mc", "sn", "mt")
_SMOOTH_METHODS = {"taubin": 0, "laplacian": 1}  # isosurf_smooth_method


def _triple(value, name):
    try:
        t = tuple(float(x) for x in value)
    except TypeError:
        raise ValueError(f"{name} must be a sequence of three numbers") from None
    if len(t) != 3:
        raise ValueError(f"{name} must have three values, got {len(t)}")
    return t


def _unset_or_nonzero(value, message):
    """An optional float for the library, where 0 means "unset": None gives
    0.0, and an explicit 0 is out of range (ValueError with `message`)."""
    if value is None:
        return 0.0
    value = float(value)
    if value == 0:
        raise ValueError(message)
    return value


def _as_view(volume):
    """The array the library reads: `volume` itself whenever the library can
    read it in place; a copy only for broadcast (zero-stride) or unaligned
    arrays, which the library cannot address."""
    arr = volume if isinstance(volume, _np.ndarray) else _np.asarray(volume)
    if arr.ndim != 3:
        raise ValueError(f"volume: expected a 3-D array, got {arr.ndim} dimensions")
    if not arr.flags.aligned or any(s == 0 and n > 1 for s, n in zip(arr.strides, arr.shape)):
        # _np.ascontiguousarray keeps a contiguous unaligned array as it is.
        arr = _np.require(arr, requirements=("C", "A"))
    return arr


# isosurf_space values and names.
_SPACES = {"unknown": 0, "RAS": 1, "LPS": 2, "other": 3}
_SPACE_NAMES = {v: k for k, v in _SPACES.items()}


class Volume:
    """Samples with their grid: ``data`` indexed ``[z, y, x]``, ``spacing``
    ``(sx, sy, sz)``, ``origin`` ``(ox, oy, oz)``; a sample's physical value is
    ``value_scale * raw + value_offset`` (NIfTI scl_slope / scl_inter).
    Orientation, as the file gives it: ``space`` ('RAS', 'LPS', 'other':
    oriented in no named convention, 'unknown': axis-aligned) and
    ``direction`` (3x3, column a the world unit vector of index axis a);
    ``affine`` is the 4x4 matrix taking ``(i, j, k, 1)`` to the sample's world
    point in that convention (``diag(spacing)`` and ``origin`` when unknown)."""

    __slots__ = ("data", "spacing", "origin", "value_scale", "value_offset", "space",
                 "direction")

    def __init__(self, data, spacing=(1.0, 1.0, 1.0), origin=(0.0, 0.0, 0.0), value_scale=1.0,
                 value_offset=0.0, space="unknown", direction=None):
        self.data = data
        self.spacing = _triple(spacing, "spacing")
        self.origin = _triple(origin, "origin")
        self.value_scale = float(value_scale)
        self.value_offset = float(value_offset)
        if space not in _SPACES:
            raise ValueError(f"space must be one of {', '.join(_SPACES)}; got {space!r}")
        self.space = space
        self.direction = _np.eye(3) if direction is None else _np.array(direction, dtype=float)
        if self.direction.shape != (3, 3):
            raise ValueError("direction must be a 3x3 matrix")

    @property
    def affine(self):
        a = _np.eye(4)
        d = self.direction if self.space != "unknown" else _np.eye(3)
        a[:3, :3] = d * _np.asarray(self.spacing)
        a[:3, 3] = self.origin
        return a

    @property
    def shape(self):
        return self.data.shape

    @property
    def dtype(self):
        return self.data.dtype

    def __array__(self, dtype=None):
        return self.data if dtype is None else self.data.astype(dtype)

    def __repr__(self):
        return (f"Volume(shape={self.data.shape}, dtype={self.data.dtype}, "
                f"spacing={self.spacing}, origin={self.origin})")


def _with_member(path, member):
    """PATH:MEMBER for an HDF5 dataset; NetCDF and Zarr variables go the same
    way (the readers take what follows the file's name as the variable)."""
    return path + ":" + member


def load_volume(path, *, dims=None, dtype=None, big_endian=False, offset=0, dataset=None,
                variable=None, time=None):
    """Reads a volume file (NRRD, NIfTI-1/2 with or without gzip, NumPy .npy,
    HDF5 ``.h5`` (``dataset="/group/data"``, or ``"FILE.h5:/group/data"`` as the
    path), NetCDF ``.nc`` and Zarr ``.zarr`` (``variable="NAME"``, or
    ``dataset=``), SEG-Y ``.sgy`` (a post-stack cube, inline x crossline x
    sample): the libraries are loaded on first use, docs/formats.md), or raw with
    ``dims=(nx, ny, nz)`` and ``dtype``) into a :class:`Volume`
    whose ``data`` array (shape ``(nz, ny, nx)``) owns the library's buffer.
    Axes are the library's (and the CLI's): x is the fastest axis in memory,
    so a C-order .npy comes back as ``_np.load`` gives it and a Fortran-order
    one transposed, and ``extract(load_volume(p), l)`` is the mesh that
    ``isosurf extract p -l l`` writes. ``time=T``: step T (from 0) of a 4-D
    NetCDF/Zarr variable or HDF5 dataset (t, z, y, x) or of a 4-D NIfTI, as
    ``--time T``; a 4-D input of several steps needs it.
    Raises OSError (cannot read) or ValueError (malformed file) with the
    library's message, which names the file and the field."""
    if variable is not None:
        if dataset is not None:
            raise ValueError("give variable= or dataset=, not both")
        dataset = variable
    if time is not None and (isinstance(time, bool) or int(time) != time or time < 0):
        raise ValueError(f"time must be a step number (0, 1, ...), got {time!r}")
    if dims is None and dtype is not None:
        raise ValueError("dtype is only for raw files; give dims=(nx, ny, nz) as well")
    if dtype is not None:
        dtype = _np.dtype(dtype).name
    if dataset is not None:  # the library's FILE:MEMBER form (HDF5) or a variable
        path = _with_member(_os.fspath(path), str(dataset))
    data, spacing, origin, scale, offs, space, direction = _isosurf.read_volume(
        path, None if dims is None else tuple(int(d) for d in dims), dtype, bool(big_endian),
        int(offset), -1 if time is None else int(time))
    return Volume(data, spacing, origin, scale, offs, _SPACE_NAMES.get(space, "unknown"),
                  direction)


def _integer_faces(faces):
    """`faces` as an integer array; TypeError for any other dtype (a float
    index would be truncated without a word)."""
    f = faces if isinstance(faces, _np.ndarray) else _np.asarray(faces)
    if f.dtype.kind not in "iu" and not (f.dtype.kind == "f" and f.size == 0):
        raise TypeError(f"mesh: faces must be integers, got {f.dtype}")
    return f


class Mesh:
    """An indexed triangle mesh: ``vertices`` (N, 3) float32 ``(x, y, z)``,
    ``faces`` (M, 3) uint32, ``normals`` (N, 3) float32 or None, and
    ``space``, the world convention of the coordinates: 'RAS' or 'LPS'
    (written into every file format that can name it, read back by
    :func:`load_mesh`), 'other' (oriented, in no named convention) or
    'unknown' (the default: the extraction frame, or a file that names
    none). Arrays from ``extract``, ``load_mesh``, ``smooth`` and ``decimate``
    share the library's buffers. Processing returns a new Mesh (in the same
    space) and never changes this one."""

    __slots__ = ("vertices", "faces", "normals", "space")

    def __init__(self, vertices, faces, normals=None, space="unknown"):
        _integer_faces(faces)
        if space not in _SPACES:
            raise ValueError(f"space must be one of {', '.join(_SPACES)}; got {space!r}")
        self.vertices = vertices
        self.faces = faces
        self.normals = normals
        self.space = space

    def _arrays(self, with_normals):
        v = _np.ascontiguousarray(self.vertices, dtype=_np.float32)
        f = _integer_faces(self.faces)
        if f.dtype != _np.uint32:
            if f.size and (f.min() < 0 or f.max() > 0xFFFFFFFF):
                raise ValueError("mesh: face indices must be in [0, 2**32 - 1]")
            f = f.astype(_np.uint32)
        f = _np.ascontiguousarray(f)
        if v.ndim != 2 or v.shape[1:] != (3,) or f.ndim != 2 or f.shape[1:] != (3,):
            raise ValueError("mesh: vertices must be (N, 3) and faces (M, 3)")
        n = None
        if with_normals and self.normals is not None:
            n = _np.ascontiguousarray(self.normals, dtype=_np.float32)
        return v, f, n

    def check(self):
        """The library's mesh report as a dict: vertices, triangles, edges,
        boundary_edges, nonmanifold_edges, nonmanifold_vertices, components,
        degenerate_triangles, oriented, closed, euler, genus (None unless
        closed, oriented and manifold, as ``null`` in the CLI's ``check
        --json``), area, volume (signed; positive for outward winding),
        bbox_min, bbox_max, unreferenced_vertices."""
        v, f, _ = self._arrays(False)
        report = _isosurf.mesh_check(v, f)
        if report["genus"] < 0:  # the library's -1: undefined
            report["genus"] = None
        return report

    def smooth(self, method="taubin", iterations=10, lam=0.5, mu=-0.53, max_move=None,
               threads=0, progress=None):
        """A smoothed copy (a new :class:`Mesh`; this one is not changed),
        with recomputed normals: ``isosurf_mesh_smooth``. Each step moves every
        vertex by a factor times (mean of its edge neighbours - itself).

        method      'taubin' (default: `iterations` pairs of a `lam` step and
                    a `mu` step, nearly volume-preserving) or 'laplacian'
                    (`iterations` steps of `lam`; shrinks convex parts)
        iterations  >= 1 (default 10)
        lam         step factor in (0, 1] (default 0.5)
        mu          Taubin's second factor in [-1, -lam) (default -0.53)
        max_move    None (unbounded) or a distance > 0: no vertex ends farther
                    than this (world units) from where it started
        threads     0: all cores; 1: serial. The result is the same for every
                    count.
        progress    None, or a callable(fraction) called now and then with the
                    fraction done (0..1), with the GIL held; a true result or
                    an exception cancels (the exception is raised; a true
                    result raises ValueError "smooth: cancelled").

        Vertices on a boundary or non-manifold edge stay fixed; faces are
        not changed. Raises ValueError with the library's message for bad
        options. The GIL is released while the library works."""
        if method not in _SMOOTH_METHODS:
            raise ValueError(f"smooth: method must be 'taubin' or 'laplacian'; got {method!r}")
        iterations = int(iterations)
        lam, mu = float(lam), float(mu)
        # The library reads 0 as "the default"; here 0 is an error like any
        # other value out of range, with the library's wording.
        if iterations < 1:
            raise ValueError(f"smooth: iterations {iterations} is not >= 1")
        if lam == 0:
            raise ValueError("smooth: lambda 0 is not in (0, 1]")
        if mu == 0 and method == "taubin":
            raise ValueError(f"smooth: mu 0 is not in [-1, -lambda) = [-1, {-lam:g})")
        max_move = _unset_or_nonzero(max_move,
                                     "smooth: max_move must be a distance > 0, or None")
        v, f, _ = self._arrays(False)
        return Mesh(*_isosurf.mesh_smooth(v, f, _SMOOTH_METHODS[method], iterations, lam,
                                          mu if method == "taubin" else -0.53, max_move,
                                          int(threads), progress), space=self.space)

    def decimate(self, ratio=None, *, triangles=None, max_error=None, boundary=False,
                 threads=0):
        """A simplified copy (a new :class:`Mesh`; this one is not changed) by
        quadric-error edge collapse, ``isosurf_mesh_decimate``, with
        recomputed normals. Collapses stop at the first target reached:

        ratio      in (0, 1]: ratio * len(faces) triangles (rounded up)
        triangles  >= 1: this many triangles
        max_error  > 0: before a collapse whose error (a distance in world
                   units) exceeds this

        At least one target is needed. Collapses that would change the
        topology (closed, manifold, genus), flip or degenerate a triangle, or
        move a boundary are refused, so the target may not be reached. With
        ``boundary=True`` boundary edges may collapse too (along the
        boundary, never closing or splitting a boundary loop), like the
        CLI's ``--decimate-boundary``.
        Decimation is serial and deterministic; `threads` (0: all cores) is
        used for the normals. Raises ValueError with the library's message
        for bad options. The GIL is released while the library works."""
        if ratio is None and triangles is None and max_error is None:
            raise ValueError("decimate: no target (target_ratio, target_triangles or max_error)")
        # The library reads 0 as "unset"; here 0 is out of range, in its wording.
        ratio = _unset_or_nonzero(ratio, "decimate: target_ratio 0 is not in (0, 1]")
        tri = 0
        if triangles is not None:
            tri = int(triangles)
            if tri < 1:
                raise ValueError(f"decimate: target_triangles {tri} is not >= 1")
        err = _unset_or_nonzero(max_error, "decimate: max_error must be a distance > 0, or None")
        v, f, _ = self._arrays(False)
        return Mesh(*_isosurf.mesh_decimate(v, f, ratio, tri, err, int(threads),
                                            bool(boundary)), space=self.space)

    def self_intersections(self, threads=0):
        """``(count, examples)``: the number of pairs of triangles that share
        no vertex and intersect (touching counts), and up to 8 of them as an
        (K, 2) uint32 array of face indices ``a < b``, the smallest pairs in
        lexicographic order (``isosurf_mesh_self_intersections``). The same
        for every thread count."""
        v, f, _ = self._arrays(False)
        return _isosurf.mesh_self_intersections(v, f, int(threads))

    def save(self, path, *, ascii=False):
        """Writes STL, OBJ, PLY, GLB (binary glTF), VTP (VTK XML PolyData) or
        GIfTI (.gii), chosen by the extension of `path` (binary unless
        ``ascii``, which applies to STL and PLY). A mesh in 'RAS' or 'LPS'
        names it in the file as Slicer does (``SPACE=RAS`` in the STL
        header, a PLY or OBJ comment, the VTP's field data, the GLB's
        extras, the GIfTI's coordinate system). The file is written to a
        temporary name and renamed, so a failed write leaves nothing behind."""
        v, f, n = self._arrays(True)
        _isosurf.write_mesh(path, v, f, n, bool(ascii), _SPACES.get(self.space, 0))

    def __repr__(self):
        space = f", space={self.space}" if self.space != "unknown" else ""
        return (f"Mesh({len(self.vertices)} vertices, {len(self.faces)} faces, "
                f"normals={'yes' if self.normals is not None else 'no'}{space})")


def load_mesh(path):
    """Reads an STL (binary or ASCII), OBJ or PLY file into a :class:`Mesh`,
    with the world convention the file names (``SPACE=RAS`` or
    ``SPACE=LPS``, as Slicer and :meth:`Mesh.save` write it) in
    ``Mesh.space``, 'unknown' when it names none."""
    arrays, space = _isosurf.read_mesh(path)
    return Mesh(*arrays, space=_SPACE_NAMES.get(space, "unknown"))


class VolumeIndex:
    """The minimum and maximum of every block of 64 x 4 x 4 samples of a
    volume (``isosurf_volume_index``), built once and passed to
    :func:`extract` as ``index=`` to extract the same volume at other levels
    (a level slider, several levels): blocks the level does not cross are
    not read. The mesh is the same with and without it. The index keeps a
    reference to the array; do not change its samples while using the index
    (build a new one instead). ``min`` and ``max``: the raw sample range
    (NaN left out); ``nbytes``: the index's size."""

    __slots__ = ("_array", "_capsule", "min", "max", "nbytes")

    def __init__(self, volume, *, threads=0):
        data = volume.data if isinstance(volume, Volume) else volume
        self._array = _as_view(data)
        self._capsule = _isosurf.volume_index(self._array, int(threads))
        self.min, self.max, self.nbytes = _isosurf.volume_index_range(self._capsule)

    def __repr__(self):
        return (f"VolumeIndex(shape={self._array.shape}, dtype={self._array.dtype}, "
                f"range=[{self.min}, {self.max}], nbytes={self.nbytes})")


class Extractor:
    """One volume extracted at many levels (``isosurf_extractor``): the volume
    is indexed once (as :class:`VolumeIndex`), so each :meth:`extract` at a
    new level visits only the blocks whose sample range contains it. Every
    mesh is the one :func:`extract` gives for the same level and options.
    `volume`: a numpy array indexed ``[z, y, x]`` or a :class:`Volume`, whose
    geometry (spacing, origin, value scale, orientation) every extraction
    uses; do not change its samples while using the extractor. ``min`` and
    ``max``: the raw sample range (NaN left out)."""

    __slots__ = ("_volume", "_array", "_capsule", "min", "max")

    def __init__(self, volume, *, threads=0):
        self._volume = volume
        is_volume = isinstance(volume, Volume)
        self._array = _as_view(volume.data if is_volume else volume)
        spacing = _triple(volume.spacing, "spacing") if is_volume else (1.0, 1.0, 1.0)
        origin = _triple(volume.origin, "origin") if is_volume else (0.0, 0.0, 0.0)
        scale = float(volume.value_scale) if is_volume else 1.0
        offset = float(volume.value_offset) if is_volume else 0.0
        self._capsule, self.min, self.max = _isosurf.extractor_new(
            self._array, spacing, origin, scale, offset, int(threads))

    def extract(self, level, *, method="mc33", invert=False, threads=0, normals=True,
                cap=False, space="world", convention="LPS", interp="linear"):
        """The mesh of ``f = level``: :func:`extract`'s, with its options
        (less spacing and origin, which are the volume's)."""
        return extract(self._volume, level, method=method, invert=invert, threads=threads,
                       normals=normals, index=self, cap=cap, space=space,
                       convention=convention, interp=interp)

    def __repr__(self):
        return (f"Extractor(shape={self._array.shape}, dtype={self._array.dtype}, "
                f"range=[{self.min}, {self.max}])")


_INTERPS = {"linear": 0, "cubic": 1}  # isosurf_interp


def extract(volume, level, *, method="mc33", spacing=None, origin=None, invert=False,
            threads=0, normals=True, index=None, cap=False, space="world", convention="LPS",
            interp="linear"):
    """Extracts the level set ``f = level`` of `volume` (a numpy array indexed
    ``[z, y, x]``, or a :class:`Volume`) as a :class:`Mesh` in world
    coordinates ``(x, y, z)``.

    method    'mc33' (topologically correct marching cubes, default), 'mc',
              'sn' (surface nets) or 'mt' (marching tetrahedra)
    spacing   (sx, sy, sz); default the Volume's, else (1, 1, 1)
    origin    (ox, oy, oz); default the Volume's, else (0, 0, 0)
    invert    inside is f < level instead of f >= level
    threads   0: all cores; 1: serial. The output is the same for every count.
    normals   compute outward vertex normals (else ``Mesh.normals`` is None)
    index     a :class:`VolumeIndex` of this volume's array: skips the blocks
              the level does not cross (same mesh); ValueError if it was
              built from another array (an :class:`Extractor` of this very
              volume object also goes here: :meth:`Extractor.extract`)
    cap       'mc' and 'mc33' only: close the surface where it leaves the grid
              (caps on the grid's faces), so the mesh is watertight
    space     'world' (default): a :class:`Volume` with an orientation gives
              vertices in its world (``isosurf_mesh_to_world``: rotated about
              the origin, normals too, winding kept outward), as the CLI does;
              'index': the axis-aligned frame ``origin + (i*sx, j*sy, k*sz)``.
              Arrays and unoriented volumes give the same mesh either way.
    convention  'LPS' (default) or 'RAS': the world convention of the output
              (x and y negated when the volume's is the other one); the
              Mesh's ``space`` names it, and ``save`` writes it into the file
    interp    'linear' (default) or 'cubic': where a crossed edge's vertex goes;
              'cubic' takes the root of the cubic through four samples along
              the grid line and fourth-order normals (about h^4 instead of h^2
              off the level set on smooth data; the same triangles)

    The volume is read in place through its strides (no copy) for every
    supported dtype; other dtypes raise TypeError (convert with astype).
    Raises ValueError with the library's message for a NaN level or a bad
    spacing.
    """
    scale, offset = 1.0, 0.0
    extractor = index if isinstance(index, Extractor) else None
    if extractor is not None and volume is not extractor._volume and \
            volume is not extractor._array:
        raise ValueError("index: this Extractor was made for another volume")
    if space not in ("world", "index"):
        raise ValueError(f"space must be 'world' or 'index'; got {space!r}")
    if convention not in ("LPS", "RAS"):
        raise ValueError(f"convention must be 'LPS' or 'RAS'; got {convention!r}")
    world = world_space = None
    if isinstance(volume, Volume) and space == "world" and volume.space != "unknown":
        world_space = volume.space
        world = (_SPACES[volume.space], tuple(float(x) for x in volume.direction.ravel()),
                 _SPACES[convention])
    if isinstance(volume, Volume):
        spacing = volume.spacing if spacing is None else spacing
        origin = volume.origin if origin is None else origin
        scale, offset = volume.value_scale, volume.value_offset
        volume = volume.data
    spacing = (1.0, 1.0, 1.0) if spacing is None else _triple(spacing, "spacing")
    origin = (0.0, 0.0, 0.0) if origin is None else _triple(origin, "origin")
    if method not in _METHODS:
        raise ValueError(f"method must be one of {', '.join(_METHODS)}; got {method!r}")
    if interp not in _INTERPS:
        raise ValueError(f"interp must be 'linear' or 'cubic'; got {interp!r}")
    arr = _as_view(volume) if extractor is None else extractor._array
    if index is not None and not isinstance(index, (VolumeIndex, Extractor)):
        raise TypeError(f"index must be a VolumeIndex, not {type(index).__name__}")
    v, f, n = _isosurf.extract(arr, float(level), method, spacing, origin, scale, offset,
                               bool(invert), int(threads), bool(normals),
                               None if index is None else index._capsule, bool(cap), world,
                               _INTERPS[interp])
    # The space the library puts the mesh in (isosurf_mesh_to_world): the
    # convention asked for from a RAS or LPS volume, 'other' stays 'other'.
    space = "unknown"
    if world is not None:
        space = convention if world_space in ("RAS", "LPS") else world_space
    return Mesh(v, f, n, space=space)


# Only dtypes that the library reads natively skip skimage's float32 copy.
_NATIVE_DTYPES = {_np.dtype(t) for t in (_np.uint8, _np.int8, _np.uint16, _np.int16, _np.uint32,
                                        _np.int32, _np.float32, _np.float64, _np.bool_)}


def marching_cubes(volume, level=None, *, spacing=(1.0, 1.0, 1.0), gradient_direction="descent",
                   step_size=1, allow_degenerate=True, method="lewiner", mask=None, threads=0):
    """A drop-in for ``skimage.measure.marching_cubes`` (scikit-image 0.19):
    returns ``(verts, faces, normals, values)`` with skimage's shapes, dtypes,
    axis order (vertices in array index order, axis 0 first, scaled by
    `spacing`) and orientation.

    method='lewiner' runs the library's 'mc33' (topologically correct, like
    Lewiner's), 'lorensen' runs 'mc'. ``level`` defaults to the middle of the
    volume's range, as in skimage. ``step_size`` > 1 extracts from the strided
    view ``volume[::s, ::s, ::s]`` (no copy); that is the grid skimage walks.
    ``mask``: a triangle is kept when the mask is true at its cell's far
    corner ``(z+s, y+s, x+s)``, the corner skimage's masked loop tests; the
    rest of the mesh is dropped (the whole volume is still extracted).
    ``threads`` (an addition): 0 uses all cores.

    Differences from skimage: samples exactly at the level count as inside
    here (skimage: outside), and a vertex that would fall on a sample is moved
    1/1024 of the edge along it, so the library never makes zero-area
    triangles or coincident vertices; ``allow_degenerate`` therefore only
    picks skimage's output dtypes (True: float32 verts, or float64 with a
    spacing other than 1, and int32 faces; False: float32 verts and int64
    faces). Supported dtypes are read as they are (float64 is not rounded to
    float32 first); others are converted to float32 like skimage does.
    Normals are the library's gradient normals (pointing to lower values),
    not skimage's per-cell differences, so they agree in direction but not
    bit for bit.
    """
    if not isinstance(volume, _np.ndarray) or volume.ndim != 3:
        raise ValueError("Input volume should be a 3D numpy array.")
    if volume.shape[0] < 2 or volume.shape[1] < 2 or volume.shape[2] < 2:
        raise ValueError("Input array must be at least 2x2x2.")
    if volume.dtype not in _NATIVE_DTYPES or not volume.dtype.isnative:
        volume = _np.ascontiguousarray(volume, _np.float32)
    # skimage compares against the float32 copy of the volume; the float32
    # minimum and maximum are the float32 roundings of the native ones.
    vmin, vmax = _np.float32(volume.min()), _np.float32(volume.max())
    if level is None:
        level = 0.5 * (vmin + vmax)
    else:
        level = float(level)
        if level < vmin or level > vmax:
            raise ValueError("Surface level must be within volume data range.")
    if len(spacing) != 3:
        raise ValueError("`spacing` must consist of three floats.")
    step_size = int(step_size)
    if step_size < 1:
        raise ValueError("step_size must be at least one.")
    if method == "lewiner":
        lib_method = "mc33"
    elif method == "lorensen":
        lib_method = "mc"
    else:
        raise ValueError("method should be one of 'lewiner' or 'lorensen'.")
    if gradient_direction not in ("descent", "ascent"):
        raise ValueError("Incorrect input %s in `gradient_direction`, see docstring."
                         % (gradient_direction,))
    if mask is not None:
        if not mask.shape == volume.shape:
            raise ValueError("volume and mask must have the same shape.")
        mask = _as_view(mask if mask.dtype == _np.bool_ else mask.astype(bool))

    s = step_size
    view = _as_view(volume if s == 1 else volume[::s, ::s, ::s])
    mview = None if mask is None or s == 1 else mask[::s, ::s, ::s]
    if mview is None:
        mview = mask
    pos, idx, nrm = _isosurf.extract(view, float(level), lib_method, (1.0, 1.0, 1.0),
                                     (0.0, 0.0, 0.0), 1.0, 0.0, False, int(threads), True)
    values, keep = _isosurf.cell_values(view, float(level), pos, idx, mview, int(threads))
    if keep is not None:
        idx = idx[keep]
        used = _np.zeros(len(pos), dtype=bool)
        used[idx] = True
        remap = _np.cumsum(used, dtype=_np.int64) - 1
        idx = remap[idx].astype(_np.uint32)
        pos, nrm, values = pos[used], nrm[used], values[used]
    if not len(pos):
        raise RuntimeError("No surface found at the given iso value.")

    # Library (x, y, z) -> skimage's index order (z, y, x): reversed columns,
    # a view. Reversing the axes mirrors the frame, which turns the library's
    # counter-clockwise-from-outside winding into clockwise: that is
    # skimage's 'descent' winding, and its 'ascent' is the reverse.
    verts = pos[:, ::-1]
    normals = nrm[:, ::-1]
    faces = idx.view(_np.int32) if len(pos) < 2**31 else idx.astype(_np.int64)
    if gradient_direction == "ascent":
        faces = faces[:, ::-1]
    if s != 1:
        verts = verts * _np.float32(s)
    if not _np.array_equal(spacing, (1, 1, 1)):
        verts = verts * _np.r_[spacing]
    if not allow_degenerate:
        # skimage's remove_degenerate_faces returns these dtypes; there is
        # nothing to remove (see above).
        verts = _np.ascontiguousarray(verts, dtype=_np.float32)
        faces = faces.astype(_np.intp)
    return verts, faces, normals, values


# ---- unstructured grids (docs/unstructured.md) --------------------------------

# meshio's cell type names and VTK's numbers (isosurf_cell_type), and the
# order of each type's nodes in VTK's numbering: meshio's wedge is Gmsh's
# prism, whose (0, 1, 2) winds the other way.
_CELL_TYPES = {"tetra": (10, None), "hexahedron": (12, None), "wedge": (13, [0, 2, 1, 3, 5, 4]),
               "pyramid": (14, None)}
_CELL_NAMES = {v[0]: k for k, v in _CELL_TYPES.items()}
_LOWER_CELLS = {"vertex", "line", "triangle", "quad", "polygon", "line3", "triangle6", "quad8",
                "quad9"}


def _cell_blocks(cells):
    """(type name, (n, k) int array) pairs from meshio-style cells: a list of
    CellBlocks or (type, array) pairs, or a dict {type: array}."""
    if isinstance(cells, dict):
        cells = list(cells.items())
    for block in cells:
        if hasattr(block, "type") and hasattr(block, "data"):
            yield block.type, _np.asarray(block.data)
        else:
            kind, data = block
            yield kind, _np.asarray(data)


def extract_unstructured(points, cells, values, level, *, invert=False, threads=0, normals=True):
    """The level set ``values == level`` of point values on an unstructured grid.

    ``points``: (n, 3) coordinates; ``cells``: meshio-style cell blocks
    (``mesh.cells`` of a ``meshio.Mesh``, a list of ``(type, array)``
    pairs, or a dict ``{type: array}``) of "tetra", "hexahedron", "wedge"
    (meshio's node order) and "pyramid"; blocks of lower dimension (vertex,
    line, triangle, quad) are skipped, other types raise ValueError;
    ``values``: one per point. Inside is ``values >= level``. Tetrahedra are
    cut by marching tetrahedra, hexahedra as mc33 cuts grid cells, wedges
    and pyramids as collapsed hexahedra: welded, closed and manifold away
    from the grid's boundary, the same for every thread count. Returns a
    :class:`Mesh` in the points' coordinates.
    """
    pts = _np.ascontiguousarray(points, dtype=_np.float64)
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise ValueError(f"points must have shape (n, 3), not {pts.shape}")
    vals = _np.ascontiguousarray(values, dtype=_np.float64).ravel()
    if vals.shape[0] != pts.shape[0]:
        raise ValueError(f"values has {vals.shape[0]} entries for {pts.shape[0]} points")
    types, conns, counts = [], [], []
    for kind, data in _cell_blocks(cells):
        if kind in _LOWER_CELLS:
            continue
        if kind not in _CELL_TYPES:
            raise ValueError(f"cell type '{kind}' is not supported (tetra, hexahedron, wedge, "
                             "pyramid are)")
        number, order = _CELL_TYPES[kind]
        data = _np.asarray(data, dtype=_np.int64)
        if data.ndim != 2:
            raise ValueError(f"the '{kind}' block must be a 2-D array of node indices")
        if order is not None:
            data = data[:, order]
        types.append(_np.full(data.shape[0], number, dtype=_np.uint8))
        conns.append(data.ravel())
        counts.append(_np.full(data.shape[0], data.shape[1], dtype=_np.int64))
    t = _np.concatenate(types) if types else _np.zeros(0, _np.uint8)
    c = _np.ascontiguousarray(_np.concatenate(conns) if conns else _np.zeros(0, _np.int64))
    off = _np.zeros(t.shape[0] + 1, dtype=_np.int64)
    if counts:
        _np.cumsum(_np.concatenate(counts), out=off[1:])
    p, f, n = _isosurf.extract_unstructured(pts.tobytes(), t.tobytes(), off.tobytes(),
                                            c.tobytes(), vals.tobytes(), float(level),
                                            bool(invert), int(threads), bool(normals))
    v = _np.frombuffer(p, dtype=_np.float32).reshape(-1, 3)
    tri = _np.frombuffer(f, dtype=_np.uint32).reshape(-1, 3)
    nrm = _np.frombuffer(n, dtype=_np.float32).reshape(-1, 3) if n is not None else None
    return Mesh(v, tri, nrm)


class UnstructuredGrid:
    """An unstructured grid read by :func:`load_unstructured`: ``points``
    (n, 3), ``cells`` meshio-style ``(type, array)`` blocks (wedges in
    meshio's node order), ``point_data`` and ``cell_data`` dicts of arrays
    ((n,) or (n, components); cell data in the order of the blocks' cells)."""

    def __init__(self, points, cells, point_data, cell_data, file_format):
        self.points = points
        self.cells = cells
        self.point_data = point_data
        self.cell_data = cell_data
        self.format = file_format

    def extract(self, level, var=None, **kwargs):
        """extract_unstructured on this grid's point array ``var`` (None:
        the first one-component point array)."""
        if var is None:
            names = [k for k, a in self.point_data.items() if a.ndim == 1]
            if not names:
                raise ValueError("the grid has no one-component point array")
            var = names[0]
        return extract_unstructured(self.points, self.cells, self.point_data[var], level,
                                    **kwargs)

    def __repr__(self):
        blocks = ", ".join(f"{len(d)} {k}" for k, d in self.cells)
        return (f"UnstructuredGrid({self.points.shape[0]} points; {blocks}; point data "
                f"{list(self.point_data)}; cell data {list(self.cell_data)})")


def load_unstructured(path):
    """Reads a .vtu, legacy VTK UNSTRUCTURED_GRID or Gmsh .msh 4.1 file
    (docs/unstructured.md) into an :class:`UnstructuredGrid`."""
    pts, types, offsets, conn, fmt, arrays = _isosurf.read_unstructured(str(path))
    points = _np.frombuffer(pts, dtype=_np.float64).reshape(-1, 3)
    t = _np.frombuffer(types, dtype=_np.uint8)
    off = _np.frombuffer(offsets, dtype=_np.int64)
    c = _np.frombuffer(conn, dtype=_np.int64)
    cells, order = [], []
    start = 0
    for end in list(_np.flatnonzero(_np.diff(t)) + 1) + [t.shape[0]]:
        if end == start:
            continue
        kind = _CELL_NAMES[int(t[start])]
        k = int(off[start + 1] - off[start])
        block = c[off[start]:off[end]].reshape(-1, k)
        perm = _CELL_TYPES[kind][1]
        if perm is not None:
            block = block[:, _np.argsort(perm)]
        cells.append((kind, block))
        start = end
    point_data, cell_data = {}, {}
    for name, comps, is_cell, data in arrays:
        a = _np.frombuffer(data, dtype=_np.float64)
        a = a.reshape(-1, comps) if comps > 1 else a
        (cell_data if is_cell else point_data)[name] = a
    return UnstructuredGrid(points, cells, point_data, cell_data, fmt)


def presmooth(volume, sigma, *, threads=0, progress=None):
    """A Gaussian blur of `volume` (numpy ``[z, y, x]``, any sample type) as a
    new float32 array: ``isosurf_volume_gaussian``, what ``extract
    --presmooth SIGMA`` does. `sigma` in voxels, (0, 64]; kernel radius
    ``floor(4 sigma + 0.5)``, edges reflected, as
    ``scipy.ndimage.gaussian_filter(volume, sigma)``. The same bytes for any
    `threads`; `progress` as in :meth:`Mesh.smooth`. The GIL is released."""
    if isinstance(volume, Volume):
        volume = volume.data  # the stored values (the blur commutes with the scale)
    return _isosurf.volume_gaussian(_np.asarray(volume), float(sigma), int(threads), progress)


def fill_holes(volume, level, *, invert=False):
    """`volume` with its cavities at `level` filled: outside samples (below
    `level`; with invert, at or above it) that no 6-connected path of outside
    samples joins to the border become the largest sample (the smallest with
    invert): ``isosurf_volume_fill_holes``, what ``extract --fill-holes``
    does. Returns (array of the same dtype, number of samples filled). For a
    :class:`Volume`, `level` is a physical value (value_scale, value_offset)
    and the array returned holds stored values."""
    level = float(level)
    if isinstance(volume, Volume):
        scale = volume.value_scale or 1.0
        level = (level - volume.value_offset) / scale
        if scale < 0:
            invert = not invert
        volume = volume.data
    return _isosurf.volume_fill_holes(_np.asarray(volume), level, bool(invert))
