#!/usr/bin/env bash
# Segmentation benchmark: `areagraph run --export none` and `areagraph eval` on every map set that is present.
# Usage: scripts/seg_bench.sh [BIN] [-- extra run args...]
#   BIN defaults to build/src/cli/areagraph. Environment:
#   AG_JOBS=N        maps run in parallel (xargs -P, default 2)
#   AG_GENSET=DIR    generated set: DIR/NAME.yaml with DIR/NAME_gt.png and DIR/NAME_gt.json (skipped if unset)
#   AG_BENCH_OUT=DIR output folder (default out/seg_bench)
# Sets (each skipped with a message when its folder is absent):
#   bormann_plain, bormann_furnished  ../shared/maps/bormann (furnished: with the recall cap of the map's free cells)
#   areagraph                         ../shared/maps/areagraph input/NAME.png, gt/NAME.png (colour ground truth)
#   generated                         $AG_GENSET, with the corridor kind score
#   ros                               ../shared/maps/ros/*.yaml (no ground truth: time, areas, passages)
# Writes per-map lines into OUT/SET.txt (ending with the set's summary line) and prints one summary line per set,
# also kept in OUT/summary.txt.
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${1:-build/src/cli/areagraph}"
shift || true
[[ "${1:-}" == "--" ]] && shift
if [[ ! -x "$bin" ]]; then
    echo "error: seg_bench: $bin: not an executable (build first or pass BIN)" >&2
    exit 2
