/*
 * fuzz_nrrd.c - NRRD headers, attached and detached, raw, ascii and gzip.
 * The first byte picks the mode:
 *   0: the rest is an attached .nrrd file as is;
 *   1: the rest is a header, written as input.nhdr; its detached data file
 *      may be named data.raw or data.raw.gz (both exist: a fixed ramp of
 *      bytes, and the same ramp gzipped);
 *   2: the rest is "header\n\nsamples": the samples are gzipped by the target
 *      and attached after the header, so the fuzzer mutates inflated bytes.
 */
#include "fuzz_util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    unsigned mode;
    const uint8_t *rest;
    size_t n;
    if (!fuzz_split_mode(data, size, 3, &mode, &rest, &n))
        return 0;
    char path[512];
    switch (mode) {
    case 0:
        fuzz_write_file(fuzz_path(path, "input.nrrd"), rest, n);
        break;
    case 1:
        fuzz_write_detached_ramp("data.raw", "data.raw.gz", 7, 1);
        fuzz_write_file(fuzz_path(path, "input.nhdr"), rest, n);
        break;
    default: {
        size_t head = 0;
        while (head + 1 < n && !(rest[head] == '\n' && rest[head + 1] == '\n'))
            head++;
        head = head + 2 <= n ? head + 2 : n;
        fuzz_write_with_gzip(fuzz_path(path, "input.nrrd"), rest, head, rest + head, n - head);
        break;
    }
    }
    fuzz_read_volume(path, NULL, 0);
    return 0;
}
