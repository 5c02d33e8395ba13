#!/usr/bin/env bash
# CLI tests of `isosurf view` and `extract --view-html` (issue 10): the page
# embeds the mesh exactly (base64 of little-endian float32 positions,
# normals and uint32 indices), refers to nothing outside itself, is the
# same bytes every run; errors name the file, exit 1 (bad input) or 2
# (usage), and leave no page behind. tests/browser/ draws the pages.
# Usage: bash test_view.sh PATH_TO_ISOSURF TMPDIR
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

# pcheck DESC PAGE MESH.obj EXPR: EXPR (Python) holds, with `page` the
# page's text, `info` its mesh JSON, `pos`, `nrm`, `idx` the decoded
# arrays (nrm None when absent) and `v`, `vn`, `f` the OBJ's values.
pcheck() {
    if python3 -c 'import base64, json, re, struct, sys
page = open(sys.argv[1], encoding="utf-8").read()
def block(name):
    m = re.search(r"<script type=\"application/octet-stream\" id=\"isosurf-%s\">([^<]*)</script>" % name, page)
    return base64.b64decode(m.group(1), validate=True)
def words(name, code):
    b = block(name)
    return list(struct.unpack("<%d%s" % (len(b) // 4, code), b)) if b else None
info = json.loads(re.search(r"id=\"isosurf-mesh\">([^<]*)</script>", page).group(1))
pos, nrm, idx = words("positions", "f"), words("normals", "f"), words("indices", "I")
v, vn, f = [], [], []
for line in open(sys.argv[2]):
    t = line.split()
    if t and t[0] == "v": v += [struct.unpack("<f", struct.pack("<f", float(x)))[0] for x in t[1:4]]
    if t and t[0] == "vn": vn += [struct.unpack("<f", struct.pack("<f", float(x)))[0] for x in t[1:4]]
    if t and t[0] == "f": f += [int(x.split("/")[0]) - 1 for x in t[1:4]]
sys.exit(0 if eval(sys.argv[3]) else 1)' "$2" "$3" "$4" 2>"$T/py"; then pass
    else fail "$1: $4 ($(head -c 300 "$T/py"))"; fi
}

# The page carries the mesh exactly.
run extract gen:torus:24 -o "$T/torus.obj" -q
expect_rc 0 "extract torus.obj"
run view "$T/torus.obj" -o "$T/torus.html"
expect_rc 0 "view"
grep_err "summary" "torus.obj -> .*torus.html: [0-9]* vertices, [0-9]* triangles"
pcheck "positions" "$T/torus.html" "$T/torus.obj" 'pos == v and len(v) > 0'
pcheck "normals" "$T/torus.html" "$T/torus.obj" 'nrm == vn and len(vn) == len(v) and info["normals"] is True'
pcheck "indices" "$T/torus.html" "$T/torus.obj" 'idx == f and len(f) > 0'
pcheck "mesh info" "$T/torus.html" "$T/torus.obj" \
    'info == {"name": "torus.obj", "vertices": len(v) // 3, "triangles": len(f) // 3, "normals": True, "color": "plain", "view": "iso"}'
pcheck "no field left unfilled" "$T/torus.html" "$T/torus.obj" \
    'not re.search(r"@(TITLE|VERSION|MESH_INFO|POSITIONS|NORMALS|INDICES|VIEWER_JS)@", page)'
pcheck "self-contained" "$T/torus.html" "$T/torus.obj" \
    'not re.search(r"https?:|\bsrc\s*=|<link\b|@import|url\(", page, re.I)'
pcheck "title" "$T/torus.html" "$T/torus.obj" '"<title>torus.obj - isosurf view</title>" in page'
pcheck "viewer script" "$T/torus.html" "$T/torus.obj" 'page.count("<script>") == 1 and "getContext(\x27webgl2\x27" in page'
run view "$T/torus.obj" -o "$T/again.html" -q
if cmp -s "$T/torus.html" "$T/again.html"; then pass; else fail "two runs differ"; fi
if [ -s "$T/err" ]; then fail "--quiet printed: $(cat "$T/err")"; else pass; fi
no_temp_files "$T"

# --view and --color reach the page; a mesh without normals has none.
run extract gen:sphere:12 -o "$T/bare.obj" --no-normals -q
run view "$T/bare.obj" -o "$T/bare.html" --view top --color normal -q
expect_rc 0 "view --view top --color normal"
pcheck "no normals" "$T/bare.html" "$T/bare.obj" \
    'nrm is None and vn == [] and pos == v and info["normals"] is False'
pcheck "view, colour" "$T/bare.html" "$T/bare.obj" 'info["view"] == "top" and info["color"] == "normal"'

# A name that needs escaping, in the title and in the JSON.
cp "$T/bare.obj" "$T/a<b>&\"c'.obj"
run view "$T/a<b>&\"c'.obj" -o "$T/esc.html" -q
expect_rc 0 "view of an odd name"
pcheck "escaped title" "$T/esc.html" "$T/bare.obj" \
    '"<title>a&lt;b&gt;&amp;&quot;c&#39;.obj - isosurf view</title>" in page and info["name"] == "a<b>&\"c\x27.obj" and "a<b>" not in page'

# extract --view-html: one page per level, named like the meshes.
run extract gen:torus:16 -o "$T/lv.obj" -l 0,0.1 --view-html "$T/lv.html" -q
expect_rc 0 "extract --view-html, two levels"
pcheck "level 0 page" "$T/lv-0.html" "$T/lv-0.obj" 'pos == v and idx == f and info["name"] == "lv-0.obj"'
pcheck "level 0.1 page" "$T/lv-0.1.html" "$T/lv-0.1.obj" 'pos == v and idx == f'
run extract gen:sphere:16 -o "$T/one.obj" --view-html "$T/one.html" --view front -q
expect_rc 0 "extract --view-html"
pcheck "extract page" "$T/one.html" "$T/one.obj" 'pos == v and idx == f and info["view"] == "front"'

# Usage errors: exit 2, nothing written.
run view "$T/torus.obj"
expect_rc 2 "missing -o"
grep_err "missing -o message" "missing -o PAGE.html"
run view -o "$T/u.html"
expect_rc 2 "missing MESH"
run view "$T/torus.obj" -o "$T/u.png"
expect_rc 2 "not .html"
grep_err "not .html message" "name it .html, got '$T/u.png'"
run view "$T/torus.obj" -o "$T/u.html" --view all
expect_rc 2 "--view all"
grep_err "--view all message" "one view at a time"
run view "$T/torus.obj" -o "$T/u.html" --size 100x100
expect_rc 2 "--size"
run view "$T/torus.obj" -o "$T/u.html" --color red
expect_rc 2 "--color red"
run extract gen:sphere:16 -o "$T/u.obj" --view-html "$T/u.png" -q
expect_rc 2 "extract --view-html not .html"
grep_err "extract --view-html message" "--view-html: the viewer is written as an HTML page"
run extract gen:sphere:16 -o "$T/u.obj" --view-html "$T/u.html" --view all -q
expect_rc 2 "extract --view-html --view all"
no_file "$T/u.html" "usage errors"
no_file "$T/u.obj" "usage errors"

# Bad input: exit 1, the message names the file, no page; an existing page
# is left as it was.
echo "old page" >"$T/keep.html"
run view "$T/missing.ply" -o "$T/keep.html"
expect_rc 1 "missing mesh"
grep_err "missing mesh message" "^isosurf: .*missing.ply"
printf 'ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nend_header\n' >"$T/trunc.ply"
run view "$T/trunc.ply" -o "$T/keep.html"
expect_rc 1 "truncated mesh"
grep_err "truncated mesh message" "trunc.ply"
printf 'v 0 0 0\nv 1 0 0\nv nan 0 1\nf 1 2 3\n' >"$T/nan.obj"
run view "$T/nan.obj" -o "$T/keep.html"
expect_rc 1 "non-finite vertex"
grep_err "non-finite vertex message" "nan.obj: vertex 2 has a non-finite coordinate" # the input, not the page (issue 34)
if [ "$(cat "$T/keep.html")" = "old page" ]; then pass; else fail "a failed run changed keep.html"; fi
run view "$T/torus.obj" -o "$T/no/such/dir/p.html"
expect_rc 1 "missing folder"
grep_err "missing folder message" "no/such/dir/p.html: cannot create"
no_temp_files "$T"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
