#!/usr/bin/env bash
# bench/end_to_end.sh - issue 4's end-to-end target: `isosurf extract` on a
# 512^3 file (read, extract, write the PLY, durably) against the extraction
# alone (`isosurf bench`'s first extraction: a fresh process, like the CLI's),
# and with --no-sync (the same file, not waited for on the disk).
# Alternates the two BENCH_REPEAT times and prints the medians, the CLI's own
# phase times (--json) and the ratio. The output file is removed before each
# run, so no run pays for deleting the previous one (a user who overwrites an
# output pays that too: printed apart as "overwrite").
# Environment: BENCH_BUILD (build/bench), BENCH_REPEAT (7), BENCH_THREADS (2),
# BENCH_N (512), BENCH_METHOD (mc), BENCH_OUT (/tmp/isosurf-bench/end_to_end.md; UPDATE=1: bench/end_to_end.md),
# BENCH_BASELINE (another isosurf binary, say an older commit's: its
# `extract` to a new file joins the rotation as a row of its own).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${BENCH_BUILD:-$ROOT/build/bench}
REPEAT=${BENCH_REPEAT:-7}
THREADS=${BENCH_THREADS:-2}
N=${BENCH_N:-512}
METHOD=${BENCH_METHOD:-mc}
. "$ROOT/bench/bench_out.sh" # UPDATE=1: bench/end_to_end.md, else /tmp/isosurf-bench
OUT=${BENCH_OUT:-$(bench_out end_to_end)}
DATA=$BUILD/data
cmake -S "$ROOT/bench" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$BUILD" -j "$(nproc)" >/dev/null
ISOSURF=$BUILD/isosurf/isosurf
mkdir -p "$DATA"
VOL=$DATA/gyroid$N.raw
[ -s "$VOL" ] || "$BUILD/bench_volume" field gyroid "$N" f32 "$VOL" >/dev/null
MESH=$DATA/end_to_end.ply
ARGS=("$VOL" --dims "$N,$N,$N" --type f32 -l 0 -m "$METHOD" --threads "$THREADS" --no-normals)
# The input in the page cache as a read from disk leaves it: dropped, then
# read back, so readahead caches it in large folios that a mapping can take
# whole (volume_map.c). The file as bench_volume leaves it (written through
# stdio, 4 KiB a call) is cached in small folios and mapped 4 KiB at a
# time, which costs this VM ~0.15 s more of page faults in the extraction.
python3 -c 'import os, sys
fd = os.open(sys.argv[1], os.O_RDONLY)
os.fsync(fd)
os.posix_fadvise(fd, 0, 0, os.POSIX_FADV_DONTNEED)' "$VOL"
cat "$VOL" >/dev/null

JSONL=$DATA/end_to_end.jsonl
: >"$JSONL"
for ((r = 0; r < REPEAT; r++)); do
    "$ISOSURF" bench "${ARGS[@]}" --runs 1 --json |
        python3 -c 'import json,sys; d=json.load(sys.stdin); print(json.dumps({"kind":"bench","first":d["first"]}))' >>"$JSONL"
    rm -f "$MESH"
    "$ISOSURF" extract "${ARGS[@]}" -o "$MESH" --json |
        python3 -c 'import json,sys; d=json.load(sys.stdin); s=d["seconds"]; s["kind"]="extract"; print(json.dumps(s))' >>"$JSONL"
    "$ISOSURF" extract "${ARGS[@]}" -o "$MESH" --json |
        python3 -c 'import json,sys; d=json.load(sys.stdin); s=d["seconds"]; s["kind"]="overwrite"; print(json.dumps(s))' >>"$JSONL"
    rm -f "$MESH"
    "$ISOSURF" extract "${ARGS[@]}" -o "$MESH" --no-sync --json |
        python3 -c 'import json,sys; d=json.load(sys.stdin); s=d["seconds"]; s["kind"]="no_sync"; print(json.dumps(s))' >>"$JSONL"
    if [ -n "${BENCH_BASELINE:-}" ]; then
        rm -f "$MESH"
        "$BENCH_BASELINE" extract "${ARGS[@]}" -o "$MESH" --json |
            python3 -c 'import json,sys; d=json.load(sys.stdin); s=d["seconds"]; s["kind"]="baseline"; print(json.dumps(s))' >>"$JSONL"
    fi
done
rm -f "$MESH"
python3 - "$JSONL" "$OUT" "$N" "$METHOD" "$THREADS" "$REPEAT" "$(git -C "$ROOT" rev-parse --short HEAD)" <<'PY'
import json, statistics, sys, datetime
rows = [json.loads(l) for l in open(sys.argv[1])]
n, method, threads, repeat, commit = sys.argv[3:8]
med = lambda kind, key: statistics.median(r[key] for r in rows if r["kind"] == kind)
first = med("bench", "first")
lines = [
    "# End to end: `isosurf extract` against the extraction alone",
    "",
    f"bench/end_to_end.sh at {commit}, {datetime.date.today()}, gyroid {n}^3 f32, {method}, "
    f"{threads} threads, no normals, binary PLY; medians of {repeat} alternating runs (seconds).",
    "",
    "| run | load | extract | write | total | total / extraction alone |",
    "|---|---|---|---|---|---|",
    f"| extraction alone (`isosurf bench`, first) | | {first:.3f} | | | 1.00 |",
]
kinds = [("extract", "`isosurf extract` to a new file"), ("overwrite", "`isosurf extract` over an existing file"),
         ("no_sync", "`isosurf extract --no-sync` to a new file")]
if any(r["kind"] == "baseline" for r in rows):
    kinds.append(("baseline", "baseline (`BENCH_BASELINE`) to a new file"))
for kind, label in kinds:
    t = med(kind, "total")
    lines.append(f"| {label} | {med(kind, 'load'):.3f} | {med(kind, 'extract'):.3f} | "
                 f"{med(kind, 'write'):.3f} | {t:.3f} | {t / first:.2f} |")
text = "\n".join(lines) + "\n"
open(sys.argv[2], "w").write(text)
print(text, end="")
PY
