#!/usr/bin/env bash
# The README's second command: installs what is missing, builds, runs every test (CTest), then the
# core tests again under AddressSanitizer and UBSan (packaging/sanitize.sh).
# Tests labelled realdata use ../shared/data and skip, saying so, when it is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
packaging/install-deps.sh test
packaging/build.sh
(cd build && ctest --output-on-failure -j "$(nproc)")
packaging/sanitize.sh
