# test_attribute_volume.sh - `isosurf extract --attribute-volume FILE[:NAME]`
# on a volume (docs/unstructured.md, "Attributes on the surface"): a second
# volume of the same grid sampled at the vertices and written as a PLY
# vertex property:
#   - a linear field is reproduced at every vertex to float rounding, for
#     mc33 (vertices inside cells too), mc, mt, sn, with --cap and with
#     --spacing (which applies to both volumes);
#   - NAME defaults to FILE's stem; a volume of another grid exits 1
#     naming both grids, before any output exists.
# Needs python3 with numpy (skipped without).
. "$(dirname "${BASH_SOURCE[0]}")/../cli/lib.sh"

PY=
for p in python3 /usr/bin/python3; do
    if "$p" -c 'import numpy' 2>/dev/null; then PY=$p; break; fi
done
if [ -z "$PY" ]; then echo "SKIP: no python3 with numpy"; exit 0; fi

"$PY" - "$T" <<'PY' || { echo "FAIL: making the volumes"; exit 1; }
import sys, numpy as np
T = sys.argv[1]
n = 20
k, j, i = np.meshgrid(np.arange(n), np.arange(n), np.arange(n), indexing="ij")  # [z, y, x]
rng = np.random.default_rng(3)
f = 7.0 - np.sqrt((i - 9.3) ** 2 + (j - 9.6) ** 2 + (k - 10.1) ** 2) + 0.8 * rng.random((n, n, n))
np.save(f"{T}/f.npy", f.astype(np.float32))
np.save(f"{T}/g.npy", (2 * i - 3 * j + 0.5 * k + 1).astype(np.float64))
np.save(f"{T}/small.npy", np.zeros((n - 1, n, n)))
PY

# check PLY SPACING NAME: the binary PLY's NAME property is lin(position / SPACING)
check() {
    "$PY" - "$T/$1" "$2" "$3" <<'PY' 2>"$T/py" && pass || fail "$1: $(tail -c 400 "$T/py")"
import sys, numpy as np
path, h, name = sys.argv[1], float(sys.argv[2]), sys.argv[3]
b = open(path, "rb").read()
end = b.index(b"end_header\n") + len(b"end_header\n")
head = b[:end].decode().split("\n")
nv = int([l for l in head if l.startswith("element vertex")][0].split()[2])
props = [l.split()[2] for l in head if l.startswith("property float")]
assert name in props, f"no property {name}: {props}"
rec = np.frombuffer(b, np.float32, nv * len(props), end).reshape(nv, len(props))
p = rec[:, :3].astype(np.float64) / h
got = rec[:, props.index(name)].astype(np.float64)
want = 2 * p[:, 0] - 3 * p[:, 1] + 0.5 * p[:, 2] + 1
scale = (2 * abs(p[:, 0]) + 3 * abs(p[:, 1]) + 0.5 * abs(p[:, 2]) + 1) * np.finfo(np.float32).eps
e = (np.abs(got - want) / scale).max()
assert e <= 8, f"{name} off the linear field by {e} float epsilons"
assert nv > 500, nv
PY
}
for m in mc33 mc mt sn; do
    run extract "$T/f.npy" -l 0.5 -m $m --attribute-volume "$T/g.npy:lin" -o "$T/$m.ply"
    expect_rc 0 "-m $m --attribute-volume"
    check $m.ply 1 lin
done
run extract "$T/f.npy" -l 0.5 --cap --attribute-volume "$T/g.npy" -o "$T/cap.ply"
expect_rc 0 "--cap, default name"
check cap.ply 1 g
run extract "$T/f.npy" -l 0.5 --spacing 2,2,2 --attribute-volume "$T/g.npy:lin" -o "$T/sp.ply" --threads 1
expect_rc 0 "--spacing"
check sp.ply 2 lin
run extract "$T/f.npy" -l 0.5 --spacing 2,2,2 --attribute-volume "$T/g.npy:lin" -o "$T/sp3.ply" --threads 3
if cmp -s "$T/sp.ply" "$T/sp3.ply"; then pass; else fail "--attribute-volume: 1 and 3 threads differ"; fi
run extract "$T/f.npy" -l 0.5 -o "$T/plain.ply"
expect_rc 0 "without --attribute-volume"
run extract "$T/f.npy" -l 0.5 --attribute-volume "$T/small.npy" -o "$T/bad.ply"
expect_rc 1 "another grid"
want="isosurf: $T/small.npy: --attribute-volume: attribute 'small': the volume is 20 x 20 x 19 samples, the extracted grid 20 x 20 x 20"
if [ "$(cat "$T/err")" = "$want" ]; then pass; else fail "another grid: got '$(cat "$T/err")', want '$want'"; fi
no_file "$T/bad.ply" "another grid"
run extract "$T/f.npy" -l 0.5 --attribute-volume "$T/g.npy" -o "$T/s.stl"
expect_rc 0 ".stl"
grep_err ".stl drops it" "this format keeps no attributes"
no_temp_files "$T"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
