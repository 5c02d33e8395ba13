# python.sh - sourced by the tests/unstructured/test_*.sh that make their
# meshes with gmsh and meshio, after ../cli/lib.sh: sets PY to a python3
# with gmsh, meshio and numpy (or ends the script with a SKIP message where
# none has them; scripts/setup-deps installs them) and HAVE_VTK to 1 when
# it also has vtk. Not a test itself.
PY=
for p in python3 /usr/bin/python3; do
    if "$p" -c 'import gmsh, meshio, numpy' 2>/dev/null; then PY=$p; break; fi
done
if [ -z "$PY" ]; then
    echo "SKIP: no python3 with gmsh, meshio and numpy (scripts/setup-deps installs them)"
    exit 0
fi
HAVE_VTK=0
"$PY" -c 'import vtk' 2>/dev/null && HAVE_VTK=1
