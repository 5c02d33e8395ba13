#!/usr/bin/env bash
# CLI tests of `isosurf field` and `isosurf info`: round trips through every
# volume format, statistics against values computed here, histogram, levels.
# Usage: bash test_info.sh PATH_TO_ISOSURF TMPDIR
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

# The sphere field 0.75 - |p| on an n^3 grid over [-1, 1]^3, computed here.
sphere_range() {
    python3 -c 'import math, sys
n = int(sys.argv[1]); h = 2 / (n - 1)
r = [abs(-1 + i * h) for i in range(n)]
print(0.75 - math.sqrt(3 * max(r) ** 2), 0.75 - math.sqrt(3 * min(r) ** 2))' "$1"
}
read -r MIN32 MAX32 <<<"$(sphere_range 32)"

run field sphere:32 -o "$T/x.nrrd"
expect_rc 0 "field sphere:32 .nrrd"
if [ -s "$T/x.nrrd" ]; then pass; else fail "x.nrrd not written"; fi
run info "$T/x.nrrd" --json
expect_rc 0 "info .nrrd"
jcheck "dims" 'd["dims"] == [32, 32, 32] and d["dtype"] == "f32"'
jcheck "min" "abs(d['min'] - ($MIN32)) < 1e-5"
jcheck "max" "abs(d['max'] - ($MAX32)) < 1e-5"
jcheck "mean in range" 'd["min"] < d["mean"] < d["max"]'
jcheck "counts" 'd["count"] == 32 ** 3 and d["nan_count"] == 0'
jcheck "spacing and origin" 'all(abs(s - 2 / 31) < 1e-6 for s in d["spacing"]) and all(abs(o + 1) < 1e-6 for o in d["origin"])'
jcheck "value scale" 'd["value_scale"] == 1 and d["value_offset"] == 0'
jcheck "histogram" 'len(d["histogram"]["counts"]) == 64 and sum(d["histogram"]["counts"]) == 32 ** 3'
jcheck "histogram range" 'd["histogram"]["lo"] == d["min"] and d["histogram"]["hi"] == d["max"]'
jcheck "otsu1" 'len(d["suggested_levels"]["otsu1"]) == 1 and d["min"] < d["suggested_levels"]["otsu1"][0] < d["max"]'
jcheck "otsu2" 'len(d["suggested_levels"]["otsu2"]) == 2 and d["min"] < d["suggested_levels"]["otsu2"][0] <= d["suggested_levels"]["otsu2"][1] < d["max"]'
jcheck "input and format" 'd["input"].endswith("x.nrrd") and d["format"] == "nrrd"'
otsu=$(python3 -c 'import json,sys; print(repr(json.load(open(sys.argv[1]))["suggested_levels"]["otsu1"][0]))' "$T/out" 2>/dev/null)

# extract's default level is info's otsu1 (for a file that stores no level:
# the one `field` wrote into x.nrrd taken out).
python3 -c 'import sys; p = sys.argv[1]; b = open(p, "rb").read(); open(p + ".plain.nrrd", "wb").write(b.replace(b"isosurf level:=0\n", b"", 1))' "$T/x.nrrd"
run extract "$T/x.nrrd.plain.nrrd" -o "$T/x.ply" --json --quiet
expect_rc 0 "extract with the default level"
jcheck "default level is otsu1" "d['level'] == ${otsu:-None}"

# Every format gives the same statistics.
for ext in nii nii.gz npy; do
    run field sphere:32 -o "$T/x.$ext" --quiet
    expect_rc 0 "field .$ext"
    run info "$T/x.$ext" --json
    expect_rc 0 "info .$ext"
    jcheck "$ext dims" 'd["dims"] == [32, 32, 32]'
    jcheck "$ext min/max" "abs(d['min'] - ($MIN32)) < 1e-5 and abs(d['max'] - ($MAX32)) < 1e-5"
done
run field sphere:32 -o "$T/x.raw" --quiet
expect_rc 0 "field .raw"
if [ "$(stat -c %s "$T/x.raw")" -eq $((32 * 32 * 32 * 4)) ]; then pass; else fail ".raw size"; fi
run info "$T/x.raw" --dims 32,32,32 --type f32 --json
expect_rc 0 "info .raw"
jcheck "raw min/max" "abs(d['min'] - ($MIN32)) < 1e-5 and abs(d['max'] - ($MAX32)) < 1e-5 and d['format'] == 'raw'"
run info "$T/x.raw" --dims 32,32,32 --type f32 --spacing 0.5,1,2 --json
jcheck "--spacing" 'd["spacing"] == [0.5, 1, 2]'

# gen: inputs and the other fields.
run info gen:torus:24 --json
expect_rc 0 "info gen:torus:24"
jcheck "gen format" 'd["format"] == "generated" and d["dims"] == [24, 24, 24]'
run info gen:sphere --json
jcheck "gen default N" 'd["dims"] == [64, 64, 64]'
for name in gyroid metaballs saddle noise; do
    run info "gen:$name:16" --json
    expect_rc 0 "info gen:$name"
    jcheck "$name stats" 'd["count"] == 16 ** 3 and d["min"] <= d["mean"] <= d["max"]'
done
run field metaballs:16 -o "$T/m1.npy" --seed 1 --quiet
run field metaballs:16 -o "$T/m1b.npy" --seed 1 --quiet
run field metaballs:16 -o "$T/m2.npy" --seed 2 --quiet
if cmp -s "$T/m1.npy" "$T/m1b.npy"; then pass; else fail "same seed, different fields"; fi
if cmp -s "$T/m1.npy" "$T/m2.npy"; then fail "--seed has no effect"; else pass; fi

# Human output.
run info "$T/x.nrrd"
expect_rc 0 "info human"
if grep -q "32 x 32 x 32" "$T/out" && grep -q "otsu" "$T/out"; then pass
else fail "human info: $(head -c 300 "$T/out")"; fi

# Degenerate volumes: constant, and NaN only.
head -c 32 /dev/zero >"$T/zero.raw"
run info "$T/zero.raw" --dims 2,2,2 --type f32 --json
expect_rc 0 "info constant"
jcheck "constant stats" 'd["min"] == d["max"] == 0 and d["suggested_levels"]["otsu1"] == [0] and d["histogram"]["counts"][0] == 8'
for i in 1 2 3 4 5 6 7 8; do printf '\x00\x00\xc0\x7f'; done >"$T/nan.raw"
run info "$T/nan.raw" --dims 2,2,2 --type f32 --json
expect_rc 0 "info all-NaN"
jcheck "all-NaN stats" 'd["nan_count"] == 8 and d["count"] == 0 and d["min"] is None and d["suggested_levels"]["otsu1"] == []'
# Big-endian raw reads back what a byte-swapped file holds.
python3 -c 'import struct, sys
open(sys.argv[1], "wb").write(b"HEAD" + struct.pack(">8f", 1, 2, 3, 4, 5, 6, 7, 8))' "$T/be.raw"
run info "$T/be.raw" --dims 2,2,2 --type f32 --endian big --offset 4 --json
expect_rc 0 "info big-endian raw"
jcheck "big-endian values" 'd["min"] == 1 and d["max"] == 8 and d["mean"] == 4.5'

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
