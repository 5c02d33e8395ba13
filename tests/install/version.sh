#!/usr/bin/env bash
# tests/install/version.sh SOURCE_DIR CMAKE_VERSION CLI PYTHON PYTHONPATH -
# the version is written once, in include/isosurf.h: the header's string,
# CMake's PROJECT_VERSION, `isosurf --version`, python/setup.py and the built
# module's isosurf.__version__ all say MAJOR.MINOR.PATCH of its macros.
# PYTHON may be "" (no python3 with numpy): its two checks are skipped.
set -euo pipefail
src=$1 cmake_version=$2 cli=$3 python=${4:-} pythonpath=${5:-}
header=$src/include/isosurf.h
fail=0
part() { sed -n "s/^#define ISOSURF_VERSION_$1 \([0-9][0-9]*\)\$/\1/p" "$header"; }
want="$(part MAJOR).$(part MINOR).$(part PATCH)"
[[ $want =~ ^[0-9]+\.[0-9]+\.[0-9]+$ ]] || { echo "version: no MAJOR/MINOR/PATCH in $header" >&2; exit 1; }
check() { # NAME VALUE
    if [ "$2" != "$want" ]; then
        echo "version: $1 says '$2', include/isosurf.h says $want" >&2
        fail=1
    fi
}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
printf '#include "isosurf.h"\n#include <stdio.h>\nint main(void) { printf("%%s\\n%%s\\n", ISOSURF_VERSION_STRING, isosurf_version()); return 0; }\n' >"$tmp/v.c"
check "CMake's PROJECT_VERSION" "$cmake_version"
check "isosurf --version" "$("$cli" --version | sed -n 's/^isosurf //p')"
check "ISOSURF_VERSION_STRING" "$(cpp -P -I"$src/include" -include isosurf.h - <<<'ISOSURF_VERSION_STRING' | tr -d '" ' | tail -1)"
if [ -n "$python" ]; then
    check "python/setup.py --version" "$(cd "$src/python" && "$python" setup.py --version 2>/dev/null | tail -1)"
    check "isosurf.__version__" "$(PYTHONPATH=$pythonpath "$python" -c 'import isosurf; print(isosurf.__version__)')"
else
    echo "version: no python3 with numpy; setup.py and __version__ not checked"
fi
[ $fail = 0 ] && echo "version: $want everywhere"
exit $fail
