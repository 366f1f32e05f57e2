#!/usr/bin/env bash
# Copies the screenshots the user guide shows from build/screenshots (written by the GUI tests:
# run packaging/test.sh first, with ../shared/data for the vhf-knee ones) into docs/images.
# BUILD_DIR overrides the build folder (build/).
set -euo pipefail
cd "$(dirname "$0")/.."
for name in $(grep -oh 'images/[a-z0-9-]*\.png' docs/user-guide.md README.md | sed 's|.*images/||' | sort -u); do
  cp "${BUILD_DIR:-build}/screenshots/$name" "docs/images/$name"
done
echo "guide-screenshots: $(ls docs/images | wc -l) images in docs/images"
