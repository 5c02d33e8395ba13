#!/usr/bin/env bash
# tests/install/header_cxx.sh SOURCE_DIR - include/isosurf.h compiles as
# C++ with warnings as errors, and its zero-means-default option structs
# value-initialise with {} (C's = {0} is C only).
set -euo pipefail
src=$1
cxx=${CXX:-g++}
command -v "$cxx" >/dev/null || { echo "header_cxx: no $cxx; skipped"; exit 0; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat >"$tmp/header.cpp" <<'CPP'
#include "isosurf.h"

int main()
{
    isosurf_extract_options opt{};
    isosurf_smooth_options smooth{};
    isosurf_decimate_options decimate{};
    isosurf_error err{};
    isosurf_mesh mesh{};
    (void)smooth;
    (void)decimate;
    (void)err;
    (void)mesh;
    return opt.method == 0 ? 0 : 1;
}
CPP
for std in c++11 c++17; do
    "$cxx" -std=$std -Wall -Wextra -Wpedantic -Werror -I"$src/include" -c "$tmp/header.cpp" \
        -o "$tmp/header.o"
done
echo "header_cxx: include/isosurf.h compiles as C++11 and C++17 with -Wall -Wextra -Werror"
