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

static void write_detached_data(void)
{
    static int done;
    if (done)
        return;
    unsigned char ramp[4096];
    for (size_t i = 0; i < sizeof ramp; i++)
        ramp[i] = (unsigned char)(i * 7 + (i >> 8));
    char path[512];
    fuzz_write_file(fuzz_path(path, "data.raw"), ramp, sizeof ramp);
    fuzz_write_gzip(fuzz_path(path, "data.raw.gz"), ramp, sizeof ramp);
    done = 1;
}

/* Header bytes, then a gzip member of `payload`, into one file. */
static void write_attached_gzip(const char *path, const uint8_t *head, size_t head_size,
                                const uint8_t *payload, size_t payload_size)
{
    char gz_path[512];
    fuzz_write_gzip(fuzz_path(gz_path, "payload.gz"), payload, payload_size);
    FILE *in = fopen(gz_path, "rb");
    FILE *out = fopen(path, "wb");
    if (!in || !out)
        abort();
    if (head_size && fwrite(head, 1, head_size, out) != head_size)
        abort();
    unsigned char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, in)) > 0)
        if (fwrite(buf, 1, n, out) != n)
            abort();
    fclose(in);
    if (fclose(out) != 0)
        abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1)
        return 0;
    const uint8_t *rest = data + 1;
    size_t n = size - 1;
    char path[512];
    switch (data[0] % 3) {
    case 0:
        fuzz_write_file(fuzz_path(path, "input.nrrd"), rest, n);
        break;
    case 1:
        write_detached_data();
        fuzz_write_file(fuzz_path(path, "input.nhdr"), rest, n);
        break;
    default: {
        size_t head = 0;
        while (head + 1 < n && !(rest[head] == '\n' && rest[head + 1] == '\n'))
            head++;
        head = head + 2 <= n ? head + 2 : n;
        write_attached_gzip(fuzz_path(path, "input.nrrd"), rest, head, rest + head, n - head);
        break;
    }
    }
    fuzz_read_volume(path, NULL, 0);
    return 0;
}
