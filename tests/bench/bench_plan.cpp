// Planning benchmarks (issue 4), Google Benchmark:
//  - Passage Graph build, voronoi and astar, on a ~1 MP map (Freiburg101_scan from ../shared, else the office map
//    scaled x2);
//  - queries on two ~4 MP maps, each scaled x2 by nearest neighbour: "hall" (Freiburg101_scan: one long hall with
//    rooms off it) and "rooms" (sistD: a corridor with many rooms; without ../shared both are the office map scaled
//    x3). grid, astar and voronoi run the same cross-building pairs (the quarter of random pairs with the longest
//    grid path);
//  - at the end, per map, the ratios grid / voronoi and grid / astar measured in this run;
//  - the real SLAM maps willow-full and hospital (../shared/maps/ros, skipped when absent, issue 14): the voronoi
//    Passage Graph build, and per-pair query times of grid, astar and voronoi over 300 random pairs (seed 1, the
//    largest free component, as bench-plan draws them), the planners interleaved pair by pair: medians, their
//    ratios and the pairs slower than grid A*; with the CPU model and load average.
// Run: build-*/tests/bench/ag_bench_plan [--benchmark_filter=...]
#include "ag/map_io.hpp"
#include "ag/params.hpp"
#include "ag/passage_graph.hpp"
#include "ag/pipeline.hpp"
#include "ag/plan.hpp"

#include <algorithm>
#include <benchmark/benchmark.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace {

using ag::PlannerKind;
using ag::Point2;

ag::OccupancyGrid scaled(const ag::OccupancyGrid &in, int f) {
    ag::OccupancyGrid out;
    out.meta = in.meta;
    out.meta.width = in.meta.width * f;
    out.meta.height = in.meta.height * f;
    out.meta.resolutionM = in.meta.resolutionM / f;
    out.meta.name = in.meta.name + "_x" + std::to_string(f);
    const size_t n = static_cast<size_t>(out.meta.width) * static_cast<size_t>(out.meta.height);
    out.cells.resize(n);
    out.grey.resize(in.grey.empty() ? 0 : n);
    for (int r = 0; r < out.meta.height; ++r) {
        for (int c = 0; c < out.meta.width; ++c) {
            const size_t src = static_cast<size_t>(r / f) * in.meta.width + static_cast<size_t>(c / f);
            const size_t dst = static_cast<size_t>(r) * out.meta.width + c;
            out.cells[dst] = in.cells[src];
            if (!in.grey.empty()) {
                out.grey[dst] = in.grey[src];
            }
        }
    }
    return out;
}

/// A dev map and the scale factors used for the ~1 MP and ~4 MP maps.
struct Source {
    ag::OccupancyGrid grid;
    int f1 = 1; ///< factor for ~1 MP
    int f4 = 2; ///< factor for ~4 MP
};

/// A map from ../shared (path relative to it), or the office map scaled when ../shared is absent.
Source loadSource(const std::string &shared) {
    Source out;
    ag::Params p;
    const std::string path = std::string(AG_SOURCE_DIR) + "/../shared/" + shared;
    if (std::filesystem::exists(path)) {
        out.grid = ag::loadMap(path, p.map);
        return out;
    }
    std::fprintf(stderr, "bench_plan: %s absent, using maps/office.yaml scaled\n", path.c_str());
    out.grid = ag::loadMap(std::string(AG_SOURCE_DIR) + "/maps/office.yaml", p.map);
    out.f1 = 2;
    out.f4 = 3;
    return out;
}

/// Which = 0: the hall (Freiburg101_scan), 1: the rooms (sistD).
const Source &source(int which) {
    static const Source s[2] = {loadSource("maps/bormann/Freiburg101_scan.png"),
                                loadSource("maps/areagraph/input/sistD.png")};
    return s[which];
}

