#!/usr/bin/env bash
# A VTK XML file of millions of tags (issue 34: each tag was read with a
# 64 KiB read of its own, and 32 M tags took minutes). Four million comments
# before the PointData must read as the plain file does, the same mesh, well
# inside the generous `timeout` (a hang guard, not a speed goal: the time
# goal sits in the tag scanner's window, src/io/common/xml_tags.c).
# Usage: bash test_many_tags.sh PATH_TO_ISOSURF TMPDIR
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
SRC="$(dirname "${BASH_SOURCE[0]}")/../bad_input/sphere.vti"
/usr/bin/python3 - "$SRC" "$T/tags.vti" <<'PY'
import sys
s = open(sys.argv[1], "rb").read()
i = s.index(b"<PointData>")
open(sys.argv[2], "wb").write(s[:i] + b"<!---->" * 4000000 + s[i:])
PY
run extract "$SRC" -l 0 -o "$T/plain.ply" -q
expect_rc 0 "plain sphere.vti"
timeout 60 "$BIN" extract "$T/tags.vti" -l 0 -o "$T/tags.ply" -q >"$T/out" 2>"$T/err"
rc=$?
expect_rc 0 "4 M tags"
if cmp -s "$T/plain.ply" "$T/tags.ply"; then pass; else fail "4 M tags: another mesh"; fi
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
