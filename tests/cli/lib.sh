# lib.sh - the preamble every tests/cli/test_*.sh sources: arguments, a
# fresh scratch folder, pass/fail counters and the checks they share. Not a
# test itself (tests/CMakeLists.txt runs only test_*.sh).
# Usage, from a test script run as `bash test_X.sh PATH_TO_ISOSURF TMPDIR`:
#   . "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
#   ... checks ...
#   echo "$passed passed, $failed failed"
#   [ "$failed" -eq 0 ]
set -u
BIN=$1
T=$2
rm -rf "$T" && mkdir -p "$T" || exit 1
passed=0
failed=0
fail() { echo "FAIL: $*" >&2; failed=$((failed + 1)); }
pass() { passed=$((passed + 1)); }
# run ARGS...: runs the tool, stdout in $T/out, stderr in $T/err, status in $rc.
run() { "$BIN" "$@" >"$T/out" 2>"$T/err"; rc=$?; }
expect_rc() { if [ "$rc" -eq "$1" ]; then pass; else fail "$2: exit $rc, want $1: $(head -c 400 "$T/err")"; fi; }
# jcheck DESC EXPR: EXPR (Python, d = the JSON object on stdout) must hold.
jcheck() {
    if python3 -c 'import json, math, sys
d = json.load(open(sys.argv[1]))
assert isinstance(d, dict), "not an object"
sys.exit(0 if eval(sys.argv[2]) else 1)' "$T/out" "$2" 2>"$T/py"; then pass
    else fail "$1: $2 ($(head -c 300 "$T/py"); json: $(head -c 300 "$T/out"))"; fi
}
# grep_err DESC PATTERN: stderr of the last run must match PATTERN.
grep_err() { if grep -q -- "$2" "$T/err"; then pass; else fail "$1: stderr lacks '$2': $(head -c 300 "$T/err")"; fi; }
# sanitized: the tool is an AddressSanitizer build (its shadow memory and
# quarantine are not the program's own, so memory measurements do not apply).
sanitized() { ldd "$BIN" 2>/dev/null | grep -q libasan; }
# no_file PATH DESC: PATH must not exist.
no_file() { if [ -e "$1" ]; then fail "$2: $1 exists"; else pass; fi; }
# no_temp_files DIR: no temporary output file is left in DIR.
no_temp_files() {
    if ls -A "$1" | grep -q '\.tmp'; then fail "temporary files left in $1: $(ls -A "$1")"; else pass; fi
}
