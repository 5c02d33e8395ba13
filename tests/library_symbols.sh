#!/usr/bin/env bash
# tests/library_symbols.sh LIBRARY INCLUDE_DIR - every global symbol the
# library defines is either declared in the public headers or carries the
# private prefix isosurf__, so that the library's names cannot collide with
# a user's (libdeflate's rule). Lists the offenders and exits 1 otherwise.
set -euo pipefail
lib=$1 include=$2
declared=$(cat "$include"/*.h | grep -oE '\b[A-Za-z_][A-Za-z0-9_]*\b' | sort -u)
# Names starting with __ are the compiler's (sanitizer instrumentation).
defined=$(nm -g --defined-only "$lib" | awk 'NF == 3 && $3 !~ /^__/ { print $3 }' | sort -u)
[ -n "$defined" ] || { echo "library_symbols: nm found no symbols in $lib" >&2; exit 1; }
bad=$(comm -23 <(grep -v '^isosurf__' <<<"$defined") <(echo "$declared"))
if [ -n "$bad" ]; then
    echo "library_symbols: $(wc -l <<<"$bad") global symbols of $lib are neither declared in $include nor named isosurf__*:" >&2
    echo "$bad" >&2
    exit 1
fi
echo "library_symbols: $(wc -l <<<"$defined") global symbols, each public or isosurf__"