fi
out="${AG_BENCH_OUT:-out/seg_bench}"
jobs="${AG_JOBS:-2}"
shared="../shared/maps"
mkdir -p "$out"
printf '%s\n' "$@" >"$out/.run_args"
[[ $# -eq 0 ]] && : >"$out/.run_args"
export AG_BENCH_BIN="$bin" AG_BENCH_DIR="$out"

# One job: TAB-separated fields SET NAME MAP GT [EVAL ARGS...]; GT "-" means no ground truth. "@RUN@" in an eval
# argument stands for the run's output folder. Writes OUT/SET/NAME.res: one line of key=value fields.
bench_job() {
    local IFS=$'\t'
    local -a f
    read -r -a f <<<"$1"
    local set="${f[0]}" name="${f[1]}" map="${f[2]}" gt="${f[3]}"
    local -a evalArgs=("${f[@]:4}")
    local dir="$AG_BENCH_DIR/$set/$name"
    local -a runArgs=()
    mapfile -t runArgs <"$AG_BENCH_DIR/.run_args"
    local t0 t1 rc=0
    t0=$(date +%s%N)
    "$AG_BENCH_BIN" run "$map" -o "$dir" --export none "${runArgs[@]}" >"$dir.log" 2>&1 || rc=$?
    t1=$(date +%s%N)
    local wall
    wall=$(awk -v a="$t0" -v b="$t1" 'BEGIN {printf "%.3f", (b - a) / 1e9}')
    if [[ $rc -ne 0 ]]; then
        echo "name=$name status=run_failed exit=$rc wall_s=$wall" >"$dir.res"
        return 0
    fi
    if [[ "$gt" == "-" ]]; then
        # counts.areas / counts.passages and the narrowest door passage's width_m of areagraph.json (one key a line;
        # a contact passage's width_m is the length of a shared border, not a door's width).
        awk -v name="$name" -v wall="$wall" '
            /^ "counts": \{/ {inCounts = 1; next}
            inCounts && /^ \}/ {inCounts = 0}
            inCounts && /^  "areas":/ {gsub(/[ ,]/, "", $2); areas = $2}
            inCounts && /^  "passages":/ {gsub(/[ ,]/, "", $2); passages = $2}
            /^ *"kind": "(door|contact)"/ {kind = $2}
            /^ *"width_m":/ {v = $2; gsub(/[ ,]/, "", v); v += 0; if (kind !~ /contact/ && (n == 0 || v < narrow)) narrow = v; if (kind !~ /contact/) n++; kind = ""}
            END {printf "name=%s status=ok wall_s=%s areas=%s passages=%s narrowest_passage_m=%s\n",
                 name, wall, areas, passages, n ? sprintf("%.3f", narrow) : "n/a"}' "$dir/areagraph.json" >"$dir.res"
        return 0
    fi
    local -a args=()
    local a
    for a in "${evalArgs[@]}"; do
        args+=("${a//@RUN@/$dir}")
    done
    rc=0
    "$AG_BENCH_BIN" eval "$gt" "$dir/labels.png" "${args[@]}" >"$dir.eval" 2>>"$dir.log" || rc=$?
    if [[ $rc -ne 0 ]]; then
        echo "name=$name status=eval_failed exit=$rc wall_s=$wall" >"$dir.res"
        return 0
    fi
    awk -v name="$name" -v wall="$wall" '{s = s " " $1 "=" $2} END {print "name=" name " status=ok wall_s=" wall s}' \
        "$dir.eval" >"$dir.res"
}
export -f bench_job

# Runs the TAB-separated job lines of file $2 for set $1 in parallel, then writes OUT/$1.txt and its summary line.
run_set() {
    local set="$1" list="$2"
    rm -rf "${out:?}/$set"
    mkdir -p "$out/$set"
    if [[ ! -s "$list" ]]; then
        echo "skipped $set: no maps found"
        return 0
    fi
    # shellcheck disable=SC2016 # $1 is expanded by the inner bash
    tr '\n' '\0' <"$list" | xargs -0 -n 1 -P "$jobs" bash -c 'bench_job "$1"' _
    local -a res=()
    local name
    while IFS=$'\t' read -r _ name _; do
        res+=("$out/$set/$name.res")
    done <"$list"
    local skipped=0
    [[ -s "$list.skipped" ]] && skipped=$(wc -l <"$list.skipped")
    awk -v set="$set" -v logdir="$out/$set" -v skipped="$skipped" '
        function val(k) { return (k in f) ? f[k] : "" }
        function has(k) { return (k in f) && f[k] != "n/a" }
        {
            delete f
            for (i = 1; i <= NF; i++) { p = index($i, "="); f[substr($i, 1, p - 1)] = substr($i, p + 1) }
            maps++
            w = val("wall_s") + 0
            if (w > slow) { slow = w; slowName = val("name") }
            if (val("status") != "ok") {
                failed++
                printf "%-40s %s (exit %s, see %s/%s.log)\n", val("name"), toupper(val("status")), val("exit"), logdir, val("name")
                next
            }
            ok++
            if (!("recall_per_room" in f)) {
                noGt = 1
                printf "%-40s %7.2f s  %4d areas %4d passages  narrowest passage %s m\n", val("name"), w,
                       val("areas"), val("passages"), val("narrowest_passage_m")
                areas += val("areas"); passages += val("passages")
                if (has("narrowest_passage_m") && (narrowN == 0 || val("narrowest_passage_m") + 0 < narrow)) {
                    narrow = val("narrowest_passage_m") + 0; narrowName = val("name")
                }
                if (has("narrowest_passage_m")) narrowN++
                next
            }
            line = sprintf("%-40s %7.2f s  room R %.3f P %.3f | px R %.3f P %.3f | F1 %.3f (%d/%d rooms, %d segments)",
                           val("name"), w, val("recall_per_room"), val("precision_per_room"), val("recall_pixel"),
                           val("precision_pixel"), val("room_f1"), val("matched_rooms"), val("gt_rooms"), val("segments"))
            rr += val("recall_per_room"); pr += val("precision_per_room")
            rp += val("recall_pixel"); pp += val("precision_pixel"); f1 += val("room_f1")
            if ("recall_cap_pixel" in f) {
                capN++
                cap += val("recall_cap_pixel"); capRoom += val("recall_cap_per_room"); ofCap += val("recall_pixel_of_cap")
                line = line sprintf(" | cap px %.3f room %.3f, px R/cap %.3f", val("recall_cap_pixel"),
                                    val("recall_cap_per_room"), val("recall_pixel_of_cap"))
            }
            if ("gt_corridors" in f) {
                kindN++
                corr += val("gt_corridors"); right += val("corridors_right"); asCorr += val("rooms_as_corridor")
                line = line sprintf(" | corridors right %d/%d, rooms as corridor %d", val("corridors_right"),
                                    val("gt_corridors"), val("rooms_as_corridor"))
            }
            print line
        }
        END {
            s = sprintf("%s: %d maps", set, maps)
            if (failed) s = s sprintf(" (%d failed)", failed)
            if (skipped) s = s sprintf(" (%d skipped)", skipped)
            if (ok && !noGt) {
                s = s sprintf(" | per-room recall %.3f precision %.3f | pixel recall %.3f precision %.3f | room F1 %.3f",
                              rr / ok, pr / ok, rp / ok, pp / ok, f1 / ok)
                if (capN) s = s sprintf(" | cap: pixel %.3f per-room %.3f, pixel recall / cap %.3f",
                                       cap / capN, capRoom / capN, ofCap / capN)
                if (kindN) s = s sprintf(" | corridors right %d/%d (%s), rooms as corridor %d", right, corr,
                                        corr ? sprintf("%.3f", right / corr) : "n/a", asCorr)
            } else if (ok) {
                s = s sprintf(" | %d areas, %d passages in all | narrowest passage %s", areas, passages,
                              narrowN ? sprintf("%.3f m (%s)", narrow, narrowName) : "n/a")
            }
            s = s sprintf(" | slowest run %.2f s (%s)", slow, slowName)
            print s
        }' "${res[@]}" >"$out/$set.txt.tmp"
    { [[ -s "$list.skipped" ]] && cat "$list.skipped"; cat "$out/$set.txt.tmp"; } >"$out/$set.txt"
    rm -f "$out/$set.txt.tmp"
    tail -n 1 "$out/$set.txt"
}

# Width and height of a PNG from its IHDR chunk (bytes 16..23), or "?" if it is not a PNG.
png_size() {
    local -a b
    read -r -a b <<<"$(od -An -tu1 -j16 -N8 "$1" 2>/dev/null | tr -s ' \n' '  ')"
    if [[ ${#b[@]} -ne 8 ]]; then
        echo "?"
        return
    fi
    echo "$(((b[0] << 24) | (b[1] << 16) | (b[2] << 8) | b[3])) x $(((b[4] << 24) | (b[5] << 16) | (b[6] << 8) | b[7]))"
}

summary="$out/summary.txt"
: >"$summary"
lists="$out/.lists"
mkdir -p "$lists"

# (a) Bormann benchmark maps: plain and furnished, the same ground truth.
dir="$shared/bormann"
if [[ -d "$dir" ]]; then
    : >"$lists/plain"
    : >"$lists/furnished"
    for gt in "$dir"/*_gt.png; do
        base="$(basename "$gt" _gt.png)"
        furn="$dir/${base}_furnitures.png"
        [[ -f "$furn" ]] || furn="$dir/${base%_scan}_furnitures.png"
        [[ -f "$dir/$base.png" ]] && printf '%s\t%s\t%s\t%s\n' bormann_plain "$base" "$dir/$base.png" "$gt" >>"$lists/plain"
        [[ -f "$furn" ]] && printf '%s\t%s\t%s\t%s\t%s\t%s\n' bormann_furnished "$(basename "$furn" .png)" "$furn" "$gt" \
            --cap "$furn" >>"$lists/furnished"
    done
    run_set bormann_plain "$lists/plain" | tee -a "$summary"
    run_set bormann_furnished "$lists/furnished" | tee -a "$summary"
else
    echo "skipped bormann: $dir not present" | tee -a "$summary"
fi

# (b) The Area Graph authors' maps: colour ground truth, one flat colour per room. The cap shows how much of the
# hand-drawn room space lies on free cells.
dir="$shared/areagraph"
if [[ -d "$dir/input" && -d "$dir/gt" ]]; then
    : >"$lists/areagraph"
    : >"$lists/areagraph.skipped"
    for map in "$dir"/input/*.png; do
        name="$(basename "$map" .png)"
        gt="$dir/gt/$name.png"
        if [[ ! -f "$gt" ]]; then
            echo "skipped $name: no gt/$name.png" | tee -a "$lists/areagraph.skipped" >&2
            continue
        fi
        ms="$(png_size "$map")"
        gs="$(png_size "$gt")"
        if [[ "$ms" != "$gs" ]]; then
            echo "skipped $name: its ground truth ($gs) does not align with the map ($ms)" |
                tee -a "$lists/areagraph.skipped" >&2
            continue
        fi
        printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' areagraph "$name" "$map" "$gt" --gt-format colour --cap "$map" \
            >>"$lists/areagraph"
    done
    run_set areagraph "$lists/areagraph" | tee -a "$summary"
else
    echo "skipped areagraph: $dir/input or $dir/gt not present" | tee -a "$summary"
fi

# (c) A generated set with room kinds.
if [[ -z "${AG_GENSET:-}" ]]; then
    echo "skipped generated: AG_GENSET not set" | tee -a "$summary"
elif [[ ! -d "$AG_GENSET" ]]; then
    echo "skipped generated: AG_GENSET=$AG_GENSET not present" | tee -a "$summary"
else
    : >"$lists/generated"
    : >"$lists/generated.skipped"
    for gtj in "$AG_GENSET"/*_gt.json; do
        [[ -e "$gtj" ]] || continue
        name="$(basename "$gtj" _gt.json)"
        if [[ ! -f "$AG_GENSET/$name.yaml" || ! -f "$AG_GENSET/${name}_gt.png" ]]; then
            echo "skipped $name: $name.yaml or ${name}_gt.png missing" | tee -a "$lists/generated.skipped" >&2
            continue
        fi
        printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' generated "$name" "$AG_GENSET/$name.yaml" \
            "$AG_GENSET/${name}_gt.png" --cap "$AG_GENSET/$name.yaml" --gt-kinds "$gtj" --areas "@RUN@/areagraph.json" \
            >>"$lists/generated"
    done
    run_set generated "$lists/generated" | tee -a "$summary"
fi

# (d) ROS maps without ground truth.
dir="$shared/ros"
if [[ -d "$dir" ]]; then
    : >"$lists/ros"
    for map in "$dir"/*.yaml; do
        [[ -e "$map" ]] || continue
        printf '%s\t%s\t%s\t%s\n' ros "$(basename "$map" .yaml)" "$map" - >>"$lists/ros"
    done
    run_set ros "$lists/ros" | tee -a "$summary"
else
    echo "skipped ros: $dir not present" | tee -a "$summary"
fi
