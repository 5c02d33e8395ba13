#!/usr/bin/env bash
# CLI tests of label maps (`isosurf extract LABELS --labels`): the JSON
# "labels" array (every label closed and manifold), PLY label properties that
# the mesh reader still reads, --split-labels files (closed, Euler 2),
# --labels-only, formats without label attributes, the AAL atlas, the same
# bytes for 1 and 2 threads, `render --color label`, and bad input.
# Usage: bash test_labels.sh PATH_TO_ISOSURF TMPDIR
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
AAL=/usr/share/mricron/templates/aal.nii.gz

# Two boxes side by side in an 8 x 6 x 6 u8 volume, and an f32 volume.
python3 - "$T" <<'PY'
import struct, sys
nx, ny, nz = 8, 6, 6
v = bytearray(nx * ny * nz)
for k in range(1, 5):
    for j in range(1, 5):
        for i in range(1, 7):
            v[i + nx * (j + ny * k)] = 1 if i < 4 else 2
open(sys.argv[1] + "/boxes.raw", "wb").write(v)
open(sys.argv[1] + "/float.raw", "wb").write(struct.pack("<8f", *([0.0] * 7 + [1.0])))
PY
RAW=(--dims 8,6,6 --type u8)

run extract "$T/boxes.raw" "${RAW[@]}" --labels -o "$T/boxes.ply" --check --json
expect_rc 0 "two boxes"
jcheck "labels array" '[l["label"] for l in d["labels"]] == [1, 2] and d["label_count"] == 2'
jcheck "labels closed" 'all(l["closed"] and l["nonmanifold_edges"] == 0 and l["euler"] == 2 for l in d["labels"])'
jcheck "labels triangles" 'all(l["triangles"] > 0 for l in d["labels"]) and sum(l["triangles"] for l in d["labels"]) > d["triangles"]'
jcheck "attributes" 'd["label_attributes"] and d["method"] == "labels" and d["background"] == 0'
if grep -aq "property int label_front" "$T/boxes.ply" && grep -aq "property int label_back" "$T/boxes.ply"; then pass; else fail "boxes.ply lacks the label properties"; fi
run check "$T/boxes.ply" --json
expect_rc 0 "check reads a label PLY"
jcheck "label PLY read" 'd["triangles"] > 0 and d["boundary_edges"] == 0'

# One closed file per label.
run extract "$T/boxes.raw" "${RAW[@]}" --labels -o "$T/boxes_ns.ply" --no-sync
expect_rc 0 "labels --no-sync"
if cmp -s "$T/boxes.ply" "$T/boxes_ns.ply"; then pass; else fail "labels --no-sync differs"; fi
run extract "$T/boxes.raw" "${RAW[@]}" --split-labels -o "$T/split.ply"
expect_rc 0 "split labels"
for l in 1 2; do
    run check "$T/split-$l.ply" --json
    expect_rc 0 "split-$l.ply"
    jcheck "split-$l.ply closed" 'd["closed"] and d["euler"] == 2 and d["nonmanifold_edges"] == 0 and d["oriented"] and d["volume"] > 0'
done
no_file "$T/split.ply" "split labels"

# --labels-only: the other label becomes background.
run extract "$T/boxes.raw" "${RAW[@]}" --labels-only 2 -o "$T/only.ply" --check --json
expect_rc 0 "labels-only"
jcheck "labels-only" '[l["label"] for l in d["labels"]] == [2]'
# --background: label 1 as the background leaves labels 0 and 2.
run extract "$T/boxes.raw" "${RAW[@]}" --labels --background 1 -o "$T/bg.ply" --check --json
expect_rc 0 "background 1"
jcheck "background 1" '[l["label"] for l in d["labels"]] == [0, 2] and all(l["closed"] for l in d["labels"])'

# --relax: the same triangles, every label still closed.
run extract "$T/boxes.raw" "${RAW[@]}" --labels --relax 5 -o "$T/relaxed.ply" --check --json
expect_rc 0 "relaxed labels"
jcheck "relaxed" 'd["relax"] == 5 and all(l["closed"] and l["nonmanifold_edges"] == 0 for l in d["labels"])'

# STL holds no labels: said so; VTP holds them as cell data.
run extract "$T/boxes.raw" "${RAW[@]}" --labels -o "$T/boxes.stl"
expect_rc 0 "labels to STL"
grep_err "STL note" "holds the geometry only"
run extract "$T/boxes.raw" "${RAW[@]}" --labels -o "$T/boxes.vtp"
expect_rc 0 "labels to VTP"
if grep -aq 'Name="label_back"' "$T/boxes.vtp"; then pass; else fail "boxes.vtp lacks label_back"; fi

# Colour by label: from the PLY, and as a preview; refused without labels.
run render "$T/boxes.ply" --color label -o "$T/boxes.png"
expect_rc 0 "render --color label"
run extract "$T/boxes.raw" "${RAW[@]}" --labels -o "$T/p.ply" --preview "$T/p.png" --color label
expect_rc 0 "preview --color label"
if [ -s "$T/boxes.png" ] && [ -s "$T/p.png" ]; then pass; else fail "label pictures missing"; fi
run render "$T/split-1.ply" --color label -o "$T/nolabels.png"
expect_rc 1 "render --color label without labels"
grep_err "no labels" "the mesh has no per-triangle labels"
no_file "$T/nolabels.png" "render without labels"

