/*
 * fuzz_tiff.c - TIFF stacks through libtiff: directories, page checks,
 * strips and tiles, every compression libtiff decodes. The first byte picks
 * the mode: 0 writes the rest as input.tif; 1 writes it with no extension
 * (the reader must sniff the "II*" / "MM*" magic). In builds without
 * libtiff the reader answers UNSUPPORTED, which is a valid answer too.
 */
#include "fuzz_util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    return fuzz_read_named_or_sniffed(data, size, "input.tif");
}
