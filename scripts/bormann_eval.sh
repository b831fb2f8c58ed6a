#!/usr/bin/env bash
# Scores `areagraph run` (default parameters unless given) on the Bormann benchmark maps with `areagraph eval`.
# Usage: scripts/bormann_eval.sh [BIN] [-- extra run args...]
#   BIN defaults to build/src/cli/areagraph; maps from ../shared/maps/bormann (skips with a message if absent).
# Prints one line per map and the per-room / pixel-weighted means for plain and furnished maps.
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${1:-build/src/cli/areagraph}"
shift || true
[[ "${1:-}" == "--" ]] && shift
dir="../shared/maps/bormann"
if [[ ! -d "$dir" ]]; then echo "skipped: $dir not present"; exit 0; fi
out="${AG_EVAL_OUT:-out/bormann_eval}"
mkdir -p "$out"
for gt in "$dir"/*_gt.png; do
    base="$(basename "$gt" _gt.png)"
    furn="$dir/${base}_furnitures.png"
    [[ -f "$furn" ]] || furn="$dir/${base%_scan}_furnitures.png"
    for map in "$dir/$base.png" "$furn"; do
        name="$(basename "$map" .png)"
        kind=plain
        [[ "$name" == *_furnitures ]] && kind=furnished
        if ! "$bin" run "$map" -o "$out/$name" --export none "$@" >"$out/$name.log" 2>&1; then
            echo "$kind $name FAILED (see $out/$name.log)"
            continue
        fi
        "$bin" eval "$gt" "$out/$name/labels.png" | awk -v k="$kind" -v n="$name" '
            {v[$1]=$2} END {printf "%s %s %s %s %s %s\n", k, n, v["recall_per_room"], v["precision_per_room"], v["recall_pixel"], v["precision_pixel"]}'
    done
done | tee "$out/scores.txt"
awk '{n[$1]++; r[$1]+=$3; p[$1]+=$4; rp[$1]+=$5; pp[$1]+=$6}
     END {for (k in n) printf "%-9s %2d maps: per-room recall %.3f precision %.3f | pixel-weighted recall %.3f precision %.3f\n",
          k, n[k], r[k]/n[k], p[k]/n[k], rp[k]/n[k], pp[k]/n[k]}' "$out/scores.txt"
