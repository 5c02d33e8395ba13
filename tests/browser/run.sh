#!/usr/bin/env bash
# run.sh - the ctests browser_view and browser_volume_view: checks the
# set-up, then runs test_view.js (node test_view.js PATH_TO_ISOSURF TMPDIR),
# or the script ISOSURF_BROWSER_TEST names (test_volume_view.js). It needs node,
# Debian's chromium and playwright-core (npm ci here), which
# scripts/setup-deps installs. A missing part fails the test when run as
# root (CI, where setup-deps has run), else skips it (exit 77) saying what
# is missing.
set -u
here=$(cd "$(dirname "$0")" && pwd)
chromium=${ISOSURF_CHROMIUM:-/usr/bin/chromium}
missing=()
command -v node >/dev/null || missing+=(node)
[ -x "$chromium" ] || missing+=("$chromium")
[ -f "$here/node_modules/playwright-core/package.json" ] ||
  missing+=("playwright-core (npm ci in tests/browser)")
if [ ${#missing[@]} -gt 0 ]; then
  msg="the browser viewer test needs ${missing[*]}: run scripts/setup-deps"
  if [ "$(id -u)" -eq 0 ]; then
    echo "FAIL: $msg" >&2
    exit 1
  fi
  echo "SKIP: $msg" >&2
  exit 77
fi
ISOSURF_CHROMIUM=$chromium exec node "$here/${ISOSURF_BROWSER_TEST:-test_view.js}" "$@"