/// Default parameters with the overrides in AG_BENCH_PLAN_SET ("key=value,key=value", as `--set`), so a sweep can
/// time other plan.* values without a rebuild.
ag::Params benchParams() {
    ag::Params p;
    if (const char *env = std::getenv("AG_BENCH_PLAN_SET"); env != nullptr) {
        const std::string list = env;
        for (size_t at = 0; at < list.size();) {
            const size_t end = std::min(list.find(',', at), list.size());
            const std::string kv = list.substr(at, end - at);
            const size_t eq = kv.find('=');
            if (eq != std::string::npos) {
                ag::setParam(p, kv.substr(0, eq), kv.substr(eq + 1));
            }
            at = end + 1;
        }
    }
    return p;
}

struct Prepared {
    ag::PipelineResult r;
    ag::PlanGrid grid;
    ag::PassageGraph astar;
    ag::PassageGraph voronoi;
    std::vector<std::pair<Point2, Point2>> pairs; ///< cross-building query pairs [px]
};

std::unique_ptr<Prepared> prepare(int which, int factor, bool withGraphs) {
    auto pr = std::make_unique<Prepared>();
    const ag::OccupancyGrid g = factor == 1 ? source(which).grid : scaled(source(which).grid, factor);
    ag::Params p;
    ag::BuildContext ctx;
    pr->r = ag::runPipeline(g, p, ctx);
    const ag::AreaGraph &ag = pr->r.areaGraph;
    pr->grid = ag::buildPlanGrid(pr->r.clean.grid, ag.labels, static_cast<int32_t>(ag.areas.size()), 0.0);
    if (!withGraphs) {
        return pr;
    }
    const double straightPx = p.plan.minClearanceM / pr->grid.meta.resolutionM;
    pr->astar = ag::buildPassageGraph(PlannerKind::kAStar, pr->grid, ag, pr->r.voronoi.graph);
    pr->voronoi = ag::buildPassageGraph(PlannerKind::kVoronoi, pr->grid, ag, pr->r.voronoi.graph, straightPx);
    // 80 random pairs in the largest free component; keep the 20 with the longest grid paths.
    std::vector<int> size(static_cast<size_t>(pr->grid.components), 0);
    for (const int32_t c : pr->grid.component) {
        if (c >= 0) {
            ++size[static_cast<size_t>(c)];
        }
    }
    const int big = static_cast<int>(std::max_element(size.begin(), size.end()) - size.begin());
    std::vector<int32_t> cells;
    for (int32_t i = 0; i < static_cast<int32_t>(pr->grid.component.size()); ++i) {
        if (pr->grid.component[i] == big) {
            cells.push_back(i);
        }
    }
    std::mt19937 rng(5);
    const int w = pr->grid.meta.width;
    ag::PlanWorkspace ws;
    std::vector<std::pair<double, std::pair<Point2, Point2>>> cand;
    for (int q = 0; q < 80; ++q) {
        const int32_t a = cells[rng() % cells.size()];
        const int32_t b = cells[rng() % cells.size()];
        const Point2 s{a % w + 0.5, a / w + 0.5};
        const Point2 t{b % w + 0.5, b / w + 0.5};
        const ag::PlanResult r = ag::planPath(PlannerKind::kGrid, pr->grid, nullptr, s, t, p.plan, ws);
        cand.push_back({r.lengthM, {s, t}});
    }
    std::sort(cand.begin(), cand.end(), [](const auto &x, const auto &y) { return x.first > y.first; });
    for (size_t i = 0; i < 20 && i < cand.size(); ++i) {
        pr->pairs.push_back(cand[i].second);
    }
    return pr;
}

