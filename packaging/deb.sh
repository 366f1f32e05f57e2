#!/usr/bin/env bash
# Builds the Debian package: build/osteomesh_<version>_amd64.deb (installs what is missing first).
set -euo pipefail
cd "$(dirname "$0")/.."
packaging/install-deps.sh build
packaging/build.sh
(cd build && cpack -G DEB)
ls build/osteomesh_*.deb
