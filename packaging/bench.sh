#!/usr/bin/env bash
# Builds OsteoMesh and runs the benchmarks side by side with ParaView, tetgen and gmsh.
# Debian 12's python3-paraview conflicts with libvtk9-dev (installing one removes the other), so the
# build comes first, then ParaView is installed for the run, then the build packages are restored.
set -euo pipefail
cd "$(dirname "$0")/.."
sudo=""; [ "$(id -u)" -ne 0 ] && sudo=sudo
DEBIAN_FRONTEND=noninteractive $sudo apt-get remove -y -qq python3-paraview paraview >/dev/null
packaging/install-deps.sh test
packaging/build.sh
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq python3-paraview >/dev/null
build/tests/bench/segment_bench "$@" || true
build/tests/bench/mesh_bench || true
build/tests/bench/neck_clicks_bench || true
xvfb-run -a -s "-screen 0 1600x1200x24" build/tests/bench/gui_bench || true
xvfb-run -a -s "-screen 0 1600x1200x24" build/tests/bench/segmentation_bench || true
xvfb-run -a -s "-screen 0 1600x1200x24" build/tests/bench/mesh_gui_bench || true
DEBIAN_FRONTEND=noninteractive $sudo apt-get remove -y -qq python3-paraview paraview >/dev/null
packaging/install-deps.sh test
