#!/usr/bin/env bash
# The README's first command: installs what is missing, builds, and opens the OsteoMesh workstation
# on the bundled phantom scan (a procedural lower-leg CT). Pass a scan or project path to open that instead.
set -euo pipefail
cd "$(dirname "$0")/.."
packaging/install-deps.sh build
packaging/build.sh
exec build/app/osteomesh "${@:---phantom}"
