#!/usr/bin/env bash
# isosurf-mpi --check --json: the same "check" object as `isosurf extract
# --check --json` (every key, the doubles to the bit), reduced from the
# ranks' partial reports, for every method and 1, 2, 3, 4 and 7 ranks on
# seeded noise (several components, some closed, some cut by the planes
# between ranks, some open at the grid's faces: boundary edges), and on
# the gyroid (one component across every rank) and a torus of few layers
# (ranks without layers). Also the
# automatic level of files (-l omitted): the Otsu level of the whole
# volume from the ranks' histograms, so the same level and the same bytes.
. "$(dirname "$0")/lib.sh"

# check_same "INPUT OPTIONS" "RANKS...": the check objects and the files.
check_same() {
    local args=$1 ranks=$2
    # shellcheck disable=SC2086
    if ! "$ONE_TOOL" extract $args -o one.ply --check --json >one.json 2>/dev/null; then
        echo "FAIL: isosurf extract $args --check"
        fails=$((fails + 1))
        return
    fi
    for n in $ranks; do
        checks=$((checks + 1))
        rm -f many.ply
        # shellcheck disable=SC2086
        mpi "$n" extract $args -o many.ply --check --json >many.json 2>err.txt
        local rc=$?
        if [ "$rc" -ne 0 ]; then
            echo "FAIL: -n $n isosurf-mpi extract $args --check: exit $rc"
            cat err.txt
            fails=$((fails + 1))
        elif ! cmp -s one.ply many.ply; then
            echo "FAIL: -n $n isosurf-mpi extract $args --check: the file differs"
            fails=$((fails + 1))
        elif ! python3 - "$n $args" <<'PY'
import json, sys
one, many = json.load(open("one.json")), json.load(open("many.json"))
a, b = one["check"], many["check"]
bad = [k for k in a if a[k] != b.get(k)] + [k for k in b if k not in a]
for k in ("level", "level_source", "vertices", "triangles"):
    if one[k] != many[k]:
        bad.append(k)
if bad:
    print("FAIL: -n %s --check: %s" % (sys.argv[1], ", ".join(
        "%s %r != %r" % (k, a.get(k, one.get(k)), b.get(k, many.get(k))) for k in bad)))
    sys.exit(1)
# not a vacuous comparison: a surface was checked
assert a["triangles"] > 0 and a["edges"] > 0, a
PY
        then
            fails=$((fails + 1))
        fi
    done
}

for m in mc33 mc mt sn dc mdc; do
    check_same "gen:noise:25 -m $m --threads 1 --seed 3" "1 2 3 4 7"
done
check_same "gen:gyroid:30 -m mc33 --threads 2" "2 7"
check_same "gen:gyroid:30 -m sn" "3"
check_same "gen:torus:6 -m mc" "7"
check_same "gen:sphere:20 --space index --no-normals" "3"

# Files without -l: the level is Otsu's over the whole volume, from the
# ranks' histograms (the one process's level, so its bytes too).
"$ONE_TOOL" field noise:27 --seed 9 -o noise.nii -q
"$ONE_TOOL" field gyroid:24 -o gyroid.raw -q
check_same "noise.nii" "2 4 7"
check_same "gyroid.raw --dims 24,24,24 --type f32 -m sn" "2 7"
# a constant volume: every level is its value (no surface), as one process
python3 -c "import sys; sys.stdout.buffer.write(bytes([7]) * 6 * 6 * 6)" >flat.raw
checks=$((checks + 1))
"$ONE_TOOL" extract flat.raw --dims 6,6,6 --type u8 -o one.ply --json -q >one.json 2>/dev/null
mpi 3 extract flat.raw --dims 6,6,6 --type u8 -o many.ply --json -q >many.json 2>/dev/null
if ! cmp -s one.ply many.ply ||
    ! python3 -c "
import json
a, b = json.load(open('one.json')), json.load(open('many.json'))
assert a['level'] == b['level'] == 7 and b['level_source'] == 'otsu', (a['level'], b)"; then
    echo "FAIL: the constant volume's level"
    fails=$((fails + 1))
fi
finish
