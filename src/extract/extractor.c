/*
 * extractor.c - isosurf_extractor: one volume indexed once and extracted at
 * many levels (issue 30). The index (volume_index.c) is what a new level
 * saves: blocks whose sample range does not contain the level are set from
 * their class without reading their samples. The working buffers are
 * reused through the default allocator's cache of freed mappings
 * (alloc.c); the extraction itself is isosurf_extract's, so every mesh has
 * its bytes.
 */
#include "common.h"

#include <math.h>
#include <string.h>

struct isosurf_extractor {
    isosurf_volume volume;           /* the caller's view (samples not copied) */
    isosurf_extract_options options; /* the defaults of every extraction */
    isosurf_volume_index *index;
    isosurf_allocator allocator; /* of this struct */
};

isosurf_status isosurf_extractor_new(const isosurf_volume *volume,
                                     const isosurf_extract_options *options,
                                     isosurf_extractor **out, isosurf_error *err)
{
    ISOSURF_REQUIRE(out != NULL, err);
    *out = NULL;
    ISOSURF_REQUIRE(volume != NULL, err);
    isosurf_extract_options o = {0};
    if (options)
        o = *options;
    ISOSURF_RETURN_IF(o.index != NULL, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "extractor: options->index must be NULL (the extractor builds its own)");
    ISOSURF_RETURN_IF(o.threads < 0, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "extractor: threads = %d must be 0 (all cores) or positive", o.threads);
    isosurf_status st = isosurf_volume_validate(volume, err);
    if (st != ISOSURF_OK)
        return st;
    isosurf_allocator a = isosurf__allocator_resolve(o.allocator);
    isosurf_extractor *x = isosurf__calloc(&a, 1, sizeof *x);
    ISOSURF_RETURN_IF(!x, err, ISOSURF_ERR_NO_MEMORY, "extractor: out of memory");
    x->volume = *volume;
    x->options = o;
    x->allocator = a;
    st = isosurf_volume_index_build(volume, o.threads, o.allocator, &x->index, err);
    if (st != ISOSURF_OK) {
        isosurf__free(&a, x);
        return st;
    }
    *out = x;
    return ISOSURF_OK;
}

isosurf_status isosurf_extractor_extract_with(const isosurf_extractor *extractor, double level,
                                              const isosurf_extract_options *options,
                                              isosurf_mesh *out, isosurf_error *err)
{
    ISOSURF_REQUIRE(out != NULL, err);
    memset(out, 0, sizeof *out);
    ISOSURF_REQUIRE(extractor != NULL, err);
    isosurf_extract_options o = options ? *options : extractor->options;
    o.index = extractor->index;
    return isosurf_extract(&extractor->volume, level, &o, out, err);
}

isosurf_status isosurf_extractor_extract(const isosurf_extractor *extractor, double level,
                                         isosurf_mesh *out, isosurf_error *err)
{
    return isosurf_extractor_extract_with(extractor, level, NULL, out, err);
}

void isosurf_extractor_range(const isosurf_extractor *extractor, double *min, double *max)
{
    if (extractor) {
        isosurf_volume_index_range(extractor->index, min, max);
        return;
    }
    if (min)
        *min = NAN;
    if (max)
        *max = NAN;
}

void isosurf_extractor_free(isosurf_extractor *extractor)
{
    if (!extractor)
        return;
    isosurf_allocator a = extractor->allocator;
    isosurf_volume_index_free(extractor->index);
    isosurf__free(&a, extractor);
}
