#!/usr/bin/env bash
# A run that exits non-zero leaves no new file and changes no existing one
# (issue 34): every output is written under a pending name and renamed into
# place only when the whole command succeeded (tools/isosurf/outputs.c), and
# an output folder that does not exist fails before any work.
# Usage: bash test_outputs_all_or_nothing.sh PATH_TO_ISOSURF TMPDIR
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
case "$BIN" in /*) ;; *) BIN=$PWD/$BIN ;; esac
cd "$T" || exit 1
unchanged() { # FILE DESC: FILE still holds "old"
    if [ "$(cat "$1" 2>/dev/null)" = old ]; then pass; else fail "$2: $1 was changed or removed"; fi
}
no_temp() { if ls -A | grep -q '\.tmp'; then fail "$1: temporary files left: $(ls -A)"; else pass; fi; }

# -l L1,L2: the second level is over the memory limit, the first is not.
echo old >lv-m1.4.ply
run extract gen:gyroid:64 -l -1.4,0 -o lv.ply --max-memory 3M
expect_rc 1 "-l with a failing second level"
grep_err "-l with a failing second level" "more than the memory limit"
unchanged lv-m1.4.ply "-l with a failing second level"
no_file lv-0.ply "-l with a failing second level"
no_temp "-l with a failing second level"
run extract gen:gyroid:32 -l -1.4,0 -o lv.ply -q
expect_rc 0 "-l L1,L2"
if [ "$(head -c 3 lv-m1.4.ply)" = ply ] && [ -s lv-0.ply ]; then pass
else fail "-l L1,L2: the files are not both there"; fi
no_temp "-l L1,L2"

# --preview or --view-html into a missing folder: nothing runs, -o untouched.
echo old >keep.ply
for opt in --preview --view-html; do
    ext=png; [ "$opt" = --view-html ] && ext=html
    run extract gen:sphere:32 -o keep.ply "$opt" "missing/p.$ext"
    expect_rc 1 "$opt into a missing folder"
    grep_err "$opt into a missing folder" "^isosurf: missing/p.$ext: cannot create: No such file or directory"
    unchanged keep.ply "$opt into a missing folder"
done

# --split-labels where one label's file cannot be written (a folder has its
# name): no label file appears, and the message names that file.
python3 - <<'PY'
import struct
n = 12
v = bytearray(n * n * n)
for k in range(n):
    for j in range(n):
        for i in range(n):
            if 2 <= i < 10 and 2 <= j < 10 and 2 <= k < 10:
                v[i + n * (j + n * k)] = 1 + (i >= 6) + 2 * (k >= 6)
open('labels.nrrd', 'wb').write(b'NRRD0004\ntype: uchar\ndimension: 3\nsizes: 12 12 12\n'
                                b'encoding: raw\n\n' + bytes(v))
PY
mkdir -p split-3.ply
run extract labels.nrrd --labels --split-labels -o split.ply
expect_rc 1 "--split-labels with an unwritable label"
grep_err "--split-labels message" "split-3.ply"
if grep -q '\.tmp' "$T/err"; then fail "--split-labels: the message names the pending file: $(cat "$T/err")"; else pass; fi
for l in 1 2 4; do no_file "split-$l.ply" "--split-labels with an unwritable label"; done
no_temp "--split-labels with an unwritable label"
rmdir split-3.ply
run extract labels.nrrd --labels --split-labels -o split.ply -q
expect_rc 0 "--split-labels"
for l in 1 2 3 4; do if [ -s "split-$l.ply" ]; then pass; else fail "--split-labels: split-$l.ply missing"; fi; done
no_temp "--split-labels"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
