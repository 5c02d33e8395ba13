#!/usr/bin/env bash
# tests/install/install.sh BUILD_DIR SOURCE_DIR TMP - installs the build into
# TMP/prefix with `cmake --install`, then, from TMP/user with a bare
# environment (no build tree on PATH, no LD_LIBRARY_PATH, no
# CMAKE_PREFIX_PATH but the prefix), checks that:
#   - a C program builds and runs through pkg-config, with libisosurf.so
#     (SONAME libisosurf.so.0) and with libisosurf.a;
#   - a CMake project builds and runs through find_package(isosurf), with
#     isosurf::isosurf (static) and isosurf::isosurf_shared;
#   - the installed CLI runs (--version; extract gen:sphere:32 writes the
#     same bytes as the build's CLI) and loads the installed DICOM module;
#   - the man page and the bash completion are installed;
#   - the examples (examples/) build both ways and write the bytes of
#     `isosurf extract` (nifti_to_ply, stream_raw) and `isosurf process`;
#   - moved to another folder, the prefix still works: its CLI, its DICOM
#     module and a program built through its (relocatable) isosurf.pc.
set -euo pipefail
build=$(cd "$1" && pwd) src=$(cd "$2" && pwd) tmp=$3
rm -rf "$tmp"
mkdir -p "$tmp/user"
tmp=$(cd "$tmp" && pwd)
prefix=$tmp/prefix user=$tmp/user
fail() { echo "install: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$prefix" >"$tmp/install.log" ||
    { cat "$tmp/install.log" >&2; fail "cmake --install failed"; }

pc=$(find "$prefix" -name isosurf.pc)
[ -n "$pc" ] || fail "no isosurf.pc under $prefix"
libdir=$(dirname "$(dirname "$pc")")
version=$(sed -n 's/^Version: //p' "$pc")
for f in include/isosurf.h bin/isosurf share/man/man1/isosurf.1 \
         share/bash-completion/completions/isosurf share/doc/isosurf/LICENSE; do
    [ -f "$prefix/$f" ] || fail "$f not installed"
done
for f in libisosurf.a libisosurf.so "libisosurf.so.${version%%.*}" "libisosurf.so.$version" \
         cmake/isosurf/isosurfConfig.cmake cmake/isosurf/isosurfConfigVersion.cmake; do
    [ -e "$libdir/$f" ] || fail "$libdir/$f not installed"
done
soname=$(readelf -d "$libdir/libisosurf.so" | sed -n 's/.*(SONAME).*\[\(.*\)\]/\1/p')
[ "$soname" = "libisosurf.so.${version%%.*}" ] || fail "SONAME '$soname'"
if [ -f "$build/libisosurf_dicom.so" ]; then
    [ -f "$libdir/isosurf/libisosurf_dicom.so" ] || fail "the DICOM module is not in $libdir/isosurf"
fi

# Nothing installed points into the build or source tree: no RPATH/RUNPATH
# of a binary, no path in the .pc file, the CMake package, the man page or
# the completion.
for f in "$prefix/bin/isosurf" "$libdir"/libisosurf.so.*.*.* "$libdir"/isosurf/*.so; do
    [ -f "$f" ] || continue
    ! readelf -d "$f" | grep -E 'R(UN)?PATH' | grep -qF -e "$build" -e "$src" ||
        fail "$f has a run path into the build tree: $(readelf -d "$f" | grep -E 'R(UN)?PATH')"
done
leaks=$(grep -rlF -e "$build" -e "$src" "$libdir/pkgconfig" "$libdir/cmake" "$prefix/share" "$prefix/include" || true)
[ -z "$leaks" ] || fail "installed files name the build or source tree: $leaks"

# From here on nothing of the build tree: a bare environment in another folder.
cp "$src/tests/install/consumer.c" "$user/"
cp -r "$src/tests/install/consumer" "$user/cmake_project"
bare() { (cd "$user" && env -i HOME="$user" PATH=/usr/local/bin:/usr/bin:/bin \
                             PKG_CONFIG_PATH="$libdir/pkgconfig" "$@"); }
needed() { readelf -d "$1" | grep -c "NEEDED.*libisosurf" || true; }

# pkg-config, shared.
bare sh -c 'cc -Wall -Werror consumer.c $(pkg-config --cflags --libs isosurf) \
            -Wl,-rpath,'"$libdir"' -o consumer_shared'
[ "$(needed "$user/consumer_shared")" = 1 ] || fail "consumer_shared does not link libisosurf.so"
bare ./consumer_shared || fail "consumer_shared failed"
# pkg-config, static: libisosurf.a by name, its dependencies from Libs.private.
bare sh -c 'cc -Wall -Werror consumer.c $(pkg-config --cflags isosurf) \
            $(pkg-config --static --libs isosurf | sed "s/-lisosurf\b/-l:libisosurf.a/") \
            -o consumer_static'
[ "$(needed "$user/consumer_static")" = 0 ] || fail "consumer_static links libisosurf.so"
bare ./consumer_static || fail "consumer_static failed"

# find_package.
bare cmake -S cmake_project -B cmake_build -DCMAKE_PREFIX_PATH="$prefix" \
    -DCMAKE_BUILD_RPATH="$libdir" >"$tmp/cmake_project.log" 2>&1 ||
    { cat "$tmp/cmake_project.log" >&2; fail "find_package project: configure failed"; }
bare cmake --build cmake_build >>"$tmp/cmake_project.log" 2>&1 ||
    { cat "$tmp/cmake_project.log" >&2; fail "find_package project: build failed"; }
[ "$(needed "$user/cmake_build/consumer_static")" = 0 ] || fail "isosurf::isosurf is not static"
[ "$(needed "$user/cmake_build/consumer_shared")" = 1 ] || fail "isosurf::isosurf_shared is not shared"
bare cmake_build/consumer_static || fail "find_package consumer_static failed"
bare cmake_build/consumer_shared || fail "find_package consumer_shared failed"

# The installed CLI.
cli=$prefix/bin/isosurf
[ "$(bare "$cli" --version)" = "isosurf $version" ] || fail "isosurf --version: $(bare "$cli" --version)"
bare "$cli" extract gen:sphere:32 -o sphere.ply >/dev/null || fail "installed isosurf extract failed"
"$build/isosurf" extract gen:sphere:32 -o "$tmp/sphere_build.ply" >/dev/null
cmp "$user/sphere.ply" "$tmp/sphere_build.ply" || fail "the installed CLI writes other bytes"
if [ -f "$libdir/isosurf/libisosurf_dicom.so" ]; then
    # A file with DICOM's magic loads the module (and then fails to parse).
    { head -c 128 /dev/zero; printf 'DICM'; head -c 64 /dev/zero; } >"$user/fake.dcm"
    loaded=$(bare env LD_DEBUG=files "$cli" info fake.dcm 2>&1 |
             sed -n 's/.*file=\([^ ]*libisosurf_dicom\.so\) .*/\1/p' | head -1) || true
    [ "$(realpath "${loaded:-/nonexistent}" 2>/dev/null)" = "$(realpath "$libdir/isosurf/libisosurf_dicom.so")" ] ||
        fail "the installed CLI loads the DICOM module from '${loaded:-nowhere}'"
fi
# The examples (examples/), through pkg-config and through find_package: the
# NIfTI one writes the CLI's bytes, the smoothing one those of `process`.
cp -r "$src/examples" "$user/examples"
for example in nifti_to_ply smooth_decimate stream_raw; do
    bare sh -c "cc -Wall -Wextra -Werror examples/$example.c \$(pkg-config --cflags --libs isosurf) \
                -Wl,-rpath,$libdir -o $example" || fail "examples/$example.c: pkg-config build failed"
done
bare cmake -S examples -B examples_build -DCMAKE_PREFIX_PATH="$prefix" >"$tmp/examples.log" 2>&1 &&
    bare cmake --build examples_build >>"$tmp/examples.log" 2>&1 ||
    { cat "$tmp/examples.log" >&2; fail "examples/CMakeLists.txt: find_package build failed"; }
bare "$cli" field torus:40 -o torus.nii.gz -q || fail "isosurf field failed"
bare "$cli" extract torus.nii.gz -l 0.1 -o torus_cli.ply -q || fail "isosurf extract torus.nii.gz failed"
bare "$cli" process torus_cli.ply --smooth taubin --decimate 0.5 -o torus_cli_small.ply -q ||
    fail "isosurf process failed"
bare "$cli" field torus:40 -o torus.raw -q || fail "isosurf field torus.raw failed"
bare "$cli" extract torus.raw --dims 40,40,40 --type f32 -l 0.1 -o torus_raw_cli.ply -q ||
    fail "isosurf extract torus.raw failed"
for built in . examples_build; do
    # Slabs of 7 layers: six parts, the last one shorter.
    bare "$built/stream_raw" torus.raw 40,40,40 f32 0.1 torus_raw.ply 7 >/dev/null ||
        fail "$built/stream_raw failed"
    cmp "$user/torus_raw.ply" "$user/torus_raw_cli.ply" ||
        fail "$built/stream_raw writes other bytes than the CLI"
    bare "$built/nifti_to_ply" torus.nii.gz 0.1 torus.ply >/dev/null || fail "$built/nifti_to_ply failed"
    cmp "$user/torus.ply" "$user/torus_cli.ply" || fail "$built/nifti_to_ply writes other bytes than the CLI"
    bare "$built/smooth_decimate" torus_cli.ply torus_small.ply >/dev/null ||
        fail "$built/smooth_decimate failed"
    cmp "$user/torus_small.ply" "$user/torus_cli_small.ply" ||
        fail "$built/smooth_decimate writes other bytes than isosurf process"
done

# The prefix moved elsewhere: nothing may point back to where it was
# installed (the shared consumer above has that path as its rpath, so a
# fresh one is built through the moved isosurf.pc).
moved=$tmp/moved/prefix
mkdir -p "$tmp/moved"
mv "$prefix" "$moved"
libdir=${libdir/#$prefix/$moved} cli=$moved/bin/isosurf
pc_prefix=$(bare pkg-config --variable=prefix isosurf)
[ "$(realpath "$pc_prefix")" = "$(realpath "$moved")" ] ||
    fail "the moved isosurf.pc gives prefix $pc_prefix"
bare sh -c 'cc -Wall -Werror consumer.c $(pkg-config --cflags --libs isosurf) \
            -Wl,-rpath,'"$libdir"' -o consumer_moved' || fail "consumer_moved: build failed"
bare ./consumer_moved || fail "consumer_moved failed"
bare "$cli" extract gen:sphere:32 -o sphere_moved.ply >/dev/null || fail "the moved CLI failed"
cmp "$user/sphere_moved.ply" "$tmp/sphere_build.ply" || fail "the moved CLI writes other bytes"
if [ -f "$libdir/isosurf/libisosurf_dicom.so" ]; then
    loaded=$(bare env LD_DEBUG=files "$cli" info fake.dcm 2>&1 |
             sed -n 's/.*file=\([^ ]*libisosurf_dicom\.so\) .*/\1/p' | head -1) || true
    [ "$(realpath "${loaded:-/nonexistent}" 2>/dev/null)" = "$(realpath "$libdir/isosurf/libisosurf_dicom.so")" ] ||
        fail "the moved CLI loads the DICOM module from '${loaded:-nowhere}'"
fi
bare env MANPATH="$moved/share/man" MANPAGER=cat man isosurf 2>/dev/null | grep -q '^SYNOPSIS' ||
    ! command -v man >/dev/null || fail "man isosurf does not find the moved prefix's page"

echo "install: $prefix works through pkg-config (shared, static), find_package and the CLI, also moved"
