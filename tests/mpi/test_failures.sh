#!/usr/bin/env bash
# isosurf-mpi's failures: a bad input, a rank that cannot read its planes,
# a memory limit on one rank or a full disk exits 1 on every rank with one
# message (from rank 0) naming the file and the failing rank, and leaves no
# output and no temporary file; a usage error exits 2 before anything is
# read. Every run is under a timeout: a
# rank left waiting for a failed one would fail the test, not hang it.
. "$(dirname "$0")/lib.sh"

# expect CODE WHAT PATTERN ARGS...: isosurf-mpi on 7 ranks exits CODE with
# one isosurf-mpi line on stderr that matches PATTERN; no out.ply, no temp.
expect() {
    local code=$1 what=$2 pattern=$3
    shift 3
    checks=$((checks + 1))
    rm -f out.ply
    mpi 7 extract "$@" 2>err.txt >/dev/null
    local rc=$?
    local lines
    lines=$(grep -c '^isosurf-mpi:' err.txt)
    if [ "$rc" -ne "$code" ]; then
        echo "FAIL: $what: exit $rc, expected $code (124: it hung)"
        fails=$((fails + 1))
    elif [ "$lines" -ne 1 ] || ! grep -q -- "$pattern" err.txt; then
        echo "FAIL: $what: expected one message matching '$pattern', got:"
        grep '^isosurf-mpi:' err.txt
        fails=$((fails + 1))
    elif ls -a | grep -q -- '\.mpi-' || [ -e out.ply ]; then
        echo "FAIL: $what: left a file behind:"
        ls -a
        fails=$((fails + 1))
    fi
}

"$ONE_TOOL" field torus:33 -o torus.raw -q
"$ONE_TOOL" field gyroid:20 -o gyroid.nii.gz -q
"$ONE_TOOL" field gyroid:20 -o gyroid.mha -q
head -c 100000 torus.raw > cut.raw
printf 'NRRD0004\ntype: float\ndimension: 3\nsizes: 33 33 33\nendian: little\nencoding: raw\ndata file: cut.raw\n\n' > cut.nhdr
echo "not a folder" > afile

expect 1 "missing file" "rank 0: missing.nii: cannot open" missing.nii -l 0 -o out.ply
expect 1 "compressed NIfTI" "not read in parts; raw, NRRD" gyroid.nii.gz -l 0 -o out.ply
expect 1 "MetaImage" "mha: this format is not read in parts" gyroid.mha -l 0 -o out.ply
expect 1 "raw shorter than its dims" "rank 0: cut.raw: raw data needs 143748 bytes" \
    cut.raw --dims 33,33,33 --type f32 -l 0 -o out.ply
# The data file ends inside rank 3's planes (mc33's parts hold two planes
# below and three above, issue 31): ranks 3..6 fail, ranks 0..2 do not; the
# message names the lowest failing rank.
expect 1 "detached NRRD cut in rank 3's planes" "rank 3: cut.nhdr: planes 13..22" \
    cut.nhdr -l 0 -o out.ply
expect 1 "output folder missing" "cannot create a temporary file in nofolder" \
    gen:sphere:20 -o nofolder/out.ply
expect 1 "output folder is a file" "cannot create a temporary file in afile" \
    gen:sphere:20 -o afile/out.ply
if [ "$(id -u)" -ne 0 ]; then
    mkdir -p ro && chmod 555 ro
    expect 1 "read-only folder" "cannot create a temporary file in ro" gen:sphere:20 -o ro/out.ply
fi

# A memory limit that the ranks with layers exceed before their count pass,
# while the ranks without layers go on to place their (empty) parts: every
# rank still exits 1 (the lowest failing rank named), none waits.
expect 1 "memory limit on some ranks" "rank 0: extract: the working memory alone" \
    gen:sphere:5 --max-memory 1K -o out.ply
