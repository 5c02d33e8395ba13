#!/usr/bin/env bash
# Issue 26's proof that chunked and compressed volumes larger than memory are
# extracted slab by slab: a 1024^3 uint8 chunked-gzip HDF5 dataset and the
# same samples as a .nii.gz (1 GiB each once inflated) extracted inside a
# 256 MiB memory cgroup give the same bytes as the unlimited run. The same
# script at 512^3 in 96 MiB is the ctest formats_test_slab_memory.
# Usage: bash bench/slab_memory.sh [ISOSURF [N [LIMIT_MIB]]]   (as root)
here=$(cd "$(dirname "$0")" && pwd)
bin=${1:-$here/../build/isosurf}
exec bash "$here/../tests/formats/test_slab_memory.sh" "$bin" "${TMPDIR:-/tmp}/isosurf-slab-memory" \
    "${2:-1024}" "${3:-256}"
