#!/usr/bin/env bash
# test_cgal_self_intersections.sh ISOSURF CGAL_COUNTER TMPDIR - for every
# mesh, `isosurf check --self-intersections` must count exactly the pairs
# CGAL's Polygon_mesh_processing::self_intersections reports
# (cgal_self_intersections.cpp): meshes made to intersect (make_meshes.py:
# interpenetrating spheres, a folded strip, a crumpled grid with exact
# coplanarities and degenerate triangles), and the mc, mc33 and mt meshes of
# noise fields and of the ch2 MRI (a block of it, at a level between the
# integers and at an integer one, where samples tie). The extracted meshes
# must have none.
set -u
BIN=$1
CGAL=$2
T=$3
HERE=$(dirname "${BASH_SOURCE[0]}")
rm -rf "$T" && mkdir -p "$T" || exit 1
failed=0
passed=0
python3 "$HERE/make_meshes.py" "$T" || exit 1
for seed in 1 2 3; do
    for m in mc mc33 mt; do
        "$BIN" extract gen:noise:24 --seed $seed -m $m -o "$T/noise$seed-$m.ply" --quiet --no-normals ||
            exit 1
    done
done
CH2=/usr/share/mricron/templates/ch2.nii.gz
if [ -f "$CH2" ]; then
    for level in 80.5 80; do
        for m in mc mc33; do
            "$BIN" extract "$CH2" -l $level -m $m --roi 30:150,40:180,60:78 \
                -o "$T/ch2-$m-$level.ply" --quiet --no-normals || exit 1
        done
    done
    "$BIN" extract "$CH2" -l 80 -m mt --roi 30:150,40:180,60:70 -o "$T/ch2-mt-80.ply" \
        --quiet --no-normals || exit 1
else
    echo "note: $CH2 missing (mricron-data): the MRI meshes are not compared"
fi
for f in "$T"/*.ply; do
    name=$(basename "$f")
    ours=$("$BIN" check "$f" --self-intersections --json |
        python3 -c 'import json, sys; print(json.load(sys.stdin)["self_intersections"])')
    theirs=$("$CGAL" "$f" | sed -n 's/^pairs //p')
    echo "$name: isosurf $ours, CGAL $theirs"
    if [ -n "$ours" ] && [ "$ours" = "$theirs" ]; then
        passed=$((passed + 1))
    else
        echo "FAIL: $name: isosurf counts '$ours' pairs, CGAL '$theirs'" >&2
        failed=$((failed + 1))
    fi
done
# The meshes made to intersect must intersect (a count of 0 == 0 proves little).
for name in two_spheres folded_strip crumpled; do
    n=$("$CGAL" "$T/$name.ply" | sed -n 's/^pairs //p')
    if [ "${n:-0}" -gt 0 ]; then passed=$((passed + 1)); else
        echo "FAIL: $name.ply has no intersecting pair" >&2
        failed=$((failed + 1))
    fi
done
# The extracted meshes must not cross themselves (issue 28: mc's table,
# mc33's checked tubes, mt's tetrahedra), as CGAL counts it.
for f in "$T"/noise*.ply "$T"/ch2-*.ply; do
    [ -f "$f" ] || continue
    n=$("$CGAL" "$f" | sed -n 's/^pairs //p')
    if [ "$n" = 0 ]; then passed=$((passed + 1)); else
        echo "FAIL: $(basename "$f"): CGAL counts '$n' intersecting pairs" >&2
        failed=$((failed + 1))
    fi
done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
