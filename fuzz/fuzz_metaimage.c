/*
 * fuzz_metaimage.c - MetaImage headers, LOCAL and detached, raw, ascii and
 * zlib. The first byte picks the mode:
 *   0: the rest is an .mha file as is;
 *   1: the rest is a header, written as input.mhd; its detached data file
 *      may be named data.raw or data.zraw (both exist: a fixed ramp of bytes,
 *      and the same ramp zlib-compressed);
 *   2: the rest is "header lines up to ElementDataFile\nsamples": the target
 *      zlib-compresses the samples, so the fuzzer mutates inflated bytes;
 *   3: the rest is written with no extension (the reader must sniff it).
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
        fuzz_write_file(fuzz_path(path, "input.mha"), rest, n);
        break;
    case 1:
        fuzz_write_detached_ramp("data.raw", "data.zraw", 5, 0);
        fuzz_write_file(fuzz_path(path, "input.mhd"), rest, n);
        break;
    case 2: {
        size_t head = fuzz_after_line_with(rest, n, "ElementDataFile");
        fuzz_write_with_zlib(fuzz_path(path, "input.mha"), rest, head, rest + head, n - head);
        break;
    }
    default:
        fuzz_write_file(fuzz_path(path, "input"), rest, n);
        break;
    }
    fuzz_read_volume(path, NULL, 0);
    return 0;
}
