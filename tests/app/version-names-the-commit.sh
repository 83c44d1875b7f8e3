#!/bin/sh
# `BINARY --version` names the commit of the source tree SOURCE_DIR it was built from (the hash is
# taken at build time, not when CMake configured: a configure-time hash went stale at the next
# commit). Outside a git checkout there is nothing to compare: the test passes with a note.
#   version-names-the-commit.sh BINARY SOURCE_DIR
set -u
head=$(git -C "$2" rev-parse --short=12 HEAD 2>/dev/null) || { echo "not a git checkout: nothing to compare"; exit 0; }
out=$(env -u DISPLAY -u WAYLAND_DISPLAY QT_QPA_PLATFORM=offscreen "$1" --version 2>&1)
printf '%s\n' "$out"
case "$out" in
*"$head"*) exit 0 ;;
*) echo "FAIL: '$1 --version' does not name HEAD ($head)" >&2; exit 1 ;;
esac