# Bad input: float samples (exit 1), an isosurface option (exit 2); no file.
run extract "$T/float.raw" --dims 2,2,2 --type f32 --labels -o "$T/bad.ply"
expect_rc 1 "float labels"
grep_err "float labels" "a label map needs integer samples (u8, i8, u16, i16, u32, i32), not f32"
run extract "$T/boxes.raw" "${RAW[@]}" --labels -l 1 -o "$T/bad.ply"
expect_rc 2 "labels with -l"
grep_err "labels with -l" "it takes no -l"
run extract "$T/boxes.raw" "${RAW[@]}" --labels-only 1,x -o "$T/bad.ply"
expect_rc 2 "bad labels-only"
grep_err "bad labels-only" "'x' is not a label"
no_file "$T/bad.ply" "bad input"
no_temp_files "$T"

# The AAL atlas: 116 labels, each closed and manifold; same bytes for 1 to 4 threads.
if [ -r "$AAL" ]; then
    run extract "$AAL" --labels -o "$T/aal1.ply" --check --json --threads 1
    expect_rc 0 "AAL"
    jcheck "AAL labels" 'len(d["labels"]) == 116 and [l["label"] for l in d["labels"]] == list(range(1, 117))'
    jcheck "AAL closed manifold" 'all(l["closed"] and l["nonmanifold_edges"] == 0 and l["oriented"] for l in d["labels"])'
    jcheck "AAL no non-manifold vertex" 'all(l["nonmanifold_vertices"] == 0 for l in d["labels"])'
    # The atlas has an sform: world (LPS) by default, tagged; the index-space
    # mesh (below) has the same labels, triangles and per-label volumes.
    jcheck "AAL world" 'd["space"] == "LPS"'
    export AAL_WORLD_JSON="$T/aal_world.json"
    cp "$T/out" "$AAL_WORLD_JSON"
    run extract "$AAL" --labels -o "$T/aal2.ply" --threads 2 --quiet
    expect_rc 0 "AAL 2 threads"
    if cmp -s "$T/aal1.ply" "$T/aal2.ply"; then pass; else fail "AAL: 1 and 2 threads differ"; fi
    for n in 3 4; do
        run extract "$AAL" --labels -o "$T/aal$n.ply" --threads $n --quiet
        expect_rc 0 "AAL $n threads"
        if cmp -s "$T/aal1.ply" "$T/aal$n.ply"; then pass; else fail "AAL: 1 and $n threads differ"; fi
    done
    if grep -aq "comment SPACE=LPS" "$T/aal1.ply"; then pass; else fail "aal1.ply lacks SPACE=LPS"; fi
    run extract "$AAL" --labels --space index -o "$T/aal_index.ply" --check --json
    expect_rc 0 "AAL index space"
    jcheck "AAL index = world volumes" 'd["space"] == "index" and (lambda w: [l["triangles"] for l in w] == [l["triangles"] for l in d["labels"]] and all(abs(a["volume"] - b["volume"]) <= 1e-4 * abs(b["volume"]) and a["volume"] > 0 for a, b in zip(w, d["labels"])))(json.load(open(__import__("os").environ["AAL_WORLD_JSON"]))["labels"])'
else
    fail "$AAL missing (Debian package mricron-data; scripts/setup-deps installs it)"
fi

run extract "$T/boxes.raw" "${RAW[@]}" --labels -o "$T/v.ply" --view-html "$T/v.html"
expect_rc 2 "--labels with --view-html"
if grep -q "view-html shows plain meshes" "$T/err" && [ ! -e "$T/v.ply" ] && [ ! -e "$T/v.html" ]; then pass; else fail "--labels --view-html: $(cat "$T/err")"; fi

# view --color label: the page carries one colour per triangle (the label
# behind it); a mesh without label pairs is refused with its name.
run view "$T/boxes.ply" --color label -o "$T/boxes.html"
expect_rc 0 "view --color label"
if grep -q '"color": "label"' "$T/boxes.html" && grep -q 'id="isosurf-colors">[A-Za-z0-9+/]' "$T/boxes.html"; then pass; else fail "view --color label: no label colours in the page"; fi
run view "$T/boxes.ply" -o "$T/plain.html"
expect_rc 0 "view plain"
if ! grep -q 'id="isosurf-colors"' "$T/plain.html"; then pass; else fail "a plain page carries label colours"; fi
run extract "$T/boxes.raw" "${RAW[@]}" -l 0.5 -o "$T/nolabels.ply" --quiet
run view "$T/nolabels.ply" --color label -o "$T/nolabels.html"
expect_rc 1 "view --color label without labels"
if grep -q "nolabels.ply: --color label" "$T/err" && [ ! -e "$T/nolabels.html" ]; then pass; else fail "view --color label without labels: $(cat "$T/err")"; fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
