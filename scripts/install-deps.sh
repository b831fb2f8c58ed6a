#!/usr/bin/env bash
# Installs the Debian 12 packages areagraph needs to build, test and render.
# Usage: scripts/install-deps.sh [--with-browser] [--with-slurm]
#   --with-browser  what the test suite needs beyond the build (scripts/test.sh passes it): headless Chromium for
#                   the gallery tests, and Slurm (implies --with-slurm)
#   --with-slurm    slurm-wlm and munge: the Slurm e2e test starts a single-node cluster from them (as root)
set -euo pipefail
pkgs=(build-essential cmake pkg-config clang clang-format libclang-rt-14-dev
      libcgal-dev libgmp-dev libmpfr-dev libboost-dev
      libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev
      libcairo2-dev libpango1.0-dev libpng-dev fonts-dejavu-core
      libgeos-dev libspng-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libpugixml-dev libtbb-dev
      libkainjow-mustache-dev     # mustache templates of report.html and the gallery (header-only)
      libgtest-dev libgmock-dev libbenchmark-dev
      gdal-bin                    # the export e2e test checks the GeoJSON's extent with ogrinfo
      graphviz python3-networkx)  # the export e2e test reads the .dot / .graphml exports with them
for arg in "$@"; do
  case "$arg" in
    --with-browser) pkgs+=(chromium slurm-wlm munge) ;;
    --with-slurm) pkgs+=(slurm-wlm munge) ;;
    *) echo "error: install-deps.sh: unknown option '$arg' (--with-browser, --with-slurm)" >&2; exit 2 ;;
  esac
done
missing=()
for p in "${pkgs[@]}"; do dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" || missing+=("$p"); done
if ((${#missing[@]})); then
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