/// A map file as is (a SLAM map), both graphs and 300 random pairs in its largest free component (seed 1, drawn
/// as bench-plan draws them).
std::unique_ptr<Prepared> prepareFile(const std::string &path) {
    auto pr = std::make_unique<Prepared>();
    const ag::Params p = benchParams();
    const ag::OccupancyGrid g = ag::loadMap(path, p.map);
    ag::BuildContext ctx;
    pr->r = ag::runPipeline(g, p, ctx);
    const ag::AreaGraph &ag = pr->r.areaGraph;
    pr->grid = ag::buildPlanGrid(pr->r.clean.grid, ag.labels, static_cast<int32_t>(ag.areas.size()), 0.0);
    const double straightPx = p.plan.minClearanceM / pr->grid.meta.resolutionM;
    pr->astar = ag::buildPassageGraph(PlannerKind::kAStar, pr->grid, ag, pr->r.voronoi.graph, -1.0, {}, p.plan);
    pr->voronoi =
        ag::buildPassageGraph(PlannerKind::kVoronoi, pr->grid, ag, pr->r.voronoi.graph, straightPx, {}, p.plan);
    std::vector<int32_t> size(static_cast<size_t>(pr->grid.components), 0);
    for (const int32_t c : pr->grid.component) {
        if (c >= 0) {
            ++size[static_cast<size_t>(c)];
        }
    }
    const auto big = static_cast<int32_t>(std::max_element(size.begin(), size.end()) - size.begin());
    std::vector<int32_t> cells;
    for (size_t i = 0; i < pr->grid.component.size(); ++i) {
        if (pr->grid.component[i] == big) {
            cells.push_back(static_cast<int32_t>(i));
        }
    }
    std::mt19937_64 rng(1);
    std::uniform_int_distribution<size_t> pick(0, cells.size() - 1);
    const int w = pr->grid.meta.width;
    for (int q = 0; q < 300; ++q) {
        const int32_t a = cells[pick(rng)];
        const int32_t b = cells[pick(rng)];
        pr->pairs.push_back({{a % w + 0.5, a / w + 0.5}, {b % w + 0.5, b / w + 0.5}});
    }
    return pr;
}

const Prepared &map1() {
    static const std::unique_ptr<Prepared> p = prepare(0, source(0).f1, false);
    return *p;
}

const Prepared &map4(int which) {
    static const std::unique_ptr<Prepared> p[2] = {prepare(0, source(0).f4, true), prepare(1, source(1).f4, true)};
    return *p[which];
}

constexpr const char *kMapName[2] = {"hall", "rooms"};

void BM_BuildPassageGraph(benchmark::State &state, PlannerKind kind) {
    const Prepared &m = map1();
    const double straightPx = ag::PlanParams{}.minClearanceM / m.grid.meta.resolutionM;
    size_t edges = 0;
    for (auto _ : state) {
        ag::PassageGraph g = ag::buildPassageGraph(kind, m.grid, m.r.areaGraph, m.r.voronoi.graph,
                                                   kind == PlannerKind::kVoronoi ? straightPx : -1.0);
        edges = g.edges.size();
        benchmark::DoNotOptimize(g);
    }
    state.counters["megapixels"] = static_cast<double>(m.grid.traversable.size()) / 1e6;
    state.counters["passages"] = static_cast<double>(m.r.areaGraph.passages.size());
    state.counters["edges"] = static_cast<double>(edges);
}

void BM_BuildPlanGrid(benchmark::State &state) {
    const Prepared &m = map1();
    for (auto _ : state) {
        ag::PlanGrid g = ag::buildPlanGrid(m.r.clean.grid, m.r.areaGraph.labels,
                                           static_cast<int32_t>(m.r.areaGraph.areas.size()), 0.0);
        benchmark::DoNotOptimize(g);
    }
    state.counters["megapixels"] = static_cast<double>(m.grid.traversable.size()) / 1e6;
}

