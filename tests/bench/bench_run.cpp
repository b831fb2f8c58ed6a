// Whole-command benchmark (issues 13 and 14): `areagraph run MAP` with its default outputs, as a user runs it, in
// its own process, on the public SLAM maps of ../shared/maps/ros (each map is skipped when absent) and on the
// embedded office map. Per map it reports the command's wall time, the pipeline stages' logged total and the
// command's logged total (its log's timing line), wall / pipeline (issue 14: at most 1.5) and the share of the
// wall time the log accounts for, and next to it a baseline measured in the same run: one OpenCV distance
// transform of the same grid (the machine's speed right now). Issue 13's target: no map under 2 MP takes more
// than 3 s for the whole run.
//   build/tests/bench/ag_bench_run --benchmark_counters_tabular=true
// AG_BENCH_CLI=PATH runs that areagraph binary instead of this build's (to time an older build the same way).
// AG_BENCH_RUN_MAPS=all (issue 14) runs it on every map of ../shared/maps as well: bormann (plain and furnished,
// not the *_gt ground truths; benchmark names run/bormann.NAME), areagraph/input (run/areagraph.NAME) and ros
// (run/NAME, as by default), and ends with each family's median and worst wall / pipeline.
// AG_BENCH_RUN_ITERS=N runs each map N times (default 3).
#include "ag/map_io.hpp"
#include "bench_baseline.hpp"

#include <algorithm>
#include <benchmark/benchmark.h>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

namespace fs = std::filesystem;

fs::path workDir() {
    static const fs::path d = fs::temp_directory_path() / ("ag_bench_run_" + std::to_string(::getpid()));
    return d;
}

fs::path sharedMaps() {
    return fs::path(AG_SOURCE_DIR) / "../shared/maps";
}

/// The map files of a folder with one of the extensions, sorted, without ground truths (*_gt).
std::vector<fs::path> mapFiles(const fs::path &dir, const std::vector<std::string> &extensions) {
    std::vector<fs::path> found;
    if (!fs::is_directory(dir)) {
        return found;
    }
    for (const auto &e : fs::directory_iterator(dir)) {
        const std::string stem = e.path().stem().string();
        const bool gt = stem.size() > 3 && stem.compare(stem.size() - 3, 3, "_gt") == 0;
        if (!gt && std::find(extensions.begin(), extensions.end(), e.path().extension().string()) != extensions.end()) {
            found.push_back(e.path());
        }
    }
    std::sort(found.begin(), found.end());
    return found;
}

struct BenchMap {
    std::string name;   ///< benchmark name after run/ and baseline/
    std::string family; ///< office, bormann, areagraph, ros
    std::string path;
};

/// The maps: the embedded office map, then every YAML map of ../shared/maps/ros; with AG_BENCH_RUN_MAPS=all also
/// the bormann and areagraph maps (bare PNGs at the default 0.05 m/cell, as their READMEs give).
std::vector<BenchMap> benchMaps() {
    std::vector<BenchMap> maps{{"office", "office", std::string(AG_SOURCE_DIR) + "/maps/office.yaml"}};
    const char *which = std::getenv("AG_BENCH_RUN_MAPS");
    if (which != nullptr && std::string(which) == "all") {
        for (const fs::path &p : mapFiles(sharedMaps() / "bormann", {".png"})) {
            maps.push_back({"bormann." + p.stem().string(), "bormann", fs::weakly_canonical(p).string()});
        }
        for (const fs::path &p : mapFiles(sharedMaps() / "areagraph" / "input", {".png"})) {
            maps.push_back({"areagraph." + p.stem().string(), "areagraph", fs::weakly_canonical(p).string()});
        }
    }
    for (const fs::path &p : mapFiles(sharedMaps() / "ros", {".yaml"})) {
        maps.push_back({p.stem().string(), "ros", fs::weakly_canonical(p).string()});
    }
    return maps;
}

void wholeRun(benchmark::State &state, const std::string &name, const std::string &map) {
    const fs::path out = workDir() / name;
    const char *cli = std::getenv("AG_BENCH_CLI") != nullptr ? std::getenv("AG_BENCH_CLI") : AG_CLI;
    const std::string cmd =
        std::string(cli) + " run '" + map + "' -o '" + out.string() + "' >'" + out.string() + ".log' 2>&1";
    double pipelineMs = 0;
    double totalMs = 0;
    for (auto _ : state) {
        state.PauseTiming();
        fs::remove_all(out);
        state.ResumeTiming();
        const auto t0 = std::chrono::steady_clock::now();
        const int rc = std::system(cmd.c_str());
        const auto t1 = std::chrono::steady_clock::now();
        state.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());
        if (rc != 0) {
            state.SkipWithError(("run failed, see " + out.string() + ".log").c_str());
            return;
        }
        state.PauseTiming();
        // The log's timing line: "timings: <stage> <ms> ms, ... pipeline <ms> ms, ... total <ms> ms".
        std::ifstream in(out.string() + ".log");
        std::string line;
        std::string timings;
        while (std::getline(in, line)) {
            if (line.find("timings:") != std::string::npos) {
                timings = line;
            }
        }
        std::smatch mp;
        std::smatch mt;
        if (!std::regex_search(timings, mp, std::regex(R"( pipeline ([0-9.]+) ms)")) ||
            !std::regex_search(timings, mt, std::regex(R"( total ([0-9.]+) ms)"))) {
            state.SkipWithError(("no timing line in " + out.string() + ".log").c_str());
            return;
        }
        pipelineMs += std::stod(mp[1].str());
        totalMs += std::stod(mt[1].str());
        state.ResumeTiming();
    }
    const ag::OccupancyGrid g = ag::loadMap(map, ag::MapParams{});
    const auto n = static_cast<double>(state.iterations());
    state.counters["megapixels"] = static_cast<double>(g.cells.size()) / 1e6;
    state.counters["pipeline_ms"] = pipelineMs / n;
    state.counters["logged_total_ms"] = totalMs / n;
}

