#!/usr/bin/env bash
# A mapped input rewritten in place by another process while it is extracted
# (issue 34: the count pass and the emit pass then see other data, and pass 2
# used to write past the mesh pass 1 sized: ASan's heap-buffer-overflow in
# mt). A writer overwrites the samples of t.npy (npy: its samples are mapped, 64-byte aligned), alternately a noise field's
# and a gyroid's (same header, same size, never truncated), for as long as
# the extraction runs. Each method must then exit 0 (every read saw one
# consistent state) or 1 with "t.npy: extract: the volume changed while it
# was read" and no output; never crash (run under ISOSURF_SANITIZE too). The
# exact message itself is checked deterministically in test_extract_changing.c.
# Usage: bash test_rewritten_input.sh PATH_TO_ISOSURF TMPDIR
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
run field gyroid:128 -o "$T/g.npy" -q
expect_rc 0 "field gyroid:128"
run field noise:128 -o "$T/n.npy" -q
expect_rc 0 "field noise:128"
if ! cmp -s <(head -c 128 "$T/g.npy") <(head -c 128 "$T/n.npy"); then
    fail "the two fields' headers differ: the rewrite would change the header"
fi
changed=0
for m in mt mc mc33 sn dc mdc; do
    cp "$T/g.npy" "$T/t.npy"
    (
        while [ ! -e "$T/stop" ]; do
            dd if="$T/n.npy" of="$T/t.npy" bs=1M conv=notrunc status=none
            dd if="$T/g.npy" of="$T/t.npy" bs=1M conv=notrunc status=none
        done
    ) &
    writer=$!
    run extract "$T/t.npy" -l 0 -m "$m" --threads 2 -o "$T/t.ply" -q
    touch "$T/stop"
    wait "$writer"
    rm -f "$T/stop"
    if [ "$rc" -eq 0 ]; then
        pass
        rm -f "$T/t.ply"
        continue
    fi
    expect_rc 1 "-m $m, rewritten"
    grep_err "-m $m, rewritten" "^isosurf: $T/t.npy: extract: the volume changed while it was read"
    no_file "$T/t.ply" "-m $m, rewritten"
    changed=$((changed + 1))
done
# The writer rewrites the whole file many times during each extraction: at
# least one of them must have seen the change.
if [ "$changed" -ge 1 ]; then pass; else fail "no extraction saw the rewrite"; fi
no_temp_files "$T"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
