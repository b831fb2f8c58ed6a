#!/usr/bin/env bash
# Scores `areagraph run` (default parameters unless given) on the Bormann benchmark maps with `areagraph eval`.
# Usage: scripts/bormann_eval.sh [BIN] [-- extra run args...]
#   BIN defaults to build/src/cli/areagraph; maps from ../shared/maps/bormann (skips with a message if absent).
# Prints one line per map (kind, name, per-room recall and precision, pixel recall and precision, room F1, and for
# furnished maps the recall cap of the map's free cells: pixel, per room, pixel recall as a share of the cap) and
# the means for plain and furnished maps. scripts/seg_bench.sh runs this and more sets in parallel.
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
        cap=()
        if [[ "$name" == *_furnitures ]]; then
            kind=furnished
            cap=(--cap "$map")
        fi
        if ! "$bin" run "$map" -o "$out/$name" --export none "$@" >"$out/$name.log" 2>&1; then
            echo "$kind $name FAILED (see $out/$name.log)"
            continue
        fi
        "$bin" eval "$gt" "$out/$name/labels.png" "${cap[@]}" | awk -v k="$kind" -v n="$name" '
            {v[$1]=$2}
            END {
                printf "%s %s %s %s %s %s %s", k, n, v["recall_per_room"], v["precision_per_room"], v["recall_pixel"],
                       v["precision_pixel"], v["room_f1"]
                if ("recall_cap_pixel" in v)
                    printf " %s %s %s", v["recall_cap_pixel"], v["recall_cap_per_room"], v["recall_pixel_of_cap"]
                printf "\n"
            }'
    done
done | tee "$out/scores.txt"
awk '$3 != "FAILED" {n[$1]++; r[$1]+=$3; p[$1]+=$4; rp[$1]+=$5; pp[$1]+=$6; f1[$1]+=$7
                     if (NF >= 10) {c[$1]++; cp[$1]+=$8; cr[$1]+=$9; oc[$1]+=$10}}
     END {for (k in n) {
              printf "%-9s %2d maps: per-room recall %.3f precision %.3f | pixel-weighted recall %.3f precision %.3f | room F1 %.3f",
                     k, n[k], r[k]/n[k], p[k]/n[k], rp[k]/n[k], pp[k]/n[k], f1[k]/n[k]
              if (c[k]) printf " | recall cap: pixel %.3f per-room %.3f, pixel recall / cap %.3f", cp[k]/c[k], cr[k]/c[k], oc[k]/c[k]
              printf "\n"}}' "$out/scores.txt"
