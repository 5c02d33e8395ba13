#!/usr/bin/env bash
# Output is never half-written: a write that fails (/dev/full: every write
# gives ENOSPC; a tiny tmpfs when this user may mount one) exits 1 with a
# message naming the output, leaves no file and no temporary file, and an
# existing output survives every failed run - a failed write, a failed
# extraction (memory limit) and a failed read - byte for byte.
# Usage: bash test_full_disk.sh PATH_TO_ISOSURF TMPDIR
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

if [ -c /dev/full ]; then
    # The format comes from the extension, so the device is reached through
    # symlinks with mesh and volume extensions.
    ln -s /dev/full "$T/full.ply"
    run extract gen:sphere:24 -l 0 -o "$T/full.ply"
    expect_rc 1 "extract to /dev/full"
    grep_err "/dev/full message" "full.ply: write failed: No space left on device"
    if [ -c /dev/full ]; then pass; else fail "/dev/full was replaced"; fi
    ln -s /dev/full "$T/full.nrrd"
    run field sphere:24 -o "$T/full.nrrd" --quiet
    expect_rc 1 "field to /dev/full"
    grep_err "field /dev/full message" "full.nrrd: write failed"
    ln -s /dev/full "$T/full.stl"
    run extract gen:torus:24 -o "$T/full.stl" --ascii -q
    expect_rc 1 "ascii stl to /dev/full"
    if [ -c /dev/full ]; then pass; else fail "/dev/full was replaced"; fi
    no_temp_files "$T"
    no_temp_files /dev
fi

# A 64 KiB tmpfs, where this user may mount one (root outside a locked-down
# container): the mesh does not fit, nothing is left behind.
mkdir -p "$T/small"
if mount -t tmpfs -o size=64k tmpfs "$T/small" 2>/dev/null; then
    run extract gen:gyroid:48 -l 0 -o "$T/small/g.ply"
    expect_rc 1 "full tmpfs"
    grep_err "full tmpfs message" "g.ply: write failed"
    no_file "$T/small/g.ply" "full tmpfs"
    if [ -z "$(ls -A "$T/small")" ]; then pass; else fail "full tmpfs left $(ls -A "$T/small")"; fi
    printf 'keep me\n' >"$T/small/keep.ply"
    run extract gen:gyroid:48 -l 0 -o "$T/small/keep.ply"
    expect_rc 1 "full tmpfs over an existing file"
    if [ "$(cat "$T/small/keep.ply")" = "keep me" ]; then pass; else fail "full tmpfs clobbered"; fi
    umount "$T/small"
else
    echo "note: cannot mount a tmpfs here; /dev/full covers the write errors"
fi

# An existing output survives failures at every stage.
run extract gen:sphere:16 -l 0 -o "$T/keep.ply" -q
cp "$T/keep.ply" "$T/keep.orig"
run extract gen:gyroid:64 -l 0 -o "$T/keep.ply" --max-memory 1500K
expect_rc 1 "extraction over the memory limit"
if cmp -s "$T/keep.ply" "$T/keep.orig"; then pass; else fail "memory-limit failure clobbered the output"; fi
printf 'NRRD0004\ntype: float\ndimension: 3\nsizes: 4 4 4\nendian: little\nencoding: raw\n\n1234' >"$T/short.nrrd"
run extract "$T/short.nrrd" -l 0 -o "$T/keep.ply"
expect_rc 1 "truncated input"
if cmp -s "$T/keep.ply" "$T/keep.orig"; then pass; else fail "read failure clobbered the output"; fi
no_temp_files "$T"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
