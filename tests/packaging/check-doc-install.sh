#!/bin/sh
# Usage: check-doc-install.sh CMAKE BUILD_DIR VERSION [MTP]
# Installs the "doc" component into a temporary prefix and checks the Debian documentation:
# share/doc/mtp-workbench/{copyright,changelog.gz} (gzip intact, first entry of VERSION), the man
# pages mtp.1.gz and mtp-workbench.1.gz (rendered by man without a warning), and that mtp(1)
# names every subcommand `MTP --help` lists. Exit 0 when all hold; each failure says what.
set -u
cmake=$1 build=$2 version=$3 mtp=${4:-}
prefix=$(mktemp -d) || exit 1
trap 'rm -rf "$prefix"' EXIT
fail=0
err() { echo "FAIL: $*"; fail=1; }
"$cmake" --install "$build" --prefix "$prefix" --component doc >/dev/null || { echo "FAIL: cmake --install"; exit 1; }
doc=$prefix/share/doc/mtp-workbench
man1=$prefix/share/man/man1
[ -s "$doc/copyright" ] || err "no $doc/copyright"
grep -q '^Format: https://www.debian.org/doc/packaging-manuals/copyright-format/1.0/' "$doc/copyright" 2>/dev/null ||
  err "copyright is not in the machine-readable format"
gzip -t "$doc/changelog.gz" 2>/dev/null || err "changelog.gz missing or not gzip"
head=$(gzip -dc "$doc/changelog.gz" 2>/dev/null | head -n 1)
case $head in
  "mtp-workbench ($version) "*) ;;
  *) err "changelog's first entry is '$head', not version $version" ;;
esac
for page in mtp mtp-workbench; do
  f=$man1/$page.1.gz
  gzip -t "$f" 2>/dev/null || { err "no man page $f"; continue; }
  warnings=$(LC_ALL=C.UTF-8 MANWIDTH=80 man --warnings -l "$f" 2>&1 >/dev/null)
  [ -z "$warnings" ] || err "man --warnings -l $page.1.gz: $warnings"
  LC_ALL=C.UTF-8 MANWIDTH=80 man -l "$f" 2>/dev/null | grep -q '^NAME' || err "$page.1.gz renders no NAME section"
done
if [ -n "$mtp" ] && [ -f "$man1/mtp.1.gz" ]; then
  text=$(gzip -dc "$man1/mtp.1.gz")
  for cmd in $("$mtp" --help | sed -n '/^Subcommands:/,$p' | awk 'NR > 1 && NF { print $1 }'); do
    cmdEsc=$(printf '%s' "$cmd" | sed 's/-/\\\\-/g')
    printf '%s\n' "$text" | grep -q "^\\.B $cmdEsc\$" || err "mtp.1 does not describe the subcommand '$cmd'"
  done
fi
[ $fail -eq 0 ] && echo "ok: copyright, changelog.gz, mtp.1.gz, mtp-workbench.1.gz in $prefix"
exit $fail
