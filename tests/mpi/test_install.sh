#!/usr/bin/env bash
# libisosurf_mpi installed (cmake --install; cmake/install.cmake's MPI
# block): the header, the library, isosurf-mpi and isosurf_mpi.pc; a
# program of its own (install/mpi_consumer.c) builds from the prefix alone
# with mpicc and pkg-config, runs on 3 ranks and writes the bytes of
# `isosurf extract`, and the installed isosurf-mpi runs.
src=$(cd "$(dirname "$0")" && pwd)
. "$src/lib.sh"
build=$(dirname "$MPI_TOOL")
prefix=$TMP/prefix
if ! command -v mpicc >/dev/null || ! command -v pkg-config >/dev/null; then
    echo "skip: mpicc or pkg-config missing"
    exit 0
fi
checks=$((checks + 1))
if ! cmake --install "$build" --prefix "$prefix" >install.log 2>&1; then
    echo "FAIL: cmake --install"
    cat install.log
    fails=$((fails + 1))
fi
pc=$(find "$prefix" -name isosurf_mpi.pc)
for f in "$prefix/include/isosurf_mpi.h" "$prefix/bin/isosurf-mpi" "$pc" \
    "$(dirname "$(dirname "$pc")")/libisosurf_mpi.a"; do
    checks=$((checks + 1))
    [ -f "$f" ] || { echo "FAIL: not installed: $f"; fails=$((fails + 1)); }
done
checks=$((checks + 1))
export PKG_CONFIG_PATH=$(dirname "$pc")
# shellcheck disable=SC2046
if ! mpicc -Wall -Werror "$src/install/mpi_consumer.c" $(pkg-config --cflags isosurf_mpi) \
    $(pkg-config --static --libs isosurf_mpi | sed 's/-lisosurf\b/-l:libisosurf.a/') \
    -o consumer 2>build.log; then
    echo "FAIL: the consumer does not build from the prefix"
    cat build.log
    fails=$((fails + 1))
elif ! timeout 120 "$MPIEXEC" -n 3 --oversubscribe ./consumer many.ply >out.txt ||
    ! grep -q '^triangles [1-9][0-9]* components 1 euler ' out.txt; then
    echo "FAIL: the consumer on 3 ranks"
    cat out.txt
    fails=$((fails + 1))
else
    "$ONE_TOOL" extract gen:gyroid:32 --space index -o one.ply -q
    cmp -s one.ply many.ply || { echo "FAIL: the consumer's file differs"; fails=$((fails + 1)); }
fi
checks=$((checks + 1))
rm -f many.ply
timeout 120 "$MPIEXEC" -n 2 --oversubscribe "$prefix/bin/isosurf-mpi" extract gen:gyroid:32 \
    --space index -o many.ply -q && cmp -s one.ply many.ply ||
    { echo "FAIL: the installed isosurf-mpi"; fails=$((fails + 1)); }
finish
