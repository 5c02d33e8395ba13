// dicom_adapter.cpp - DCMTK behind the C interface of dicom_adapter.h: reads
// the attributes dicom.c needs and decodes the pixel data, nothing else.
// DCMTK's dcmdata reads the file (meta header required: ERM_fileOnly);
// DcmElement::getUncompressedFrame copies or decodes one frame at a time
// straight into the caller's buffer, through the decoders registered once
// per process (dcmjpeg: JPEG lossless processes 14 and 14 SV1, baseline,
// extended; dcmjpls: JPEG-LS; dcmdata: RLE). Built as its own module,
// libisosurf_dicom.so, whose one export is isosurf_dicom_module() (loaded
// by dicom_module.c on the first DICOM read).
#include "dicom_adapter.h"

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dccodec.h>
#include <dcmtk/dcmdata/dcdatset.h>
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcmetinf.h>
#include <dcmtk/dcmdata/dcpixel.h>
#include <dcmtk/dcmdata/dcrledrg.h>
#include <dcmtk/dcmdata/dcuid.h>
#include <dcmtk/dcmdata/dcxfer.h>
#include <dcmtk/dcmjpeg/djdecode.h>
#include <dcmtk/dcmjpls/djdecode.h>
#include <dcmtk/oflog/oflog.h>

#include <cstdio>
#include <cstring>

namespace {

// The decoders and the silent logger, once per process (a function-local
// static is initialised exactly once even when threads race to it).
struct dcmtk_setup {
    dcmtk_setup()
    {
        OFLog::getLogger("dcmtk").setLogLevel(OFLogger::OFF_LOG_LEVEL);
        DJDecoderRegistration::registerCodecs();
        DJLSDecoderRegistration::registerCodecs();
        DcmRLEDecoderRegistration::registerCodecs();
    }
    // At exit, before DCMTK's codec list is destroyed: the codecs in it are
    // allocations that LeakSanitizer reports once the list is gone.
    ~dcmtk_setup()
    {
        DcmRLEDecoderRegistration::cleanup();
        DJLSDecoderRegistration::cleanup();
        DJDecoderRegistration::cleanup();
    }
};

void setup_once()
{
    static dcmtk_setup setup;
    (void)setup;
}

void say(char *msg, size_t size, const char *fmt, const char *a = "", const char *b = "")
{
    if (msg && size)
        std::snprintf(msg, size, fmt, a, b);
}

unsigned get_us(DcmItem *ds, const DcmTagKey &tag)
{
    Uint16 v = 0;
    return ds->findAndGetUint16(tag, v).good() ? v : 0;
}

// 1 when all n values of the (multi-valued, decimal string) tag are there.
int get_doubles(DcmItem *ds, const DcmTagKey &tag, double *v, unsigned n)
{
    for (unsigned i = 0; i < n; i++) {
        Float64 x = 0;
        if (ds->findAndGetFloat64(tag, x, i).bad())
            return 0;
        v[i] = x;
    }
    return 1;
}

void get_string(DcmItem *ds, const DcmTagKey &tag, char *dst, size_t size)
{
    OFString s;
    dst[0] = '\0';
    if (ds->findAndGetOFString(tag, s).good())
        std::snprintf(dst, size, "%s", s.c_str());
}

isosurf_status load(DcmFileFormat &ff, const char *path, char *msg, size_t msg_size)
{
    setup_once();
    // Values longer than DCM_MaxReadLength (the pixel data) stay in the file
    // until they are asked for, so reading a header costs little.
    OFCondition c =
        ff.loadFile(path, EXS_Unknown, EGL_noChange, DCM_MaxReadLength, ERM_fileOnly);
    if (c.bad()) {
        say(msg, msg_size, "DCMTK cannot parse it (%s): the file is truncated or damaged",
            c.text());
        return ISOSURF_ERR_FORMAT;
    }
    return ISOSURF_OK;
}

} // namespace

