#!/usr/bin/env bash
# A mapped input truncated by another process while it is extracted (issue
# 34): exit 1 naming the file (not a SIGBUS death), and no output. Each
# delay truncates at another moment; a truncation before the reader has
# looked is the reader's own "data needs" error, also exit 1. At least one
# run must land inside the extraction (the SIGBUS path).
# Usage: bash test_changing_input.sh PATH_TO_ISOSURF TMPDIR
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
run field gyroid:256 -o "$T/g.nrrd" -q
expect_rc 0 "field gyroid:256"
inside=0
for delay in 0.05 0.1 0.2 0.3 0.5; do
    cp "$T/g.nrrd" "$T/t.nrrd"
    (sleep "$delay"; truncate -s 100000 "$T/t.nrrd") &
    run extract "$T/t.nrrd" -l 0 --threads 1 -o "$T/t.ply" -q
    wait
    [ "$rc" -eq 0 ] && continue # finished before the truncation: nothing to check
    expect_rc 1 "truncated after $delay s"
    grep_err "truncated after $delay s" "^isosurf: $T/t.nrrd: "
    no_file "$T/t.ply" "truncated after $delay s"
    grep -q "truncated while it was read" "$T/err" && inside=$((inside + 1))
done
if [ "$inside" -ge 1 ]; then pass; else fail "no truncation landed inside the extraction"; fi
no_temp_files "$T"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