void BM_Query(benchmark::State &state, PlannerKind kind, int which) {
    const Prepared &m = map4(which);
    const ag::PassageGraph *pg =
        kind == PlannerKind::kAStar ? &m.astar : (kind == PlannerKind::kVoronoi ? &m.voronoi : nullptr);
    ag::PlanWorkspace ws;
    const ag::PlanParams params = benchParams().plan;
    // One untimed pass first, for every planner alike: the workspace's buffers are then allocated and touched,
    // so the timed queries are the steady state of a planner that keeps its workspace.
    for (const auto &[s, g] : m.pairs) {
        benchmark::DoNotOptimize(ag::planPath(kind, m.grid, pg, s, g, params, ws));
    }
    size_t i = 0;
    double len = 0.0;
    int found = 0;
    int n = 0;
    for (auto _ : state) {
        const auto &[s, g] = m.pairs[i++ % m.pairs.size()];
        const ag::PlanResult r = ag::planPath(kind, m.grid, pg, s, g, params, ws);
        len += r.lengthM;
        found += r.found ? 1 : 0;
        ++n;
        benchmark::DoNotOptimize(r);
    }
    state.counters["megapixels"] = static_cast<double>(m.grid.traversable.size()) / 1e6;
    state.counters["mean_length_m"] = n > 0 ? len / n : 0.0;
    state.counters["found_fraction"] = n > 0 ? static_cast<double>(found) / n : 0.0;
}

/// Console output plus the mean real time per benchmark, for the ratios printed at the end.
class RatioReporter : public benchmark::ConsoleReporter {
  public:
    void ReportRuns(const std::vector<Run> &runs) override {
        ConsoleReporter::ReportRuns(runs);
        for (const Run &r : runs) {
            if (r.run_type == Run::RT_Iteration && r.iterations > 0) {
                times[r.benchmark_name()] = r.GetAdjustedRealTime();
            }
        }
    }
    std::map<std::string, double> times;
};

/// Per-pair times, the planners interleaved pair by pair so that they see the same machine load: each pair's
/// time is the mean of a few grid runs and of many voronoi runs; then the medians over the pairs and their ratio.
void perPairMedians(int which) {
    const Prepared &m = map4(which);
    ag::PlanWorkspace ws;
    const ag::PlanParams params = benchParams().plan;
    std::vector<double> grid;
    std::vector<double> vor;
    std::vector<double> ratio;
    auto timeMs = [&](PlannerKind k, const ag::PassageGraph *pg, Point2 s, Point2 g, int reps) {
        const auto t0 = std::chrono::steady_clock::now();
        for (int i = 0; i < reps; ++i) {
            benchmark::DoNotOptimize(ag::planPath(k, m.grid, pg, s, g, params, ws));
        }
        return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / reps;
    };
    for (const auto &[s, g] : m.pairs) {
        const double tg = timeMs(PlannerKind::kGrid, nullptr, s, g, 3);
        const double tv = timeMs(PlannerKind::kVoronoi, &m.voronoi, s, g, 300);
        grid.push_back(tg);
        vor.push_back(tv);
        ratio.push_back(tg / tv);
    }
    auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v.empty() ? 0.0 : (v[(v.size() - 1) / 2] + v[v.size() / 2]) / 2.0;
    };
    const double mg = median(grid);
    const double mv = median(vor);
    std::printf("%s: per-pair medians over %zu cross-building pairs (%.1f MP): grid %.3f ms, voronoi %.4f ms, "
                "ratio of medians %.0fx, median per-pair ratio %.0fx, lowest per-pair ratio %.0fx\n",
                kMapName[which], m.pairs.size(), static_cast<double>(m.grid.traversable.size()) / 1e6, mg, mv, mg / mv,
                median(ratio), *std::min_element(ratio.begin(), ratio.end()));
}

/// The real SLAM maps (issue 14), 0 = willow-full, 1 = hospital; null when ../shared is absent.
constexpr const char *kSlamName[2] = {"willow-full", "hospital"};

const Prepared *slam(int which) {
    static const std::unique_ptr<Prepared> p[2] = {
        [] {
            const std::string path = std::string(AG_SOURCE_DIR) + "/../shared/maps/ros/willow-full-0.05.yaml";
            return std::filesystem::exists(path) ? prepareFile(path) : nullptr;
        }(),
        [] {
            const std::string path = std::string(AG_SOURCE_DIR) + "/../shared/maps/ros/hospital.yaml";
            return std::filesystem::exists(path) ? prepareFile(path) : nullptr;
        }()};
    return p[which].get();
}

