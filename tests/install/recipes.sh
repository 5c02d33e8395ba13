#!/usr/bin/env bash
# tests/install/recipes.sh SOURCE_DIR ISOSURF PYTHON PYTHONPATH WORK - runs
# docs/recipes.md: its ```sh blocks in order as one bash script (-e, -u,
# pipefail), each ```python block saved first under the name on the line
# "`name.py`:" above it, with `isosurf` and `python3` (PYTHON, the module on
# PYTHONPATH) first on the PATH; then checks the meshes the recipes promise.
# Skipped (77) where mricron-data's ch2 or PYTHON's nibabel, scikit-image or
# VTK is missing (scripts/setup-deps installs them).
set -euo pipefail
src=$1 cli=$(realpath "$2") python=$3 pythonpath=$4 work=$5
fail() { echo "recipes: $*" >&2; exit 1; }
[ -f /usr/share/mricron/templates/ch2.nii.gz ] ||
    { echo "recipes: skipped: no /usr/share/mricron/templates/ch2.nii.gz (mricron-data)"; exit 77; }
PYTHONPATH=$pythonpath "$python" -c 'import nibabel, skimage, vtk, isosurf' 2>/dev/null ||
    { echo "recipes: skipped: $python lacks nibabel, skimage, vtk or isosurf"; exit 77; }
rm -rf "$work"
mkdir -p "$work/bin" "$work/run"
ln -s "$cli" "$work/bin/isosurf"
ln -s "$(command -v "$python")" "$work/bin/python3"

awk -v dir="$work/run" '
    /^`[A-Za-z0-9_]+\.py`:$/ { name = substr($0, 2, length($0) - 3); next }
    /^```sh$/ { out = dir "/recipes.sh"; next }
    /^```python$/ {
        if (name == "") { print "a ```python block without a `name.py`: line" > "/dev/stderr"; exit 1 }
        out = dir "/" name; name = ""; printf "" > out; next
    }
    /^```/ { if (out != "") close(out); out = ""; next }
    out != "" { print >> out }' "$src/docs/recipes.md"
[ -s "$work/run/recipes.sh" ] || fail "docs/recipes.md has no sh block"

cd "$work/run"
PATH=$work/bin:/usr/bin:/bin PYTHONPATH=$pythonpath bash -euo pipefail recipes.sh >recipes.log 2>&1 ||
    { tail -n 30 recipes.log >&2; fail "a command of docs/recipes.md failed (above)"; }

closed() { # MESH: closed, manifold and oriented
    local json
    json=$("$cli" check "$1" --json) || fail "isosurf check $1 failed"
    for field in '"closed": true' '"nonmanifold_edges": 0' '"oriented": true'; do
        [[ $json == *"$field"* ]] || fail "$1 is not $field: $json"
    done
}
closed head.stl
closed ct-m300.stl
closed ct-700.stl
closed bone.stl
closed brain_paraview.stl
[ -f head.png ] && [ -f brain_small.ply ] && [ -f brain.ply ] || fail "a recipe's output is missing"
grep -q '"components": 1,' <("$cli" check bone.stl --json) || fail "bone.stl is not one component"
echo "recipes: every command of docs/recipes.md runs; the meshes are closed and manifold"
