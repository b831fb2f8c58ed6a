#!/usr/bin/env bash
# Set-up command 1 of 2 (README): on a fresh Debian 12 machine, install the dependencies, build areagraph
# (Release, into build/) and run it on the embedded default map (maps/office), writing into out/office/.
# Environment: AG_JOBS (parallel build jobs, default: all cores).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${AG_JOBS:-$(nproc)}"

echo "== installing Debian packages (scripts/install-deps.sh)"
scripts/install-deps.sh

echo "== configuring and building (Release, build/)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$jobs" --target areagraph

echo "== running: build/src/cli/areagraph run -o out/office"
build/src/cli/areagraph run -o out/office

echo
echo "Done. Outputs of the default map are in out/office/:"
ls -1 out/office | sed 's/^/  /'
echo "Run it on your own map:  build/src/cli/areagraph run path/to/map.yaml   (writes out/<map name>/)"
