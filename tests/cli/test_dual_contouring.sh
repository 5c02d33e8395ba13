#!/usr/bin/env bash
# CLI tests of `isosurf extract -m dc` and `-m mdc` (dual contouring, and its
# manifold variant): exact Hermite data
# for gen:box and gen:csg, sampled for files; box corners kept (and rounded
# off by mc); analytic area and volume; identical bytes for 1-4 threads;
# --dc-clamp and --dc-threshold.
# Usage: bash test_dual_contouring.sh PATH_TO_ISOSURF TMPDIR
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

BOX_AREA='8 * (0.4571 * 0.5523 + 0.5523 * 0.4933 + 0.4933 * 0.4571)'
BOX_VOLUME='8 * 0.4571 * 0.5523 * 0.4933'

# corner_error PLY: the worst, over the box's 8 corners, distance from the
# corner to the nearest vertex of an ASCII PLY, in units of the spacing h
# (n = 40 samples over [-1, 1]).
corner_error() {
    python3 - "$1" <<'PY'
import sys, itertools, math
lines = open(sys.argv[1]).read().split("\n")
n = int(next(l for l in lines if l.startswith("element vertex")).split()[2])
start = lines.index("end_header") + 1
pts = [tuple(map(float, l.split()[:3])) for l in lines[start:start + n]]
c, hw, h = (0.0123, -0.0217, 0.0311), (0.4571, 0.5523, 0.4933), 2 / 39
worst = 0
for s in itertools.product((-1, 1), repeat=3):
    q = [c[a] + s[a] * hw[a] for a in range(3)]
    worst = max(worst, min(math.dist(p, q) for p in pts) / h)
print(worst)
PY
}

run extract gen:box:40 -m dc -o "$T/box_exact.ply" --ascii --check --json
expect_rc 0 "dc gen:box"
jcheck "dc box exact hermite" 'd["method"] == "dc" and d["hermite"] == "exact" and d["dc_clamp"] is False and d["dc_threshold"] == 0.1'
jcheck "dc box closed" 'd["check"]["closed"] and d["check"]["oriented"] and d["check"]["euler"] == 2 and d["check"]["nonmanifold_vertices"] == 0'
jcheck "dc box area" "abs(d['check']['area'] - $BOX_AREA) < 1e-5 * $BOX_AREA"
jcheck "dc box volume" "abs(d['check']['volume'] - $BOX_VOLUME) < 1e-5 * $BOX_VOLUME"
e=$(corner_error "$T/box_exact.ply")
if python3 -c "import sys; sys.exit(0 if $e < 1e-3 else 1)"; then pass; else fail "dc exact box corners off by $e h"; fi

# A box sampled into a file: Hermite data from the samples only.
run field box:40 -o "$T/box.nrrd" --quiet
expect_rc 0 "field box"
run extract "$T/box.nrrd" -l 0 -m dc -o "$T/box_sampled.ply" --ascii --check --json
expect_rc 0 "dc box file"
jcheck "dc box file hermite" 'd["hermite"] == "samples"'
jcheck "dc box file area" "abs(d['check']['area'] - $BOX_AREA) < 1e-5 * $BOX_AREA and d['check']['closed']"
e=$(corner_error "$T/box_sampled.ply")
if python3 -c "import sys; sys.exit(0 if $e < 0.1 else 1)"; then pass; else fail "dc sampled box corners off by $e h"; fi
run extract "$T/box.nrrd" -l 0 -m mc -o "$T/box_mc.ply" --ascii --check --json
jcheck "mc rounds the box off" "d['check']['area'] < 0.99 * $BOX_AREA"
e=$(corner_error "$T/box_mc.ply")
if python3 -c "import sys; sys.exit(0 if $e > 0.2 else 1)"; then pass; else fail "mc box corners only $e h off"; fi
# --spacing moves the samples off the field: no exact data then.
run extract gen:box:40 -m dc --spacing 1,1,1 -o "$T/box_spaced.ply" --json --quiet
jcheck "dc --spacing: sampled hermite" 'd["hermite"] == "samples"'

