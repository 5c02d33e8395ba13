#!/usr/bin/env bash
# tests/install/man_page.sh MAN_PAGE ISOSURF - the generated isosurf(1)
# (cmake/install/man_page.sh) renders with `man -l` (else groff, else
# mandoc; with none of them only its roff structure is checked), and the
# rendered text holds every command of `isosurf help` as a subsection and
# every option of every `isosurf help CMD` page, each option row of a page
# as a tagged paragraph.
set -euo pipefail
man_page=$1 cli=$2
fail() { echo "man_page: $*" >&2; exit 1; }
[ -s "$man_page" ] || fail "$man_page is missing or empty"
export LC_ALL=C

# The roff structure.
head -n 3 "$man_page" | grep -q '^\.TH ISOSURF 1 ' || fail "no .TH ISOSURF 1 header"
for section in NAME SYNOPSIS DESCRIPTION COMMANDS 'EXIT STATUS' 'SEE ALSO'; do
    grep -qx "\.SH $section" "$man_page" || fail "no .SH $section"
done
commands=$("$cli" help | awk '/^commands:/ { f = 1; next } f && /^  [a-z]/ { print $1 }
                              f && /^$/ { exit }')
[ "$(wc -w <<<"$commands")" -ge 8 ] || fail "'isosurf help' lists only: $commands"
for c in $commands; do
    grep -qx "\.SS $c" "$man_page" || fail "no .SS $c"
done
# Every request is one the man macros know (a typo shows as plain text).
bad=$(grep -v '^\.\\"' "$man_page" | grep -o '^\.[^ ]*' | sort -u |
      grep -vxE '\.(TH|SH|SS|TP|PP|nf|fi|nh|ad)' || true)
[ -z "$bad" ] || fail "unknown requests: $bad"

# Rendered.
text=$(mktemp)
trap 'rm -f "$text" "$text.err"' EXIT
if command -v man >/dev/null; then
    how="man -l"
    MANWIDTH=200 MANPAGER=cat PAGER=cat man -l "$man_page" 2>"$text.err" | col -bx >"$text"
elif command -v groff >/dev/null; then
    how=groff
    groff -man -Tascii -rLL=200n "$man_page" 2>"$text.err" | col -bx >"$text"
elif command -v mandoc >/dev/null; then
    how=mandoc
    mandoc -Tascii -Owidth=200 "$man_page" 2>"$text.err" | col -bx >"$text"
else
    echo "man_page: no man, groff or mandoc here: checked the roff structure only"
    exit 0
fi
if grep -v "can't break line" "$text.err" | grep -q .; then
    cat "$text.err" >&2
    fail "$how reports problems"
fi
grep -q '^NAME' "$text" && grep -q '^SYNOPSIS' "$text" || fail "$how gave no NAME/SYNOPSIS"
[ "$(wc -l <"$text")" -gt 200 ] || fail "$how gave only $(wc -l <"$text") lines"

for c in $commands; do
    # A subsection heading is indented three columns.
    grep -qx "   $c" "$text" || fail "$how: no subsection '$c'"
    page=$("$cli" help "$c")
    # Every option the page names, as a word of the rendered text.
    for opt in $(grep -oE '(^|[ [(|,])--?[a-zA-Z][a-zA-Z0-9-]*' <<<"$page" |
                 sed 's/^[ [(|,]//' | grep -E '^(--[a-z]|-[a-zA-Z]$)' | sort -u); do
        grep -qE -- "(^|[^A-Za-z0-9-])$opt([^A-Za-z0-9-]|$)" "$text" ||
            fail "$how: option $opt of 'isosurf help $c' is not in the page"
    done
    # Every option row ("  -o, --output OUT  text") starts a tagged paragraph.
    while IFS= read -r row; do
        tag=$(sed -E 's/^  (-[^ ]*(, -[^ ]*)?).*/\1/' <<<"$row")
        grep -qE -- "^ {7}$tag( |$)" "$text" || fail "$how: no paragraph tagged '$tag' ($c)"
    done < <(grep -E '^  -' <<<"$page")
done
echo "man_page: $how renders $(wc -l <"$text") lines with the $(wc -w <<<"$commands") commands and their options"
