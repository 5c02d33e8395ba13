/* fuzz_ply.c - the PLY reader on a file in memory, also with the label
 * pairs of a label mesh (label_front, label_back face properties). */
#include "fuzz_mesh.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_read_mesh("input.ply", data, size, ISOSURF_MESH_FORMAT_PLY);
    isosurf_mesh m;
    int32_t *labels = NULL;
    isosurf_error err;
    memset(&m, 0, sizeof m);
    isosurf_allocator a = isosurf__allocator_resolve(NULL);
    isosurf_status st = isosurf__ply_read_labeled("input.ply", data, size, &a, &m, &labels, &err);
    if (st != ISOSURF_OK) {
        fuzz_check_error(st, &err, 0);
        FUZZ_ASSERT(m.positions == NULL && labels == NULL, "failed read left buffers");
        return 0;
    }
    fuzz_check_mesh_indices(&m);
    long long sum = 0;
    for (size_t i = 0; labels && i < 2 * m.triangle_count; i++)
        sum += labels[i]; /* every triangle has its pair */
    (void)sum;
    isosurf__free(&a, labels);
    isosurf_mesh_free(&m);
    return 0;
}
