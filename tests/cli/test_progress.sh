#!/usr/bin/env bash
# The progress line (tools/isosurf/progress.c): on a terminal every stage of
# `extract ... --smooth --decimate --check` (and of process, check, field)
# shows a labelled line on stderr; none with --quiet, none with --json (whose
# stdout stays one JSON object), none when stderr is not a terminal; the
# mesh is the same bytes either way. ISOSURF_PROGRESS_DELAY=0 makes every
# stage draw at once (the default waits half a second).
# Usage: bash test_progress.sh PATH_TO_ISOSURF TMPDIR
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
PTY="python3 $(dirname "${BASH_SOURCE[0]}")/pty_run.py"
export ISOSURF_PROGRESS_DELAY=0

# tty CMD...: runs the tool on a pseudo-terminal; its output, \r as newlines, in $T/tty.
tty() { $PTY "$BIN" "$@" | tr '\r' '\n' >"$T/tty"; rc=${PIPESTATUS[0]}; }
has_line() { if grep -q -- "^isosurf: $2  " "$T/tty"; then pass; else fail "$1: no '$2' line: $(head -c 600 "$T/tty")"; fi; }
no_line() { if grep -q -- "^isosurf: $2  " "$T/tty"; then fail "$1: a '$2' line"; else pass; fi; }

ARGS=(extract gen:gyroid:128 --smooth taubin:10 --decimate 0.1 --check)
tty "${ARGS[@]}" -o "$T/tty.ply"
expect_rc 0 "extract on a tty"
for stage in generating extracting smoothing decimating checking writing; do
    has_line "extract" "$stage"
done
# The smoothing reports its fraction: a bar and an ETA. (The line is redrawn
# every 0.1 s: a long smoothing makes sure some redraws fall mid-way.)
tty extract gen:gyroid:128 --smooth taubin:150 -o "$T/long.ply"
expect_rc 0 "long smoothing on a tty"
if grep -q '^isosurf: smoothing  \[#*  *\] *[0-9]*%  [0-9.]* s, ETA [0-9.]* s' "$T/tty"; then pass
else fail "no smoothing bar with an ETA: $(grep smoothing "$T/tty" | head -3)"; fi
tty "${ARGS[@]}" -o "$T/tty.ply"
# The summary names every step with its time.
if grep -q 'extract [0-9.]*, process [0-9.]*, check [0-9.]*, write' "$T/tty"; then pass
else fail "summary lacks process/check times: $(grep -- '->' "$T/tty")"; fi
if grep -q '(smooth [0-9.]*, decimate [0-9.]*)' "$T/tty"; then pass
else fail "processed line lacks the step times: $(grep processed "$T/tty")"; fi

# --quiet: nothing on the terminal but the check line.
tty "${ARGS[@]}" -o "$T/quiet.ply" --quiet
expect_rc 0 "--quiet on a tty"
if grep -v '^ *$' "$T/tty" | grep -qv '^check:'; then fail "--quiet printed: $(head -c 300 "$T/tty")"; else pass; fi

# --json: the terminal shows one JSON object and no progress line.
tty "${ARGS[@]}" -o "$T/json.ply" --json
expect_rc 0 "--json on a tty"
for stage in generating extracting smoothing decimating checking writing; do
    no_line "--json" "$stage"
done
# (the notes, "isosurf: ..." lines on stderr, share the terminal)
if python3 -c 'import json, sys
lines = [l for l in open(sys.argv[1]).read().split("\n") if l.strip() and not l.startswith("isosurf: ")]
json.loads("\n".join(lines))' "$T/tty" 2>"$T/py"; then pass
else fail "--json on a tty is not one JSON object: $(head -c 300 "$T/py")"; fi

# Not a terminal: no progress line at all.
run "${ARGS[@]}" -o "$T/plain.ply"
expect_rc 0 "extract without a tty"
if tr '\r' '\n' <"$T/err" | grep -qE '^isosurf: (generating|extracting|smoothing|decimating|checking|writing)  '; then
    fail "progress without a terminal: $(head -c 300 "$T/err")"; else pass; fi
if grep -q $'\r' "$T/err"; then fail "carriage return without a terminal"; else pass; fi

# The mesh does not depend on the progress line.
for f in tty quiet json; do
    if cmp -s "$T/plain.ply" "$T/$f.ply"; then pass; else fail "$f.ply differs from plain.ply"; fi
done

# process, check and field have their stages too.
tty process "$T/plain.ply" --smooth laplacian:3 --check -o "$T/p.ply"
expect_rc 0 "process on a tty"
for stage in reading smoothing checking writing; do has_line "process" "$stage"; done
if grep -q "plain.ply -> .*p.ply: .*(read [0-9.]*, process [0-9.]*, check [0-9.]*, write [0-9.]*)" "$T/tty"; then pass
else fail "process summary: $(grep -- '->' "$T/tty")"; fi
tty check "$T/plain.ply" --self-intersections
expect_rc 0 "check on a tty"
for stage in reading checking self-intersections; do has_line "check" "$stage"; done
tty field gyroid:64 -o "$T/f.nrrd"
expect_rc 0 "field on a tty"
for stage in generating writing; do has_line "field" "$stage"; done

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
