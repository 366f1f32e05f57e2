#!/usr/bin/env bash
# Installs the Debian 12 packages OsteoMesh needs to build, run and test; skips what is present.
# usage: packaging/install-deps.sh [build|test]   (test adds the solver and reader tools the tests run)
set -euo pipefail
mode=${1:-test}
build=(cmake ninja-build g++ ccache pkg-config git
       libinsighttoolkit5-dev libvtk9-dev libgdcm-dev
       qt6-base-dev libqt6opengl6-dev libgl-dev
       libtet1.5-dev libopenmesh-dev libgtest-dev nlohmann-json3-dev zlib1g-dev dpkg-dev)  # dpkg-dev: the .deb's Depends
run=(xvfb xauth libgl1-mesa-dri fonts-dejavu-core libqt6svg6)  # software GL (llvmpipe), a UI font, SVG icons
test=(calculix-ccx gmsh tetgen python3-meshio python3-numpy bc desktop-file-utils clang libclang-rt-14-dev  # clang: the fuzzers
      munge slurmd slurmctld slurm-client)  # a single-node SLURM for the cohort test
wanted=("${build[@]}" "${run[@]}")
[ "$mode" = test ] && wanted+=("${test[@]}")
missing=()
for p in "${wanted[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && { echo "install-deps: all ${#wanted[@]} packages present"; exit 0; }
echo "install-deps: installing ${missing[*]}"
sudo=""; [ "$(id -u)" -ne 0 ] && sudo=sudo
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
