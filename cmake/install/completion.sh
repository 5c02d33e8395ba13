#!/usr/bin/env bash
# cmake/install/completion.sh ISOSURF OUT - writes the bash completion of
# isosurf from the CLI's own help, at build time (cmake/cli_docs.cmake);
# installed to share/bash-completion/completions/isosurf. It completes:
#   - the command (`isosurf help` lists them), and a command after `help`;
#   - each command's options: every -x / --name its `isosurf help CMD` page
#     shows (usage lines and rows), plus --help;
#   - the values of -m/--method (the names the CLI's unknown-method message
#     lists), of --type (its row: u8 i8 ...), and of every option shown with
#     a list "--view iso|front|side": as the command's page lists them, else
#     as the first page that does (process's rows say --smooth METHOD);
#   - gen:NAME for the commands that read an INPUT (their page names the
#     synthetic fields), files otherwise.
set -euo pipefail
cli=$1 out=$2
commands=$("$cli" help |
           awk '/^commands:/ { f = 1; next } f && /^  [a-z]/ { print $1 } f && /^$/ { exit }')
[ -n "$commands" ] || { echo "completion.sh: no commands in '$cli help'" >&2; exit 1; }
methods=$("$cli" extract gen:sphere:2 -m '?' -o /dev/null 2>&1 |
          sed -n 's/.*(known: \(.*\)).*/\1/p' | tr -d ,) || true
[ -n "$methods" ] || { echo "completion.sh: no method names from '$cli extract -m ?'" >&2; exit 1; }

# One command's page on stdin: "options WORDS", then "values OPT WORDS" per
# option with a list, "types WORDS" and "fields WORDS" where the page has them.
page_facts() {
    awk '
    {
        s = " " $0
        while (match(s, /[ [(|,]--?[a-zA-Z][a-zA-Z0-9-]*/)) {
            w = substr(s, RSTART + 1, RLENGTH - 1)
            s = substr(s, RSTART + RLENGTH)
            if (w ~ /^--[a-z]/ || w ~ /^-[a-zA-Z]$/) opt[w] = 1
        }
        s = $0
        while (match(s, /--[a-z][a-z0-9-]* [a-z0-9]+(\|[a-z0-9]+)+/)) {
            w = substr(s, RSTART, RLENGTH)
            s = substr(s, RSTART + RLENGTH)
            split(w, p, " ")
            gsub(/\|/, " ", p[2])
            values[p[1]] = p[2]
        }
    }
    /^  --type T +raw files:/ { sub(/.*raw files: */, ""); types = $0 }
    /NAME: [a-z]+ [a-z]+/ {
        s = $0; sub(/.*NAME: */, "", s); sub(/[;).].*/, "", s); fields = s
    }
    END {
        line = "options --help"
        for (w in opt) line = line " " w
        print line
        for (w in values) print "values " w " " values[w]
        if (types != "") print "types " types
        if (fields != "") print "fields " fields
    }'
}

{
    echo "# bash completion for isosurf(1), made from \`isosurf help\` by"
    echo "# cmake/install/completion.sh; do not edit."
    echo
    echo "_isosurf_values() { # CMD OPT: the words OPT takes, if a list"
    echo "    case \"\$1 \$2\" in"
    # A command's own list for an option, else the first other page's (the
    # mesh processing rows say METHOD where extract's usage lists them).
    declare -A facts shared
    for c in $commands; do
        facts[$c]=$("$cli" help "$c" | page_facts)
        while read -r kind opt rest; do
            [ "$kind" = values ] && [ -z "${shared[$opt]:-}" ] && shared[$opt]=$rest
        done <<<"${facts[$c]}"
    done
    for c in $commands; do
        declare -A own=()
        while read -r kind opt rest; do
            case $kind in
            values) own[$opt]=1; echo "    \"$c $opt\") echo \"$rest\" ;;" ;;
            types) echo "    \"$c --type\") echo \"$opt $rest\" ;;" ;;
            esac
        done <<<"${facts[$c]}"
        for opt in $(sed -n 's/^options //p' <<<"${facts[$c]}"); do
            if [ -n "${shared[$opt]:-}" ] && [ -z "${own[$opt]:-}" ]; then
                echo "    \"$c $opt\") echo \"${shared[$opt]}\" ;;"
            fi
        done
        unset own
        if grep -q '^options.* --method\b' <<<"${facts[$c]}"; then
            echo "    \"$c -m\" | \"$c --method\") echo \"$methods\" ;;"
        fi
    done
    echo "    *) return 1 ;;"
    echo "    esac"
    echo "}"
    echo
    echo "_isosurf_options() { # CMD"
    echo "    case \$1 in"
    for c in $commands; do
        opts=$("$cli" help "$c" | page_facts | sed -n 's/^options //p' | tr ' ' '\n' | sort | tr '\n' ' ')
        echo "    $c) echo \"${opts% }\" ;;"
    done
    echo "    esac"
    echo "}"
    echo
    echo "_isosurf_fields() { # CMD: the gen: names, for the commands that read an INPUT"
    echo "    case \$1 in"
    for c in $commands; do
        fields=$("$cli" help "$c" | page_facts | sed -n 's/^fields //p')
        if [ -n "$fields" ] && "$cli" help "$c" | grep -q 'gen:NAME'; then
            echo "    $c) echo \"$fields\" ;;"
        fi
    done
    echo "    *) return 1 ;;"
    echo "    esac"
    echo "}"
    echo
    cat <<EOF
_isosurf() {
    # The words up to the cursor, split on blanks only (so gen:NAME is one word).
    local line=\${COMP_LINE:0:\$COMP_POINT} words cur prev cmd list
    read -ra words <<<"\$line"
    [[ \$line == *[[:blank:]] || -z \$line ]] && words+=("")
    cur=\${words[\${#words[@]}-1]}
    prev=\${words[\${#words[@]}-2]:-}
    COMPREPLY=()
    if [ \${#words[@]} -le 2 ]; then
        COMPREPLY=(\$(compgen -W "$(echo $commands) help --help --version" -- "\$cur"))
        return 0
    fi
    cmd=\${words[1]}
    if [ "\$cmd" = help ]; then
        [ \${#words[@]} -eq 3 ] && COMPREPLY=(\$(compgen -W "$(echo $commands)" -- "\$cur"))
        return 0
    fi
    _isosurf_options "\$cmd" >/dev/null || return 0
    if list=\$(_isosurf_values "\$cmd" "\$prev"); then
        COMPREPLY=(\$(compgen -W "\$list" -- "\$cur"))
    elif [[ \$cur == -* ]]; then
        COMPREPLY=(\$(compgen -W "\$(_isosurf_options "\$cmd")" -- "\$cur"))
    else
        if list=\$(_isosurf_fields "\$cmd") && [[ gen: == "\$cur"* || \$cur == gen:* ]]; then
            local f
            for f in \$list; do
                [[ gen:\$f == "\$cur"* ]] && COMPREPLY+=("gen:\$f")
            done
        fi
        COMPREPLY+=(\$(compgen -f -- "\$cur"))
        # Readline replaces only the part after the last ':' of COMP_WORDBREAKS.
        if [[ \$cur == *:* && \$COMP_WORDBREAKS == *:* ]]; then
            local i strip=\${cur%"\${cur##*:}"}
            for i in "\${!COMPREPLY[@]}"; do COMPREPLY[i]=\${COMPREPLY[i]#"\$strip"}; done
        fi
    fi
    return 0
}
complete -o filenames -F _isosurf isosurf
EOF
} >"$out.tmp"
mv "$out.tmp" "$out"
