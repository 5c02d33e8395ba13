#!/usr/bin/env bash
# cmake/install/man_page.sh ISOSURF OUT.1 - writes the man page isosurf(1)
# from the CLI's own help: `isosurf help` (synopsis, command list, the notes
# on INPUT and exit status) and `isosurf help CMD` for every command it
# lists. Built at build time (cmake/cli_docs.cmake), so the page never
# drifts from the tool; installed to share/man/man1.
#
# The help pages' layout (tools/isosurf/main.c): "  -o, --output OUT" rows
# with their text from column 24, continuation lines indented 23 columns,
# other indented lines prose, unindented lines headings. Rows become .TP
# paragraphs, the usage lines a no-fill block.
set -euo pipefail
cli=$1 out=$2
overview=$("$cli" help)
version=$("$cli" --version)
version=${version#isosurf }
commands=$(awk '/^commands:/ { f = 1; next } f && /^  [a-z]/ { print $1 } f && /^$/ { exit }' \
           <<<"$overview")
[ -n "$commands" ] || { echo "man_page.sh: no commands in '$cli help'" >&2; exit 1; }

# roff text: backslashes escaped, every '-' a minus (options copy as typed),
# a line starting with '.' or "'" guarded.
awk_escape='
function esc(s) {
    gsub(/\\/, "\\e", s)
    gsub(/-/, "\\-", s)
    return s
}
function line(s) {
    if (s ~ /^[.\047]/) s = "\\&" s
    print s
}
# A row tag "-o, --output OUT": options bold, the value italic.
function tag(s,   n, i, w, r, parts) {
    n = split(s, parts, " ")
    r = ""
    for (i = 1; i <= n; i++) {
        w = parts[i]
        if (w ~ /^-/) {
            if (w ~ /,$/) w = "\\fB" esc(substr(w, 1, length(w) - 1)) "\\fR,"
            else w = "\\fB" esc(w) "\\fR"
        } else {
            w = "\\fI" esc(w) "\\fR"
        }
        r = r (i > 1 ? " " : "") w
    }
    return r
}
'

# One command page (`isosurf help CMD` on stdin) as a .SS section.
command_section() {
    awk -v cmd="$1" "$awk_escape"'
    function flush() {
        if (text != "") line(text)
        text = ""
    }
    NR == 1 {
        sub(/^usage: isosurf /, "")
        print ".SS " cmd
        usage[nu = 1] = $0
        mode = "usage"
        next
    }
    mode == "usage" && /^               / { usage[++nu] = $0; next }
    mode == "usage" && /^$/ { mode = "summary"; next }
    mode == "usage" || mode == "summary" {
        line(esc($0))                   # the summary
        print ".PP"
        print ".nf"
        printf "\\fBisosurf\\fR %s\n", esc(usage[1])
        for (i = 2; i <= nu; i++) line(esc(usage[i]))
        print ".fi"
        mode = "body"
        next
    }
    /^$/ { flush(); next }
    /^                       / {        # continuation of a row or of prose
        s = $0; sub(/^ +/, "", s)
        text = text (text == "" ? "" : " ") esc(s)
        next
    }
    /^  [^ ]/ {
        s = substr($0, 3)
        t = ""
        if (length($0) > 23 && substr($0, 23, 1) == " " && substr($0, 24, 1) != " " &&
            substr($0, 3, 21) ~ /[^ ]  +$/) {
            t = substr($0, 3, 21); sub(/ +$/, "", t); d = substr($0, 24)
        } else if (s ~ /^-/) {
            if (match(s, /  +/)) {       # a long tag, then two spaces
                t = substr(s, 1, RSTART - 1); d = substr(s, RSTART + RLENGTH)
            } else {                     # options, then one value word
                n = split(s, w, " ")
                t = ""; i = 1
                while (i <= n && w[i] ~ /^-/) t = t (t == "" ? "" : " ") w[i++]
                if (i <= n) t = t " " w[i++]
                d = ""
                for (; i <= n; i++) d = d (d == "" ? "" : " ") w[i]
            }
        }
        if (t != "" && (t ~ /^-/ || t ~ /^[A-Z][A-Z0-9_, .]*$/)) {
            flush()
            print ".TP"
            line(tag(t))
            text = esc(d)
        } else {
            if (prose == 0 || text == "") { flush(); print ".PP" }
            text = text (text == "" ? "" : " ") esc(s)
        }
        prose = (t == "")
        next
    }
    {                                     # an unindented line: a heading
        flush()
        print ".PP"
        print "\\fI" esc($0) "\\fR"
        prose = 0
    }
    END { flush() }
    '
}

{
    echo '.\" isosurf(1), made from `isosurf help` by cmake/install/man_page.sh; do not edit.'
    echo ".TH ISOSURF 1 \"\" \"isosurf $version\" \"User Commands\""
    echo '.nh'
    echo '.ad l'
    echo '.SH NAME'
    echo 'isosurf \- isosurface extraction from volumes into triangle meshes'
    echo '.SH SYNOPSIS'
    echo '.nf'
    awk "$awk_escape"'
        /^usage:/ { f = 1; next }
        f && /^$/ { exit }
        f { s = $0; sub(/^  /, "", s); line(esc(s)) }' <<<"$overview"
    echo '.fi'
    echo '.SH DESCRIPTION'
    echo 'isosurf extracts the surface f = level of a 3\-D scalar field sampled on a'
    echo 'regular grid (a CT or MRI scan, a simulation output, a synthetic field) into'
    echo 'a welded, oriented triangle mesh, and checks, processes, draws and shows meshes.'
    awk "$awk_escape"'
        /^commands:/ { f = 1; next }
        f == 1 && /^$/ { f = 2; next }
        f == 2 && NF { print ".PP"; line(esc($0)) }' <<<"$overview"
    echo '.SH COMMANDS'
    for c in $commands; do
        "$cli" help "$c" | command_section "$c"
    done
    echo '.SH EXIT STATUS'
    echo '0 success, 1 bad input or a runtime failure (the message names the file and the'
    echo 'problem; no output file is left half\-written), 2 a usage error.'
    echo '.SH SEE ALSO'
    echo '\fBisosurf help\fR \fICOMMAND\fR; the documentation in the source tree:'
    echo 'docs/cli.md, docs/library.md, docs/python.md, docs/formats.md, docs/recipes.md.'
} >"$out.tmp"
mv "$out.tmp" "$out"
