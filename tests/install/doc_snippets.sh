#!/usr/bin/env bash
# tests/install/doc_snippets.sh SOURCE_DIR - the C snippets of README.md and
# docs/library.md, and the Python snippets of README.md and docs/python.md,
# are each a verbatim run of whole lines of one of the examples (examples/*.c,
# examples/*.py), which the install test builds and runs; so the code a new
# user copies is code that compiles and gives the result the docs claim.
set -euo pipefail
src=$1
fail() { echo "doc_snippets: $*" >&2; exit 1; }
checked=0
check() { # DOC LANG EXT
    local doc=$src/$1 lang=$2 ext=$3 dir block n=0
    dir=$(mktemp -d)
    awk -v lang="$lang" -v dir="$dir" '
        $0 == "```" lang { n++; out = dir "/" n; printf "" >out; next }
        out != "" && /^```/ { close(out); out = ""; next }
        out != "" { print >>out }' "$doc"
    for block in "$dir"/*; do
        [ -e "$block" ] || continue
        n=$((n + 1))
        local text found=""
        text=$(<"$block")
        for example in "$src"/examples/*."$ext"; do
            # Whole lines: the run starts a line and ends one.
            [[ $'\n'$(<"$example")$'\n' == *$'\n'"$text"$'\n'* ]] && found=$example && break
        done
        [ -n "$found" ] || {
            cat "$block" >&2
            fail "$1: this \`\`\`$lang block ($n) is not a verbatim excerpt of examples/*.$ext"
        }
        checked=$((checked + 1))
    done
    rm -rf "$dir"
    [ "$n" -gt 0 ] || fail "$1 has no \`\`\`$lang block"
}
check README.md c c
check docs/library.md c c
check README.md python py
check docs/python.md python py
echo "doc_snippets: $checked snippets are excerpts of examples/"
