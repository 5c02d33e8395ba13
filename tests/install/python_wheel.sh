#!/usr/bin/env bash
# tests/install/python_wheel.sh PYTHON SOURCE_DIR WORK ISOSURF - `pip wheel
# ./python` offline (--no-build-isolation --no-index: Debian's setuptools,
# wheel and numpy) gives one wheel; it installs into a fresh venv made with
# --system-site-packages (numpy from Debian), whose Python then passes the
# Python tests (python/tests, run from another folder so that only the
# installed package can be imported) and runs examples/quickstart.py.
# Skipped (77) with a message where the venv module or pip is missing.
set -euo pipefail
python=$1 src=$2 work=$3 cli=$4
fail() { echo "python_wheel: $*" >&2; exit 1; }
"$python" -c 'import venv, ensurepip' 2>/dev/null && "$python" -m pip --version >/dev/null 2>&1 ||
    { echo "python_wheel: skipped: $python has no venv/ensurepip or pip (Debian: python3-venv python3-pip)"; exit 77; }
rm -rf "$work"
mkdir -p "$work/tree" "$work/run"
# A copy, so that setuptools' build folders stay out of the checkout.
cp -r "$src/include" "$src/src" "$src/python" "$work/tree/"
rm -rf "$work/tree/python/build" "$work/tree/python/"*.egg-info

# The wheel (python/setup.py compiles the library sources on every core).
"$python" -m pip wheel --no-build-isolation --no-index --no-deps --quiet \
    --disable-pip-version-check -w "$work/dist" "$work/tree/python" >"$work/wheel.log" 2>&1 ||
    { tail -n 40 "$work/wheel.log" >&2; fail "pip wheel ./python failed"; }
wheels=("$work"/dist/isosurf-*.whl)
[ ${#wheels[@]} -eq 1 ] && [ -f "${wheels[0]}" ] || fail "expected one wheel in $work/dist: ${wheels[*]}"
version=$("$cli" --version); version=${version#isosurf }
[[ $(basename "${wheels[0]}") == isosurf-"$version"-* ]] ||
    fail "the wheel $(basename "${wheels[0]}") is not version $version"

"$python" -m venv --system-site-packages "$work/venv"
venv=$work/venv/bin/python
"$venv" -m pip install --no-index --no-deps --quiet --disable-pip-version-check "${wheels[0]}" ||
    fail "pip install of the wheel failed"

# From another folder, with nothing of the build tree on the paths.
cp -r "$src/python/tests" "$work/run/tests"
cd "$work/run"
where=$(env -u PYTHONPATH "$venv" -c 'import isosurf; print(isosurf.__file__, isosurf.__version__)')
[[ $where == "$work/venv/"*" $version" ]] || fail "imported $where, not the venv's isosurf $version"
env -u PYTHONPATH ISOSURF_BUILD_DIR="$(dirname "$cli")" "$venv" -m pytest -q -p no:cacheprovider \
    tests >"$work/pytest.log" 2>&1 || { tail -n 40 "$work/pytest.log" >&2; fail "the Python tests fail"; }
tail -n 1 "$work/pytest.log"

# The README's Python example.
env -u PYTHONPATH "$venv" -c 'import sys; sys.path.insert(0, "tests"); import numpy, helpers
numpy.save("sphere.npy", helpers.sphere(48))'
env -u PYTHONPATH "$venv" "$src/examples/quickstart.py" sphere.npy 0 sphere.ply >quickstart.log ||
    { cat quickstart.log >&2; fail "examples/quickstart.py failed"; }
env -u PYTHONPATH "$venv" - <<'PY' || fail "examples/quickstart.py wrote a wrong sphere.ply"
import isosurf
r = isosurf.load_mesh("sphere.ply").check()
assert r["closed"] and r["genus"] == 0, r
PY
echo "python_wheel: $(basename "${wheels[0]}") installs into a venv and passes the tests there"
