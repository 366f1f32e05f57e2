#!/usr/bin/env bash
# The README's second command: installs what is missing, builds, and runs every test (CTest).
# Tests labelled realdata use ../shared/data and skip, saying so, when it is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
packaging/install-deps.sh test
packaging/build.sh
cd build
ctest --output-on-failure -j "$(nproc)"
