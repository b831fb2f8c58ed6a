// ag_bench: times the Area Graph pipeline per stage on a ~0.5 MP and a ~4 MP map (a development map scaled
// x2 by nearest neighbour), next to a baseline measured in the same run: one OpenCV distance transform of
// the same grid. Prints stage times as counters and peak RSS.
//   build/tests/bench/ag_bench --benchmark_counters_tabular=true
#include "ag/map_io.hpp"
#include "ag/pipeline.hpp"
#include "bench_baseline.hpp"

#include <benchmark/benchmark.h>
#include <filesystem>
#include <map>
#include <string>
#include <sys/resource.h>

namespace {

const std::string kSrc = AG_SOURCE_DIR;

ag::OccupancyGrid scaled(const ag::OccupancyGrid &g, int k) {
    ag::OccupancyGrid out = g;
    out.meta.width = g.meta.width * k;
    out.meta.height = g.meta.height * k;
    out.meta.resolutionM = g.meta.resolutionM / k; // same building, finer cells
    out.cells.assign(static_cast<size_t>(out.meta.width) * out.meta.height, ag::Cell::kFree);
    out.grey.assign(out.cells.size(), 254);
    for (int r = 0; r < out.meta.height; ++r) {
        for (int c = 0; c < out.meta.width; ++c) {
            const size_t src = static_cast<size_t>(r / k) * g.meta.width + c / k;
            out.cells[static_cast<size_t>(r) * out.meta.width + c] = g.cells[src];
            out.grey[static_cast<size_t>(r) * out.meta.width + c] = g.grey[src];
        }
    }
    return out;
}

/// "small": ~0.5 MP, "large": ~4 MP. Shared benchmark maps when present, else the project's office map.
const ag::OccupancyGrid &benchMap(const std::string &which) {
    static std::map<std::string, ag::OccupancyGrid> cache;
    auto it = cache.find(which);
    if (it != cache.end()) {
        return it->second;
    }
    const ag::MapParams mp;
    const std::string shared = kSrc + "/../shared/maps/bormann/";
    ag::OccupancyGrid g;
    if (which == "small") {
        g = std::filesystem::exists(shared + "lab_intel.png") ? ag::loadMap(shared + "lab_intel.png", mp)
                                                              : ag::loadMap(kSrc + "/maps/office.yaml", mp);
    } else {
        g = std::filesystem::exists(shared + "Freiburg101_scan.png")
                ? scaled(ag::loadMap(shared + "Freiburg101_scan.png", mp), 2)
                : scaled(ag::loadMap(kSrc + "/maps/office.yaml", mp), 3);
    }
    return cache.emplace(which, std::move(g)).first->second;
}

double peakRssMiB() {
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    return static_cast<double>(ru.ru_maxrss) / 1024.0;
}

void pipeline(benchmark::State &state, const std::string &which) {
    const ag::OccupancyGrid &g = benchMap(which);
    const ag::Params params;
    std::map<std::string, double> stageMs;
    long areas = 0;
    for (auto _ : state) {
        ag::BuildContext ctx;
        ag::PipelineResult r = ag::runPipeline(g, params, ctx);
        areas = static_cast<long>(r.areaGraph.areas.size());
        for (const auto &t : r.timings) {
            stageMs[t.stage] += t.ms;
        }
        benchmark::DoNotOptimize(r);
    }
    for (const auto &[stage, ms] : stageMs) {
        state.counters[stage + "_ms"] = ms / static_cast<double>(state.iterations());
    }
    state.counters["megapixels"] = static_cast<double>(g.cells.size()) / 1e6;
    state.counters["areas"] = static_cast<double>(areas);
    state.counters["peak_rss_MiB"] = peakRssMiB();
}

void baselineDistanceTransform(benchmark::State &state, const std::string &which) {
    ag::bench::distanceTransformBaseline(state, benchMap(which));
}

BENCHMARK_CAPTURE(baselineDistanceTransform, small, std::string("small"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(pipeline, small, std::string("small"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(baselineDistanceTransform, large, std::string("large"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(pipeline, large, std::string("large"))->Unit(benchmark::kMillisecond)->Iterations(3);

} // namespace

BENCHMARK_MAIN();
