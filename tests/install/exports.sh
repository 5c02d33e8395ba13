#!/usr/bin/env bash
# tests/install/exports.sh LIBISOSURF_SO HEADER - every symbol the shared
# library exports (nm -D --defined-only) is a function declared in the
# public header, and every function the header declares is exported.
set -euo pipefail
lib=$1 header=$2
# The header's declarations each start a line: "type name(" or "type *name(".
declared=$(grep -oE '^[A-Za-z_].*[ *]isosurf_[a-z0-9_]+\(' "$header" |
           grep -oE 'isosurf_[a-z0-9_]+\($' | tr -d '(' | sort -u)
# The version node the linker adds for a version script is not a symbol.
exported=$(nm -D --defined-only "$lib" | awk 'NF == 3 && $2 != "A" { print $3 }' |
           sed 's/@.*//' | sort -u)
[ -n "$exported" ] || { echo "exports: nm -D found nothing in $lib" >&2; exit 1; }
fail=0
extra=$(comm -23 <(echo "$exported") <(echo "$declared"))
if [ -n "$extra" ]; then
    echo "exports: $lib exports $(wc -l <<<"$extra") symbols not declared in $header:" >&2
    echo "$extra" >&2
    fail=1
fi
missing=$(comm -13 <(echo "$exported") <(echo "$declared"))
if [ -n "$missing" ]; then
    echo "exports: $(wc -l <<<"$missing") functions of $header are not exported by $lib:" >&2
    echo "$missing" >&2
    fail=1
fi
[ $fail = 0 ] && echo "exports: $(wc -l <<<"$exported") symbols, each declared in $(basename "$header")"
exit $fail
