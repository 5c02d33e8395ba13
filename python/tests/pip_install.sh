#!/usr/bin/env bash
# ctest "python_pip_install": `pip install ./python --no-build-isolation`
# works offline against Debian's numpy and setuptools. Debian's python3 is
# externally managed (PEP 668), so the install goes into a venv that sees the
# system packages. The sources are copied first so that the in-tree build of
# setuptools leaves the checkout clean.
# Usage: pip_install.sh PYTHON SOURCE_DIR WORK_DIR
set -euo pipefail
python=$1 src=$2 work=$3
rm -rf "$work"
mkdir -p "$work/tree"
cp -r "$src/include" "$src/src" "$src/python" "$work/tree/"
rm -rf "$work/tree/python/build" "$work/tree/python/"*.egg-info
"$python" -m venv --system-site-packages "$work/venv"
"$work/venv/bin/python" -m pip install --no-build-isolation --no-index --quiet \
  --disable-pip-version-check "$work/tree/python"
cd "$work"  # not the checkout: import the installed package
"$work/venv/bin/python" - <<'PY'
import numpy as np
import isosurf
assert "/venv/" in isosurf.__file__, isosurf.__file__
z, y, x = np.mgrid[-1:1:32j, -1:1:32j, -1:1:32j]
m = isosurf.extract((0.75 - np.sqrt(x * x + y * y + z * z)).astype(np.float32), 0.0)
r = m.check()
assert r["closed"] and r["genus"] == 0, r
d = m.smooth().decimate(0.5)  # the mesh-processing sources are built in too
assert d.check()["closed"] and abs(len(d.faces) - len(m.faces) / 2) <= 2, len(d.faces)
print("pip-installed isosurf", isosurf.__version__, "from", isosurf.__file__, ":", len(m.faces), "faces")
PY
