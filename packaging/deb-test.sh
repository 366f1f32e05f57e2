#!/usr/bin/env bash
# The Debian package, tested from a clean prefix: builds it with CPack, unpacks it with dpkg-deb -x,
# runs the unpacked osteomesh-cli (its presets and tetgen worker from the package) through the
# phantom pipeline to a deck, and validates the desktop entry, the MIME type and the man page.
# usage: packaging/deb-test.sh BUILD_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
(cd "$build" && cpack -G DEB >/dev/null)
deb=$(ls "$build"/osteomesh_*_amd64.deb)
root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT
dpkg-deb -x "$deb" "$root"
# Every package the Depends field names exists in Debian (and is installed here).
depends=$(dpkg-deb -f "$deb" Depends)
for p in $(echo "$depends" | tr ',' '\n' | sed 's/(.*)//; s/|.*//; s/ //g'); do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || { echo "Depends names $p, not installed"; exit 1; }
done
cli="$root/usr/bin/osteomesh-cli"
test -x "$root/usr/bin/osteomesh"
"$cli" presets | grep -q tibia
test -f "$root/usr/share/osteomesh/presets/tibia.json"
work="$root/work"
"$cli" phantom --out "$work" >/dev/null
"$cli" info "$work/phantom.nii.gz" | grep -q "Rows"
"$cli" run "$work/phantom-recipe.json" --report "$work/report.json" >/dev/null
"$cli" mesh "$work/phantom-labels.nii.gz" --out "$work/mesh" --label 6 --tet-size 6 --formats inp,stl >/dev/null
grep -q "TYPE=C3D4" "$work/mesh/tibia.inp"
desktop-file-validate "$root/usr/share/applications/osteomesh.desktop"
test -f "$root/usr/share/icons/hicolor/scalable/apps/osteomesh.svg"
grep -q 'type="application/x-osteomesh-project"' "$root/usr/share/mime/packages/osteomesh.xml"
gzip -t "$root/usr/share/man/man1/osteomesh-cli.1.gz"
man -l "$root/usr/share/man/man1/osteomesh-cli.1.gz" 2>&1 >/dev/null | { ! grep -q .; }
echo "deb-test: $(basename "$deb") installs, runs the phantom pipeline to a deck, and its desktop entry validates"