CSG_AREA="$BOX_AREA + math.pi * 0.09"
CSG_VOLUME="$BOX_VOLUME + 2 / 3 * math.pi * 0.027"
run extract gen:csg:64 -m dc -o "$T/csg.ply" --check --json --quiet
expect_rc 0 "dc gen:csg"
jcheck "dc csg closed genus 0" 'd["check"]["closed"] and d["check"]["genus"] == 0 and d["hermite"] == "exact"'
jcheck "dc csg area" "abs(d['check']['area'] - ($CSG_AREA)) < 2e-3 * ($CSG_AREA)"
jcheck "dc csg volume" "abs(d['check']['volume'] - ($CSG_VOLUME)) < 2e-3 * ($CSG_VOLUME)"

# Identical bytes for every thread count, exact and sampled, clamped or not.
for args in "gen:csg:40" "$T/box.nrrd -l 0" "gen:gyroid:40 --dc-clamp --dc-threshold 0.05"; do
    # shellcheck disable=SC2086
    run extract $args -m dc -o "$T/th1.ply" --threads 1 --quiet
    expect_rc 0 "dc $args threads 1"
    for t in 2 3 4; do
        # shellcheck disable=SC2086
        run extract $args -m dc -o "$T/th$t.ply" --threads $t --quiet
        if cmp -s "$T/th1.ply" "$T/th$t.ply"; then pass; else fail "dc $args: --threads 1 and $t differ"; fi
    done
done

run extract gen:gyroid:32 -m dc --dc-clamp --dc-threshold 0.5 -o "$T/g.ply" --json --quiet
jcheck "dc options reported" 'd["dc_clamp"] is True and d["dc_threshold"] == 0.5 and d["hermite"] == "samples"'

# Option errors: usage, exit 2.
run extract gen:box:16 -m dc --dc-threshold 0 -o "$T/x.ply"
expect_rc 2 "--dc-threshold 0"
grep_err "--dc-threshold message" "dc-threshold: expected a number in (0, 1]"
run extract gen:box:16 -m dc --dc-threshold abc -o "$T/x.ply"
expect_rc 2 "--dc-threshold abc"
run extract gen:box:16 -m dcx -o "$T/x.ply"
expect_rc 2 "unknown method"
grep_err "known methods list dc" "known: .*dc"
run extract gen:box:16 -m mc --dc-clamp -o "$T/x.ply"
expect_rc 0 "--dc-clamp with mc"
grep_err "--dc-clamp note" "apply to -m dc and mdc only"

# mdc: manifold where dc is not (the gyroid has cells with two pieces).
run extract gen:gyroid:64 -m dc -o "$T/gdc.ply" --check --json --quiet
jcheck "dc gyroid non-manifold" 'd["check"]["nonmanifold_edges"] > 0'
run extract gen:gyroid:64 -m mdc -o "$T/gmdc.ply" --check --json --quiet
expect_rc 0 "mdc gyroid"
jcheck "mdc gyroid manifold" 'd["method"] == "mdc" and d["check"]["nonmanifold_edges"] == 0 and d["check"]["nonmanifold_vertices"] == 0 and d["check"]["oriented"]'
run extract gen:box:40 -m mdc -o "$T/box_mdc.ply" --ascii --quiet
e=$(corner_error "$T/box_mdc.ply")
if python3 -c "import sys; sys.exit(0 if $e < 1e-3 else 1)"; then pass; else fail "mdc exact box corners off by $e h"; fi
run extract gen:noise:40 -m mdc -o "$T/n1.ply" --threads 1 --quiet
run extract gen:noise:40 -m mdc -o "$T/n3.ply" --threads 3 --quiet
if cmp -s "$T/n1.ply" "$T/n3.ply"; then pass; else fail "mdc noise: --threads 1 and 3 differ"; fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
