#!/usr/bin/env bash
# --max-memory is kept by every stage (issue 34): the field generator, the
# extraction, label surfaces, smoothing and decimation all allocate from one
# budget (the limit less the volume). Each run either succeeds or fails with
# exit 1, a message naming the stage and the limit, and no output; either
# way its peak RSS stays within the limit and a fixed overhead for the
# program itself.
# Usage: bash test_memory_limits.sh PATH_TO_ISOSURF TMPDIR
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
OVERHEAD_KB=$((40 * 1024)) # the binary, libc, libgomp's threads, stdio
python3 -c '
import sys
n = 96
rows = [bytes(1 + (i + p) % 2 for i in range(n)) for p in (0, 1)]
data = b"".join(rows[(j + k) % 2] for k in range(n) for j in range(n))
open(sys.argv[1], "wb").write(b"NRRD0004\ntype: uchar\ndimension: 3\nsizes: %d %d %d\n"
                              b"encoding: raw\n\n" % (n, n, n) + data)' "$T/checker.nrrd"
# run_peak LIMIT ARGS...: runs the tool with --max-memory LIMIT; $rc, $peak_kb.
run_peak() {
    local limit=$1
    shift
    peak_kb=$(python3 -c '
import resource, subprocess, sys
with open(sys.argv[1], "w") as out, open(sys.argv[2], "w") as err:
    rc = subprocess.run(sys.argv[3:], stdout=out, stderr=err).returncode
print(rc, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)' "$T/out" "$T/err" \
        "$BIN" "$@" --max-memory "$limit" --no-sync -q)
    rc=${peak_kb% *}
    peak_kb=${peak_kb#* }
}
limit_kb() { python3 -c 'import sys; s = sys.argv[1]; print(int(s[:-1]) * {"M": 1024, "G": 1 << 20}[s[-1]])' "$1"; }
check_stage() { # DESC LIMIT OUT ARGS...
    local what=$1 limit=$2 out=$3
    shift 3
    rm -f "$out"
    run_peak "$limit" "$@" -o "$out"
    what="$what, --max-memory $limit"
    if [ "$rc" -eq 0 ]; then
        if [ -s "$out" ]; then pass; else fail "$what: exit 0 but no output"; fi
    elif [ "$rc" -eq 1 ]; then
        grep_err "$what" "memory limit"
        no_file "$out" "$what"
    else
        fail "$what: exit $rc: $(head -c 300 "$T/err")"
    fi
    local max=$(($(limit_kb "$limit") + OVERHEAD_KB))
    sanitized && return # ASan's own memory is in the peak
    if [ "$peak_kb" -le "$max" ]; then pass; else fail "$what: peak $peak_kb KiB > $max KiB"; fi
}
for limit in 40M 80M 160M; do
    check_stage "labels (checkerboard 96^3)" "$limit" "$T/l.ply" extract "$T/checker.nrrd" --labels
done
for limit in 100M 300M 600M; do
    check_stage "gen:gyroid:256 --decimate 0.1" "$limit" "$T/d.ply" extract gen:gyroid:256 -l 0 --decimate 0.1
    check_stage "gen:gyroid:256 --smooth taubin:5" "$limit" "$T/s.ply" extract gen:gyroid:256 -l 0 --smooth taubin:5
done
# A generated field bigger than the limit is refused before it is made.
check_stage "gen:gyroid:512" 200M "$T/g.ply" extract gen:gyroid:512
grep_err "gen:gyroid:512 message" "gen:gyroid:512: dims 512 x 512 x 512 f32: the samples need 512.0 MiB, more than the memory limit of 200.0 MiB"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