void BM_BuildVoronoiSlam(benchmark::State &state, int which) {
    const Prepared *m = slam(which);
    if (m == nullptr) {
        state.SkipWithError("../shared/maps/ros absent");
        return;
    }
    const ag::PlanParams params = benchParams().plan;
    const double straightPx = params.minClearanceM / m->grid.meta.resolutionM;
    size_t edges = 0;
    for (auto _ : state) {
        ag::PassageGraph g = ag::buildPassageGraph(PlannerKind::kVoronoi, m->grid, m->r.areaGraph, m->r.voronoi.graph,
                                                   straightPx, {}, params);
        edges = g.edges.size();
        benchmark::DoNotOptimize(g);
    }
    state.counters["megapixels"] = static_cast<double>(m->grid.traversable.size()) / 1e6;
    state.counters["nodes"] = static_cast<double>(m->voronoi.nodes.size());
    state.counters["edges"] = static_cast<double>(edges);
}

std::string cpuModel() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("model name", 0) == 0) {
            return line.substr(line.find(':') + 2);
        }
    }
    return "unknown CPU";
}

std::string loadAverage() {
    std::ifstream in("/proc/loadavg");
    std::string a;
    std::string b;
    std::string c;
    in >> a >> b >> c;
    return a + " " + b + " " + c;
}

/// Per-pair times on a SLAM map: 300 random pairs, each timed for grid (once), astar and voronoi (the mean of
/// several runs) in turn, after one untimed pass over all pairs (the workspace allocated, its fields computed).
void slamMedians(int which) {
    const Prepared *m = slam(which);
    if (m == nullptr) {
        return;
    }
    ag::PlanWorkspace ws;
    const ag::PlanParams params = benchParams().plan;
    std::vector<double> tg;
    std::vector<double> ta;
    std::vector<double> tv;
    auto timeMs = [&](PlannerKind k, const ag::PassageGraph *pg, Point2 s, Point2 g, int reps) {
        const auto t0 = std::chrono::steady_clock::now();
        for (int i = 0; i < reps; ++i) {
            benchmark::DoNotOptimize(ag::planPath(k, m->grid, pg, s, g, params, ws));
        }
        return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / reps;
    };
    for (const auto &[s, g] : m->pairs) {
        benchmark::DoNotOptimize(ag::planPath(PlannerKind::kVoronoi, m->grid, &m->voronoi, s, g, params, ws));
        benchmark::DoNotOptimize(ag::planPath(PlannerKind::kAStar, m->grid, &m->astar, s, g, params, ws));
    }
    int slowerV = 0;
    int slowerA = 0;
    std::vector<double> rv;
    std::vector<double> ra;
    std::string slowLines;
    for (const auto &[s, g] : m->pairs) {
        tg.push_back(timeMs(PlannerKind::kGrid, nullptr, s, g, 1));
        ta.push_back(timeMs(PlannerKind::kAStar, &m->astar, s, g, 5));
        tv.push_back(timeMs(PlannerKind::kVoronoi, &m->voronoi, s, g, 20));
        slowerV += tv.back() > tg.back() ? 1 : 0;
        slowerA += ta.back() > tg.back() ? 1 : 0;
        if (tv.back() > tg.back() || ta.back() > tg.back()) {
            // Each pair slower than grid A*: how far apart its ends are and how long grid A*'s path is.
            const double res = m->grid.meta.resolutionM;
            const ag::PlanResult gr = ag::planPath(PlannerKind::kGrid, m->grid, nullptr, s, g, params, ws);
            char line[256];
            std::snprintf(line, sizeof line,
                          "  slower: ends %.2f m apart, grid path %.2f m: grid %.4f ms, astar %.4f ms, voronoi %.4f "
                          "ms\n",
                          std::hypot(s.x - g.x, s.y - g.y) * res, gr.lengthM, tg.back(), ta.back(), tv.back());
            slowLines += line;
        }
        rv.push_back(tg.back() / tv.back());
        ra.push_back(tg.back() / ta.back());
    }
    auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v.empty() ? 0.0 : (v[(v.size() - 1) / 2] + v[v.size() / 2]) / 2.0;
    };
    std::printf("%s (%.2f MP, %zu pairs): median query grid %.3f ms, astar %.4f ms, voronoi %.4f ms; ratio of "
                "medians grid/voronoi %.0fx, grid/astar %.1fx; median per-pair ratio voronoi %.0fx, astar %.1fx; "
                "lowest per-pair ratio voronoi %.1fx, astar %.1fx; pairs slower than grid: voronoi %d, astar %d "
                "(load %s)\n",
                kSlamName[which], static_cast<double>(m->grid.traversable.size()) / 1e6, m->pairs.size(), median(tg),
                median(ta), median(tv), median(tg) / median(tv), median(tg) / median(ta), median(rv), median(ra),
                *std::min_element(rv.begin(), rv.end()), *std::min_element(ra.begin(), ra.end()), slowerV, slowerA,
                loadAverage().c_str());
    std::printf("%s", slowLines.c_str());
}

} // namespace

