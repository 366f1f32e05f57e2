#!/usr/bin/env bash
# The README's first command: installs what is missing, builds, and runs OsteoMesh on the bundled
# phantom scan. Until the workstation GUI lands this is the headless pipeline: it writes the phantom
# (a lower-leg CT with its ground truth), segments the tibia and prints the report.
set -euo pipefail
cd "$(dirname "$0")/.."
packaging/install-deps.sh build
packaging/build.sh
out=build/phantom
build/app/osteomesh-cli phantom --out "$out"
build/app/osteomesh-cli info "$out/phantom.nii.gz"
build/app/osteomesh-cli run "$out/phantom-recipe.json" --truth "$out/phantom-truth.nii.gz" --report "$out/report.json"
echo "report: $out/report.json"
