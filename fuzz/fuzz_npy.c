/* fuzz_npy.c - NumPy .npy files: magic, version, header dict, shape, dtype
 * descr, fortran_order, then the samples. */
#include "fuzz_util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char path[512];
    fuzz_write_file(fuzz_path(path, "input.npy"), data, size);
    fuzz_read_volume(path, NULL, 0);
    return 0;
}
