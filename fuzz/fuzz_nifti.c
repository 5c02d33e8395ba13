/*
 * fuzz_nifti.c - NIfTI-1 and NIfTI-2 files, plain and gzip. The first byte
 * picks the mode: 0 writes the rest as input.nii; 1 gzips it (the fuzzer
 * mutates the inflated header and samples) into input.nii.gz; 2 writes the
 * rest as input.nii.gz as is (the fuzzer mutates the gzip stream); 3 writes
 * it under a name with no extension, so the reader must sniff the format.
 */
#include "fuzz_util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    unsigned mode;
    const uint8_t *rest;
    size_t n;
    if (!fuzz_split_mode(data, size, 4, &mode, &rest, &n))
        return 0;
    char path[512];
    switch (mode) {
    case 0:
        fuzz_write_file(fuzz_path(path, "input.nii"), rest, n);
        break;
    case 1:
        fuzz_write_gzip(fuzz_path(path, "input.nii.gz"), rest, n);
        break;
    case 2:
        fuzz_write_file(fuzz_path(path, "input.nii.gz"), rest, n);
        break;
    default:
        fuzz_write_file(fuzz_path(path, "input"), rest, n);
        break;
    }
    fuzz_read_volume(path, NULL, 0);
    return 0;
}