void baselineDistanceTransform(benchmark::State &state, const std::string &map) {
    ag::bench::distanceTransformBaseline(state, ag::loadMap(map, ag::MapParams{}));
}

/// Console output, then one summary line per map: wall time, wall / pipeline, the logged share of the wall time
/// and wall / baseline (all from this run).
class SummaryReporter : public benchmark::ConsoleReporter {
  public:
    void ReportRuns(const std::vector<Run> &runs) override {
        for (const Run &r : runs) {
            if (r.run_type != Run::RT_Iteration || r.error_occurred) {
                continue;
            }
            const std::string name = r.benchmark_name();
            const double wallMs = r.GetAdjustedRealTime(); // every benchmark here is in milliseconds
            if (name.rfind("baseline/", 0) == 0) {
                baselineMs_[name.substr(9, name.find('/', 9) - 9)] = wallMs;
            } else if (name.rfind("run/", 0) == 0) {
                const std::string map = name.substr(4, name.find('/', 4) - 4);
                Row row;
                row.map = map;
                row.wallMs = wallMs;
                row.pipelineMs = r.counters.at("pipeline_ms").value;
                row.loggedMs = r.counters.at("logged_total_ms").value;
                row.megapixels = r.counters.at("megapixels").value;
                rows_.push_back(row);
            }
        }
        ConsoleReporter::ReportRuns(runs);
    }
    explicit SummaryReporter(std::map<std::string, std::string> family) : family_(std::move(family)) {}
    void Finalize() override {
        ConsoleReporter::Finalize();
        std::printf("\nwhole `areagraph run` per map (wall = the command as a user waits for it):\n");
        std::printf("%-40s %6s %9s %9s %8s %10s %12s\n", "map", "MP", "wall_ms", "pipe_ms", "wall/pipe", "logged/wall",
                    "wall/baseline");
        for (const Row &row : rows_) {
            const auto b = baselineMs_.find(row.map);
            std::printf("%-40s %6.2f %9.0f %9.0f %8.2f %10.2f %12.0f\n", row.map.c_str(), row.megapixels, row.wallMs,
                        row.pipelineMs, row.pipelineMs > 0 ? row.wallMs / row.pipelineMs : 0.0,
                        row.wallMs > 0 ? row.loggedMs / row.wallMs : 0.0,
                        b != baselineMs_.end() && b->second > 0 ? row.wallMs / b->second : 0.0);
        }
        // Per family: median and worst wall / pipeline (issue 14: at most 1.5 on every map) and logged / wall.
        std::map<std::string, std::vector<const Row *>> byFamily;
        for (const Row &row : rows_) {
            const auto f = family_.find(row.map);
            byFamily[f != family_.end() ? f->second : "other"].push_back(&row);
        }
        std::printf("\nper map family (wall / pipeline: issue 14 asks at most 1.5 on every map):\n");
        std::printf("%-10s %4s %10s %10s %-28s %12s %12s\n", "family", "maps", "median", "worst", "worst map",
                    "logged/wall", "(min)");
        for (const auto &[family, rows] : byFamily) {
            std::vector<double> ratio;
            std::vector<double> logged;
            const Row *worst = nullptr;
            for (const Row *row : rows) {
                const double q = row->pipelineMs > 0 ? row->wallMs / row->pipelineMs : 0.0;
                ratio.push_back(q);
                logged.push_back(row->wallMs > 0 ? row->loggedMs / row->wallMs : 0.0);
                if (worst == nullptr || q > worst->wallMs / worst->pipelineMs) {
                    worst = row;
                }
            }
            auto median = [](std::vector<double> v) {
                std::sort(v.begin(), v.end());
                return v.size() % 2 == 1 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2.0;
            };
            std::printf("%-10s %4zu %10.2f %10.2f %-28s %12.2f %12.2f\n", family.c_str(), rows.size(), median(ratio),
                        *std::max_element(ratio.begin(), ratio.end()), worst->map.c_str(), median(logged),
                        *std::min_element(logged.begin(), logged.end()));
        }
    }

  private:
    struct Row {
        std::string map;
        double wallMs = 0, pipelineMs = 0, loggedMs = 0, megapixels = 0;
    };
    std::vector<Row> rows_;
    std::map<std::string, double> baselineMs_;
    std::map<std::string, std::string> family_; ///< benchmark map name -> map family
};

} // namespace

int main(int argc, char **argv) {
    fs::create_directories(workDir());
    const char *iters = std::getenv("AG_BENCH_RUN_ITERS");
    const int iterations = iters != nullptr && std::atoi(iters) > 0 ? std::atoi(iters) : 3;
    std::map<std::string, std::string> family;
    for (const BenchMap &m : benchMaps()) {
        family[m.name] = m.family;
        benchmark::RegisterBenchmark(("baseline/" + m.name).c_str(), baselineDistanceTransform, m.path)
            ->Unit(benchmark::kMillisecond);
        benchmark::RegisterBenchmark(("run/" + m.name).c_str(), wholeRun, m.name, m.path)
            ->Unit(benchmark::kMillisecond)
            ->UseManualTime()
            ->Iterations(iterations);
    }
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) {
        return 1;
    }
    SummaryReporter reporter(family);
    benchmark::RunSpecifiedBenchmarks(&reporter);
    benchmark::Shutdown();
    fs::remove_all(workDir());
    return 0;
}
