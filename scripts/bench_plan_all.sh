#!/usr/bin/env bash
# bench-plan (300 random pairs, seed 1) on every map in ../shared/maps (bormann, areagraph/input, ros): one line
# per map with voronoi / astar median and worst length against grid A*, fallbacks and the voronoi build time.
# Usage: scripts/bench_plan_all.sh AREAGRAPH_BINARY OUT_DIR [extra bench-plan flags, e.g. --set areas.contact_node_px=20]
set -euo pipefail
bin=$1
out=$2
shift 2
maps=${AG_SHARED_MAPS:-$(dirname "$0")/../../shared/maps}
mkdir -p "$out"
list=()
for f in "$maps"/bormann/*.png "$maps"/areagraph/input/*.png "$maps"/ros/*.yaml; do
  case $f in *_gt.png) continue ;; esac
  list+=("$f")
done
printf '%-44s %8s %8s %8s %8s %6s %6s %10s\n' map v_med v_worst a_med a_worst v_fb a_fb v_build_ms
for f in "${list[@]}"; do
  name=$(basename "${f%.*}")
  case $f in */areagraph/input/*) name="ag_$name" ;; esac
  "$bin" bench-plan "$f" --pairs 300 --seed 1 -o "$out/$name" "$@" > "$out/$name.log" 2>&1 || { echo "$name failed"; continue; }
  awk -v name="$name" '
    /^Passage Graph build:/ { for (i = 1; i <= NF; ++i) if ($i == "voronoi") vb = $(i + 1) }
    /^all pairs:/ { all = 1; next }
    /^long pairs/ { all = 0 }
    all && $1 == "astar" { am = $8; aw = $9; af = $3 }
    all && $1 == "voronoi" { vm = $8; vw = $9; vf = $3 }
    END { printf "%-44s %8s %8s %8s %8s %6s %6s %10s\n", name, vm, vw, am, aw, vf, af, vb }' "$out/$name.log"
done