BENCHMARK_CAPTURE(BM_BuildVoronoiSlam, voronoi_willow_full, 0)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK_CAPTURE(BM_BuildVoronoiSlam, voronoi_hospital, 1)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK_CAPTURE(BM_BuildPassageGraph, voronoi_1MP, PlannerKind::kVoronoi)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BuildPassageGraph, astar_1MP, PlannerKind::kAStar)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_BuildPlanGrid)->Unit(benchmark::kMillisecond);
// Every planner runs the same cross-building pairs in turn (20 pairs; iteration counts are multiples of 20).
BENCHMARK_CAPTURE(BM_Query, grid_4MP_hall, PlannerKind::kGrid, 0)->Unit(benchmark::kMillisecond)->Iterations(40);
BENCHMARK_CAPTURE(BM_Query, astar_4MP_hall, PlannerKind::kAStar, 0)->Unit(benchmark::kMillisecond)->Iterations(200);
BENCHMARK_CAPTURE(BM_Query, voronoi_4MP_hall, PlannerKind::kVoronoi, 0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2000);
BENCHMARK_CAPTURE(BM_Query, grid_4MP_rooms, PlannerKind::kGrid, 1)->Unit(benchmark::kMillisecond)->Iterations(40);
BENCHMARK_CAPTURE(BM_Query, astar_4MP_rooms, PlannerKind::kAStar, 1)->Unit(benchmark::kMillisecond)->Iterations(200);
BENCHMARK_CAPTURE(BM_Query, voronoi_4MP_rooms, PlannerKind::kVoronoi, 1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2000);

int main(int argc, char **argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) {
        return 1;
    }
    std::printf("machine: %s, load average %s\n", cpuModel().c_str(), loadAverage().c_str());
    RatioReporter rep;
    benchmark::RunSpecifiedBenchmarks(&rep);
    auto t = [&](const std::string &name) {
        for (const auto &[k, v] : rep.times) {
            if (k.rfind(name, 0) == 0) {
                return v;
            }
        }
        return 0.0;
    };
    for (int which = 0; which < 2; ++which) {
        const std::string tag = std::string("_4MP_") + kMapName[which];
        const double grid = t("BM_Query/grid" + tag);
        const double astar = t("BM_Query/astar" + tag);
        const double vor = t("BM_Query/voronoi" + tag);
        if (grid > 0.0 && vor > 0.0) {
            std::printf("\n%s: ratio of means (same run, cross-building pairs, 4 MP): grid / voronoi = %.0fx",
                        kMapName[which], grid / vor);
            if (astar > 0.0) {
                std::printf(", grid / astar = %.1fx", grid / astar);
            }
            std::printf("\n");
            perPairMedians(which);
        }
    }
    for (int which = 0; which < 2; ++which) {
        slamMedians(which);
    }
    benchmark::Shutdown();
    return 0;
}