expect 2 "bad --max-memory" "--max-memory: expected a size" gen:sphere:5 --max-memory lots -o out.ply
expect 2 "no -o" "missing -o" gen:sphere:20
expect 2 "not .ply" "binary PLY" gen:sphere:20 -o out.stl
expect 2 "unknown method" "-m: unknown method 'marching'" gen:sphere:20 -m marching -o out.ply
expect 2 "sn's relaxation" "unknown option '--relax'" gen:sphere:20 -m sn --relax 2 -o out.ply
expect 2 "bad threads" "--threads: expected" gen:sphere:20 --threads x -o out.ply
# a usage error wins over a missing input: nothing is read before the
# options are checked
expect 2 "usage error before reading" "binary PLY" missing.nii -l 0 -o out.stl
expect 2 "raw without type" "needs --type" torus.raw --dims 33,33,33 -l 0 -o out.ply
expect 2 "unknown option" "unknown option '--frobnicate'" gen:sphere:20 --frobnicate -o out.ply

# A memory limit on one rank only (rank 2 of 4, by MPMD: its own
# --max-memory): every rank exits 1, rank 0 names rank 2, nothing is left.
checks=$((checks + 1))
rm -f out.ply
timeout 120 "$MPIEXEC" --oversubscribe -n 2 "$MPI_TOOL" extract gen:gyroid:40 -o out.ply -q \
    : -n 1 "$MPI_TOOL" extract gen:gyroid:40 -o out.ply -q --max-memory 100K \
    : -n 1 "$MPI_TOOL" extract gen:gyroid:40 -o out.ply -q 2>err.txt
rc=$?
if [ "$rc" -ne 1 ] || [ "$(grep -c '^isosurf-mpi:' err.txt)" -ne 1 ] ||
    ! grep -q '^isosurf-mpi: gen:gyroid:40: rank 2: extract: .*memory limit' err.txt ||
    [ -e out.ply ] || ls -a | grep -q -- '\.mpi-'; then
    echo "FAIL: memory limit on rank 2: exit $rc (124: it hung)"
    cat err.txt
    fails=$((fails + 1))
fi

# A full disk: a 64 KiB tmpfs (root only: mount), the file does not fit.
# Open MPI reports it as a short write; every rank exits 1, nothing is left.
mkdir -p tiny
if [ "$(id -u)" -eq 0 ] && mount -t tmpfs -o size=64k tmpfs tiny 2>/dev/null; then
    trap 'umount "$TMP/tiny" 2>/dev/null' EXIT
    checks=$((checks + 1))
    mpi 3 extract gen:gyroid:40 -o tiny/out.ply -q 2>err.txt
    rc=$?
    if [ "$rc" -ne 1 ] || [ "$(grep -c '^isosurf-mpi:' err.txt)" -ne 1 ] ||
        ! grep -q '^isosurf-mpi: rank .: tiny/out.ply: write: .*disk full' err.txt ||
        [ -n "$(ls -A tiny)" ]; then
        echo "FAIL: full disk: exit $rc (124: it hung)"
        cat err.txt
        ls -la tiny
        fails=$((fails + 1))
    fi
    umount tiny
else
    echo "skip: the full-disk case needs root to mount a small tmpfs"
fi

# --json: one object from rank 0, every rank's layers, counts and memory.
checks=$((checks + 1))
if ! mpi 4 extract gen:gyroid:30 -o j.ply --json >j.json 2>/dev/null ||
    ! python3 - <<'PY'
import json
j = json.load(open("j.json"))
r = j["ranks"]
assert [x["rank"] for x in r] == [0, 1, 2, 3], r
assert r[0]["layers"][0] == 0 and r[-1]["layers"][1] == 29, r
assert all(a["layers"][1] == b["layers"][0] for a, b in zip(r, r[1:])), r
assert sum(x["vertices"] for x in r) == j["vertices"] > 0, j
assert sum(x["triangles"] for x in r) == j["triangles"] > 0, j
assert all(x["peak_bytes"] > 0 and x["seconds"] >= 0 for x in r), r
PY
then
    echo "FAIL: --json"
    cat j.json
    fails=$((fails + 1))
fi
finish