static isosurf_status read_header(const char *path, isosurf_dicom_header *h, char *msg,
                                  size_t msg_size)
{
    std::memset(h, 0, sizeof *h);
    try {
        DcmFileFormat ff;
        isosurf_status st = load(ff, path, msg, msg_size);
        if (st)
            return st;
        DcmMetaInfo *meta = ff.getMetaInfo();
        DcmDataset *ds = ff.getDataset();
        char media_class[68];
        get_string(meta, DCM_MediaStorageSOPClassUID, media_class, sizeof media_class);
        h->is_dicomdir = std::strcmp(media_class, UID_MediaStorageDirectoryStorage) == 0;
        get_string(meta, DCM_TransferSyntaxUID, h->transfer_syntax, sizeof h->transfer_syntax);
        DcmXfer xfer(ds->getOriginalXfer());
        h->compressed = xfer.isEncapsulated() || xfer.getStreamCompression() != ESC_none;
        std::snprintf(h->transfer_syntax_name, sizeof h->transfer_syntax_name, "%s",
                      xfer.getXferName());
        h->rows = get_us(ds, DCM_Rows);
        h->columns = get_us(ds, DCM_Columns);
        h->bits_allocated = get_us(ds, DCM_BitsAllocated);
        h->bits_stored = get_us(ds, DCM_BitsStored);
        h->high_bit = get_us(ds, DCM_HighBit);
        h->pixel_representation = get_us(ds, DCM_PixelRepresentation);
        h->samples_per_pixel = get_us(ds, DCM_SamplesPerPixel);
        Sint32 frames = 1;
        h->frames = ds->findAndGetSint32(DCM_NumberOfFrames, frames).good() ? frames : 1;
        h->has_position = get_doubles(ds, DCM_ImagePositionPatient, h->position, 3);
        h->has_orientation = get_doubles(ds, DCM_ImageOrientationPatient, h->orientation, 6);
        h->has_pixel_spacing = get_doubles(ds, DCM_PixelSpacing, h->pixel_spacing, 2);
        h->slope = 1.0;
        h->intercept = 0.0;
        double v;
        if (get_doubles(ds, DCM_RescaleSlope, &v, 1)) {
            h->slope = v;
            h->has_rescale = 1;
        }
        if (get_doubles(ds, DCM_RescaleIntercept, &v, 1)) {
            h->intercept = v;
            h->has_rescale = 1;
        }
        if (get_doubles(ds, DCM_SliceThickness, &v, 1))
            h->slice_thickness = v;
        if (get_doubles(ds, DCM_SpacingBetweenSlices, &v, 1))
            h->spacing_between_slices = v;
        Sint32 instance = 0;
        if (ds->findAndGetSint32(DCM_InstanceNumber, instance).good())
            h->instance_number = instance;
        h->has_pixel_data = ds->tagExists(DCM_PixelData);
        get_string(ds, DCM_SeriesInstanceUID, h->series_uid, sizeof h->series_uid);
        get_string(ds, DCM_PhotometricInterpretation, h->photometric, sizeof h->photometric);
        return ISOSURF_OK;
    } catch (const std::bad_alloc &) {
        say(msg, msg_size, "out of memory reading the DICOM header");
        return ISOSURF_ERR_NO_MEMORY;
    } catch (...) {
        say(msg, msg_size, "DCMTK failed reading the DICOM header");
        return ISOSURF_ERR_FORMAT;
    }
}

static isosurf_status read_pixels(const char *path, void *dst, size_t dst_size, char *msg,
                                  size_t msg_size)
{
    try {
        DcmFileFormat ff;
        isosurf_status st = load(ff, path, msg, msg_size);
        if (st)
            return st;
        DcmDataset *ds = ff.getDataset();
        DcmElement *el = NULL;
        if (ds->findAndGetElement(DCM_PixelData, el).bad() || !el) {
            say(msg, msg_size, "no PixelData (7FE0,0010)");
            return ISOSURF_ERR_FORMAT;
        }
        Sint32 frames = 1;
        if (ds->findAndGetSint32(DCM_NumberOfFrames, frames).bad() || frames < 1)
            frames = 1;
        Uint32 frame_size = 0;
        OFCondition c = el->getUncompressedFrameSize(ds, frame_size);
        if (c.bad() || frame_size == 0 || (size_t)frame_size * (size_t)frames != dst_size) {
            char want[96];
            std::snprintf(want, sizeof want, "%zu bytes in %d frame(s)", dst_size, (int)frames);
            say(msg, msg_size, "the pixel data is not the %s that its header declares: %s", want,
                c.bad() ? c.text() : "another frame size");
            return ISOSURF_ERR_FORMAT;
        }
        DcmXfer xfer(ds->getOriginalXfer());
        if (xfer.isEncapsulated() && !DcmCodecList::canChangeCoding(xfer.getXfer(),
                                                                    EXS_LittleEndianExplicit)) {
            say(msg, msg_size, "transfer syntax %s (%s) cannot be decoded", xfer.getXferName(),
                xfer.getXferID());
            return ISOSURF_ERR_UNSUPPORTED;
        }
        Uint32 fragment = 0;
        OFString colour;
        unsigned char *out = static_cast<unsigned char *>(dst);
        for (Sint32 f = 0; f < frames; f++) {
            c = el->getUncompressedFrame(ds, (Uint32)f, fragment, out + (size_t)f * frame_size,
                                         frame_size, colour, NULL);
            if (c.bad()) {
                char which[96];
                std::snprintf(which, sizeof which, "frame %d (%s)", (int)f, xfer.getXferName());
                say(msg, msg_size, "the pixel data of %s cannot be read: %s", which, c.text());
                return ISOSURF_ERR_FORMAT;
            }
        }
        return ISOSURF_OK;
    } catch (const std::bad_alloc &) {
        say(msg, msg_size, "out of memory decoding the pixel data");
        return ISOSURF_ERR_NO_MEMORY;
    } catch (...) {
        say(msg, msg_size, "DCMTK failed decoding the pixel data");
        return ISOSURF_ERR_FORMAT;
    }
}

// The module's one export (the rest is hidden: CXX_VISIBILITY_PRESET).
extern "C" __attribute__((visibility("default"))) const isosurf_dicom_module_api *
isosurf_dicom_module(void)
{
    static const isosurf_dicom_module_api api = {ISOSURF_DICOM_MODULE_VERSION,
                                                 sizeof(isosurf_dicom_header), read_header,
                                                 read_pixels};
    return &api;
}
