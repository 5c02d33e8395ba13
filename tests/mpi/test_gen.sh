#!/usr/bin/env bash
# isosurf-mpi on generated fields (each rank generates its planes): the
# gyroid and seeded noise, every method (mc33, mc, mt, sn, dc, mdc), 1, 2,
# 3, 4 and 7 ranks, 1 and 2 threads, with and without normals, and dc's
# exact Hermite data on the box and csg: the bytes of `isosurf extract`.
. "$(dirname "$0")/lib.sh"
for m in mc33 mc mt; do
    same "gen:gyroid:40 -m $m --threads 1" "1 2 3 4 7"
    same "gen:noise:33 -m $m --threads 1 --seed 5" "1 2 3 4 7"
    same "gen:noise:33 -m $m --threads 2 --no-normals -l 0.1" "2 3"
done
for m in sn dc mdc; do
    same "gen:gyroid:40 -m $m --threads 1" "1 2 3 4 7"
    same "gen:noise:33 -m $m --threads 2 --seed 5" "3 7"
done
# dc's exact Hermite data on the box and the csg (sharp edges cut by ranks)
same "gen:csg:33 -m dc --threads 1" "2 4"
same "gen:box:30 -m mdc --threads 1 --dc-clamp --dc-threshold 0.05" "3"
same "gen:gyroid:40 --threads 2 --invert -l 0.2" "2 7"
# cubic edge placement (issue 31): two planes beyond each edge, across ranks
for m in mc33 mt sn dc; do
    same "gen:gyroid:40 -m $m --threads 1 --interp cubic" "2 3 7"
done
same "gen:noise:33 -m mc --threads 2 --interp cubic --seed 5" "4"
# more ranks than layers: most ranks own nothing
same "gen:torus:5 -m mc" "7"
finish
