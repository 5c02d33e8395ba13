#!/usr/bin/env bash
# bench/callgrind_extract.sh ISOSURF... - instructions executed inside
# isosurf_extract (callgrind, one thread) for each method on a gyroid and
# the ch2 MRI, one column per binary given: for changes too small to time on
# a noisy machine. Needs valgrind.
set -euo pipefail
CH2=$(dpkg -L mricron-data 2>/dev/null | grep '/ch2\.nii\.gz$' | head -n 1 || true)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
inputs=("gen:gyroid:96")
[ -n "$CH2" ] && inputs+=("$CH2")
printf '| input | method |'; for b in "$@"; do printf ' %s |' "$b"; done; echo
printf '|---|---|'; for _ in "$@"; do printf -- '---:|'; done; echo
for in in "${inputs[@]}"; do
    for m in mc mc33 mt sn dc mdc; do
        printf '| %s | %s |' "$(basename "$in")" "$m"
        for b in "$@"; do
            valgrind --tool=callgrind --toggle-collect=isosurf_extract \
                --callgrind-out-file="$tmp/cg.out" "$b" extract "$in" -m "$m" --threads 1 \
                --no-normals -o "$tmp/out.ply" --quiet 2>"$tmp/log" >/dev/null
            ir=$(sed -n 's/^==[0-9]*== Collected : //p' "$tmp/log")
            printf ' %s |' "$ir"
        done
        echo
    done
done
