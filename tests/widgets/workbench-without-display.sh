#!/bin/sh
# Runs `mtp-workbench OPTION` with no display at all and checks that it exits 0 and that its
# output (joined into one line) matches the extended regular expression PATTERN.
#   workbench-without-display.sh BINARY OPTION PATTERN
set -u
out=$(env -u DISPLAY -u WAYLAND_DISPLAY -u QT_QPA_PLATFORM "$1" "$2" 2>&1)
status=$?
printf '%s\n' "$out"
if [ "$status" -ne 0 ]; then
  echo "FAIL: '$1 $2' exited with status $status without a display" >&2
  exit 1
fi
if ! printf '%s\n' "$out" | tr '\n' ' ' | grep -Eq "$3"; then
  echo "FAIL: the output of '$1 $2' does not match: $3" >&2
  exit 1
fi
