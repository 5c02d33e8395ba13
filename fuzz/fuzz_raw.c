/*
 * fuzz_raw.c - raw sample files with fuzzer-chosen header options. The
 * first 24 bytes are the options (three little-endian u32 dims, a sample
 * type byte, an endian byte, two bytes unused, a u64 offset); the rest is
 * the file. Dims of 0 or an unknown type must be refused (INVALID_ARGUMENT
 * is allowed here: these are caller options); dims whose product overflows,
 * offsets past the end and short files must fail with a message.
 */
#include "fuzz_util.h"

static uint64_t get_le(const uint8_t *p, int n)
{
    uint64_t v = 0;
    for (int i = n - 1; i >= 0; i--)
        v = v << 8 | p[i];
    return v;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 24)
        return 0;
    isosurf_read_options o = {.format = ISOSURF_VOLUME_FORMAT_RAW};
    for (int a = 0; a < 3; a++)
        o.raw_dims[a] = (size_t)get_le(data + 4 * a, 4);
    o.raw_dtype = (isosurf_dtype)(data[12] % 10); /* 8 and 9 are unknown types */
    o.raw_big_endian = data[13] & 1;
    o.raw_offset = get_le(data + 16, 8) % 64 == 63 ? get_le(data + 16, 8) : data[16] % 32;
    char path[512];
    fuzz_write_file(fuzz_path(path, "input.raw"), data + 24, size - 24);
    fuzz_read_volume(path, &o, 1);
    return 0;
}
