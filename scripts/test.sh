#!/usr/bin/env bash
# Set-up command 2 of 2 (README): install missing dependencies, build and run every test.
#   Format check (clang-format, .clang-format), then
#   Stage 1: Release build (gcc, warnings as errors) into build/, then ctest (unit, e2e, golden, browser).
#   Stage 2 (when AG_TEST_SANITIZE=1 or CI is set): clang build with AddressSanitizer + UndefinedBehavior-
#            Sanitizer and libFuzzer instrumentation into build-sanitize/, ctest again (unit, e2e, golden),
#            then every libFuzzer target in tests/fuzz for AG_FUZZ_SECONDS seconds each (default 60).
# Environment: AG_JOBS (parallel jobs, default: all cores), AG_TEST_SANITIZE, CI, AG_FUZZ_SECONDS, AG_FUZZ_SEED,
#              AG_CTEST_ARGS (extra ctest arguments, e.g. "-L unit").
set -euo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"
jobs="${AG_JOBS:-$(nproc)}"
sanitize=0
if [[ "${AG_TEST_SANITIZE:-0}" == "1" || -n "${CI:-}" ]]; then sanitize=1; fi
fuzz_seconds="${AG_FUZZ_SECONDS:-60}"
fuzz_seed="${AG_FUZZ_SEED:-1}"
# shellcheck disable=SC2206
ctest_extra=(${AG_CTEST_ARGS:-})
start=$SECONDS
stamp() { echo "== [$(((SECONDS - start) / 60)) min $(((SECONDS - start) % 60)) s] $*"; }
# Test failures are collected so every stage runs; a build failure stops at once.
failed=()
finish() {
    if ((${#failed[@]})); then
        stamp "FAILED: ${failed[*]}"
        exit 1
    fi
    stamp "done, all passed"
    exit 0
}

stamp "dependencies (scripts/install-deps.sh --with-browser)"
scripts/install-deps.sh --with-browser

stamp "format: clang-format --dry-run over src/ include/ tests/ (.clang-format)"
mapfile -t sources < <(find src include tests -name '*.cpp' -o -name '*.hpp' | sort)
clang-format --dry-run -Werror "${sources[@]}" || failed+=("clang-format")

stamp "stage 1: Release build (build/)"
# -Wno-error=restrict: GCC 12 reports false -Wrestrict positives inside std::string (GCC bug 105651); kept as a warning.
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DAG_WERROR=ON -DCMAKE_CXX_FLAGS="-Wno-error=restrict"
cmake --build build -j"$jobs"
stamp "stage 1: ctest"
ctest --test-dir build --output-on-failure -j"$jobs" --timeout 900 "${ctest_extra[@]}" || failed+=("ctest(Release)")

if [[ "$sanitize" != "1" ]]; then
    echo "(set AG_TEST_SANITIZE=1 for the sanitizer build and the fuzzers)"
    finish
fi

stamp "stage 2: ASan+UBSan build with fuzz targets (clang, build-sanitize/)"
# -O1 keeps the geometry tests fast enough under ASan while assertions stay on (Debug: no NDEBUG).
CC=clang CXX=clang++ cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-g -O1" \
    -DCMAKE_C_FLAGS_DEBUG="-g -O1" -DAG_SANITIZE="address;undefined" -DAG_BUILD_FUZZ=ON -DAG_BUILD_BENCH=OFF
cmake --build build-sanitize -j"$jobs"
stamp "stage 2: ctest under ASan+UBSan"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
ctest --test-dir build-sanitize --output-on-failure -j"$jobs" --timeout 1800 -LE browser "${ctest_extra[@]}" ||
    failed+=("ctest(ASan+UBSan)")

stamp "stage 2: fuzzing, ${fuzz_seconds} s per target"
artifacts="$root/build-sanitize/fuzz-artifacts"
mkdir -p "$artifacts"
summary=()
for seeds in tests/fuzz/corpus/*/; do
    name="$(basename "$seeds")"
    bin="build-sanitize/tests/fuzz/fuzz_$name"
    if [[ ! -x "$bin" ]]; then
        echo "missing fuzz target $bin" >&2
        failed+=("fuzz_$name(missing)")
        continue
    fi
    work="$root/build-sanitize/fuzz-corpus/$name"  # new inputs go here, the committed seeds stay untouched
    mkdir -p "$work"
    # The hand-made inputs of tests/data (map_io / params unit tests) are extra seeds.
    shopt -s nullglob
    case "$name" in
    map_image) extra=(tests/data/good/*.p[gn][mg] tests/data/bad/*.p[gn][mg]) ;;
    map_yaml)
        extra=(tests/data/good/two_rooms.yaml)
        for f in tests/data/bad/*.yaml; do [[ "$(basename "$f")" == config_* ]] || extra+=("$f"); done
        ;;
    config) extra=(tests/data/good/config.yaml tests/data/bad/config_*.yaml) ;;
    pipeline) extra=(tests/data/good/two_rooms.p[gn][mg]) ;;
    *) extra=() ;;
    esac
    shopt -u nullglob
    if ((${#extra[@]})); then cp "${extra[@]}" "$work/"; fi
    log="$root/build-sanitize/fuzz-$name.log"
    # A fixed seed makes a failing run reproducible: the same seed on the same corpus retraces the same inputs.
    if ! "$bin" "$work" "$seeds" -seed="$fuzz_seed" -max_total_time="$fuzz_seconds" -timeout=20 -rss_limit_mb=3072 \
        -artifact_prefix="$artifacts/$name-" -print_final_stats=1 >"$log" 2>&1; then
        tail -n 60 "$log"
        echo "fuzz target $name FAILED; reproducer in $artifacts (run: $bin <file>)" >&2
        failed+=("fuzz_$name")
        summary+=("fuzz_$name: CRASH, see $log")
        continue
    fi
    runs="$(grep -Eo 'Done [0-9]+ runs' "$log" | tail -1 || true)"
    summary+=("fuzz_$name: ${runs:-?}, 0 crashes")
done
printf '  %s\n' "${summary[@]}"
finish
