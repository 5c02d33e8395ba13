#!/usr/bin/env bash
# tests/install/completion.sh COMPLETION ISOSURF - the generated bash
# completion (cmake/install/completion.sh), loaded into a bare bash, gives
# the right words: commands, options per command, method names and the
# other value lists, gen: fields; every option of every `isosurf help CMD`
# page completes, and every option it offers is one the CLI accepts.
set -euo pipefail
completion=$1 cli=$2
fail() { echo "bash_completion: $*" >&2; exit 1; }
[ -s "$completion" ] || fail "$completion is missing or empty"
bash -n "$completion" || fail "$completion is not valid bash"

# complete LINE: the words the completion offers with the cursor at the end
# of LINE, sorted, on one line (COMP_WORDS split as readline does, with ':'
# a word break as in bash's default COMP_WORDBREAKS).
complete_line() {
    env -i PATH="$PATH" HOME=/nonexistent bash --norc --noprofile -c '
        source "$1" || exit 1
        complete -p isosurf | grep -q -- "-F _isosurf" || { echo "no complete -F _isosurf"; exit 1; }
        [[ $COMP_WORDBREAKS == *:* ]] || { echo "no : in COMP_WORDBREAKS"; exit 1; }
        COMP_LINE=$2
        COMP_POINT=${#COMP_LINE}
        read -ra COMP_WORDS <<<"${COMP_LINE//:/ : }"
        [[ $COMP_LINE == *" " ]] && COMP_WORDS+=("")
        COMP_CWORD=$((${#COMP_WORDS[@]} - 1))
        _isosurf isosurf "${COMP_WORDS[COMP_CWORD]}" "${COMP_WORDS[COMP_CWORD-1]}"
        printf "%s\n" "${COMPREPLY[@]}" | sort | tr "\n" " " | sed "s/ $//"
    ' completion "$completion" "$1"
}
expect() { # LINE WORDS
    local got
    got=$(complete_line "$1") || fail "'$1': $got"
    [ "$got" = "$2" ] || fail "'$1' completes to '$got', not '$2'"
}

expect "isosurf ex" "extract"
expect "isosurf extract --thr" "--threads"
expect "isosurf extract --world" "--world-convention"
expect "isosurf extract -m m" "mc mc33 mdc mt"
expect "isosurf bench --method " "dc mc mc33 mdc mt sn"
expect "isosurf extract --type i" "i16 i32 i8"
expect "isosurf render --view " "all front iso side top"
expect "isosurf view --view " "front iso side top"
expect "isosurf process --smooth t" "taubin"
expect "isosurf help re" "render"
expect "isosurf --ver" "--version"
expect "isosurf extract gen:to" "torus"
expect "isosurf info gen:" "box csg gyroid metaballs noise saddle sphere torus"
expect "isosurf extract --out" "--output"

# Files where no list applies.
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
touch "$dir/scan.nii.gz" "$dir/scan.nrrd" "$dir/other.ply"
expect "isosurf extract $dir/sc" "$dir/scan.nii.gz $dir/scan.nrrd"
expect "isosurf check $dir/o" "$dir/other.ply"

# Every command, and every option of every help page.
commands=$("$cli" help | awk '/^commands:/ { f = 1; next } f && /^  [a-z]/ { print $1 }
                              f && /^$/ { exit }')
for c in $commands; do
    expect "isosurf ${c:0:$((${#c} - 1))}" "$c"
    offered=$(complete_line "isosurf $c -")
    for opt in $("$cli" help "$c" | grep -oE '(^|[ [(|,])--?[a-zA-Z][a-zA-Z0-9-]*' |
                 sed 's/^[ [(|,]//' | grep -E '^(--[a-z]|-[a-zA-Z]$)' | sort -u); do
        [[ " $offered " == *" $opt "* ]] || fail "'isosurf $c -' does not offer $opt"
    done
    for opt in $offered; do
        msg=$("$cli" "$c" "$opt" </dev/null 2>&1 >/dev/null || true)
        [[ $msg != *"unknown option"* ]] || fail "'isosurf $c' refuses $opt, which completion offers"
    done
done
echo "bash_completion: commands, options, methods, value lists and gen: fields complete"
