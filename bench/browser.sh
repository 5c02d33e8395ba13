#!/usr/bin/env bash
# browser.sh - the page of `isosurf view VOLUME` (WebAssembly, one thread)
# against the native one-thread extraction, in the same run (bench/browser.js;
# needs tests/browser's playwright-core and Debian's chromium, as the tests).
#   bash bench/browser.sh [BUILD_DIR]   (RUNS, default 9)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
ch2=/usr/share/mricron/templates/ch2.nii.gz
cases=("gen:gyroid:128,0.3,0.2" "gen:sphere:256,0.5,0.45")
[ -f "$ch2" ] && cases+=("$ch2,49.6,60")
# vtk.js's vtkImageMarchingCubes beside them where `npm ci` in bench/vtkjs has
# run (@kitware/vtk.js and esbuild from the npm registry; not a test need).
if [ -d "$here/vtkjs/node_modules/@kitware/vtk.js" ]; then
  (cd "$here/vtkjs" && npx esbuild entry.js --bundle --format=iife --outfile=vtk_mc.js \
     --log-level=warning)
fi
node "$here/browser.js" "$build/isosurf" "${TMPDIR:-/tmp}/isosurf-bench-browser" "${RUNS:-9}" \
  "${cases[@]}"
