#!/usr/bin/env bash
# bench/same_output.sh BASE NEW [DIR] - runs the same commands with two
# isosurf binaries and compares every file they write with cmp: every method
# on synthetic fields and the ch2 MRI at 1 and 2 threads, each mesh format,
# caps, the adaptive octree, label maps and mesh processing. For a change
# that must not move a byte (a refactor). Prints one line per differing file
# and exits 1 if there is any; 0 with a count when all are the same.
set -euo pipefail
BASE=$(realpath "$1")
NEW=$(realpath "$2")
DIR=${3:-$(mktemp -d)}
mkdir -p "$DIR/base" "$DIR/new"
CH2=$(dpkg -L mricron-data 2>/dev/null | grep '/ch2\.nii\.gz$' | head -n 1 || true)
AAL=$(dpkg -L mricron-data 2>/dev/null | grep '/aal\.nii\.gz$' | head -n 1 || true)

# Each line: an output name, then the isosurf arguments; OUT stands for the
# output path (in base/ or new/), IN for a file written by an earlier line.
cases=()
for m in mc mc33 mt sn dc mdc; do
    for t in 1 2; do
        cases+=("gyroid-$m-t$t.ply|extract gen:gyroid:72 -m $m --threads $t -o OUT")
        cases+=("metaballs-$m-t$t.ply|extract gen:metaballs:64 -m $m --threads $t -o OUT")
        cases+=("noise-$m-t$t.ply|extract gen:noise:40 -m $m --threads $t -o OUT")
        cases+=("csg-$m-t$t.ply|extract gen:csg:48 -m $m --threads $t -o OUT")
        [ -n "$CH2" ] && cases+=("ch2-$m-t$t.ply|extract $CH2 -m $m --threads $t -o OUT")
    done
done
for ext in stl obj glb vtp gii; do
    cases+=("torus-mc33.$ext|extract gen:torus:48 -o OUT")
done
cases+=("torus-ascii.ply|extract gen:torus:40 --ascii -o OUT")
cases+=("sphere-levels.ply|extract gen:sphere:40 -l 0.2,0.5 -o OUT")
cases+=("sphere-levels-0.2.ply|")
cases+=("sphere-levels-0.5.ply|")
cases+=("cap-mc.ply|extract gen:gyroid:48 -m mc --cap -o OUT")
cases+=("cap-mc33.ply|extract gen:gyroid:48 -m mc33 --cap -o OUT")
cases+=("roi-step.ply|extract gen:gyroid:64 --roi 4:50,0:60,10:40 --step 2 -o OUT")
cases+=("invert.ply|extract gen:sphere:40 --invert -o OUT")
cases+=("sn-relax.ply|extract gen:torus:48 -m sn --relax 5 -o OUT")
cases+=("dc-clamp.ply|extract gen:box:40 -m dc --dc-clamp --dc-threshold 0.05 -o OUT")
cases+=("dc-adaptive.ply|extract gen:csg:64 -m dc --adaptive 0.001 -o OUT")
cases+=("no-normals.ply|extract gen:gyroid:48 --no-normals -o OUT")
cases+=("smooth.ply|extract gen:gyroid:48 --smooth taubin:10 -o OUT")
cases+=("decimate.ply|extract gen:gyroid:64 --decimate 0.3 -o OUT")
cases+=("decimate-error.ply|extract gen:sphere:64 --decimate-error 0.01 --decimate-boundary -o OUT")
cases+=("weld-orient.ply|extract gen:metaballs:48 --weld 0.01 --orient --largest-component -o OUT")
cases+=("process.obj|process BASEDIR/gyroid-mc33-t1.ply --smooth laplacian:3 --decimate 0.5 -o OUT")
if [ -n "$CH2" ]; then
    cases+=("ch2-world-ras.ply|extract $CH2 --world-convention ras -o OUT")
    cases+=("ch2-index.stl|extract $CH2 --space index -o OUT")
fi
if [ -n "$AAL" ]; then
    cases+=("aal-labels.ply|extract $AAL --labels -o OUT")
    cases+=("aal-labels.vtp|extract $AAL --labels --labels-only 1,2,3,40 --relax 3 -o OUT")
fi
cases+=("field.nrrd|field gyroid:32 -o OUT")
cases+=("field.nii.gz|field noise:24 --seed 3 -o OUT")

run_all() {
    local bin=$1 out=$2 name args
    for c in "${cases[@]}"; do
        name=${c%%|*}
        args=${c#*|}
        [ -n "$args" ] || continue
        args=${args//OUT/$out/$name}
        args=${args//BASEDIR/$out}
        # shellcheck disable=SC2086
        "$bin" $args --quiet >/dev/null 2>"$out/$name.err" || echo "exit $? for $name" >>"$out/exits"
    done
}
run_all "$BASE" "$DIR/base"
run_all "$NEW" "$DIR/new"

differ=0 same=0
for c in "${cases[@]}"; do
    name=${c%%|*}
    # A multi-level run writes NAME-LEVEL files, not NAME.
    [ -e "$DIR/base/$name" ] || [ -e "$DIR/new/$name" ] || continue
    if cmp -s "$DIR/base/$name" "$DIR/new/$name"; then
        same=$((same + 1))
    else
        echo "differs: $name"
        differ=$((differ + 1))
    fi
done
if ! cmp -s "$DIR/base/exits" "$DIR/new/exits" 2>/dev/null; then
    if [ -e "$DIR/base/exits" ] || [ -e "$DIR/new/exits" ]; then
        echo "exit codes differ:"; cat "$DIR/base/exits" "$DIR/new/exits" 2>/dev/null
        differ=$((differ + 1))
    fi
fi
echo "same_output: $same files the same, $differ different ($DIR)"
[ "$differ" -eq 0 ]
