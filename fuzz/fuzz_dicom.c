/*
 * fuzz_dicom.c - one DICOM file through DCMTK (dicom_adapter.cpp: meta
 * header, data set, every transfer syntax it decodes) and dicom.c (size and
 * bit-layout checks, BitsStored masking, a single slice or a multi-frame
 * image). The first byte picks the mode: 0 writes the rest as input.dcm; 1
 * with no extension (the reader must sniff "DICM" at byte 128). In builds
 * without DCMTK the reader answers UNSUPPORTED, a valid answer too. Series
 * checks across files are fuzzed by fuzz_dicom_series.c.
 */
#include "fuzz_util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1)
        return 0;
    char path[512];
    fuzz_write_file(fuzz_path(path, data[0] % 2 ? "input" : "input.dcm"), data + 1, size - 1);
    isosurf_read_options o = {0};
    o.max_bytes = (size_t)256 << 20;
    fuzz_read_volume(path, &o, 0);
    return 0;
}
