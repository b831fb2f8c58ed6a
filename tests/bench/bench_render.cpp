// Rendering benchmark (issue 3): every layer of a ~4 MP map to PNG, SVG and PDF, and everything `areagraph run`
// writes. Baseline measured in the same run: encoding the bare map raster as PNG (the least any PNG figure costs).
// Map: the largest dev map (Freiburg101, 1344 x 800) scaled x2 by nearest neighbour = 4.3 MP; without
// ../shared, maps/office.pgm scaled x3 (3.6 MP).
// Run: build-*/tests/bench/ag_bench_render [--benchmark_min_time=...]
#include "ag/map_io.hpp"
#include "ag/pipeline.hpp"
#include "ag/render/figure.hpp"
#include "ag/report/report.hpp"
#include "ag/result_json.hpp"

#include <benchmark/benchmark.h>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <unistd.h>

namespace {

using namespace ag;
using namespace ag::render;

OccupancyGrid scaled(const OccupancyGrid &g, int k) {
    OccupancyGrid out;
    out.meta = g.meta;
    out.meta.width = g.meta.width * k;
    out.meta.height = g.meta.height * k;
    out.meta.resolutionM = g.meta.resolutionM / k;
    out.meta.name = g.meta.name + "_x" + std::to_string(k);
    out.cells.resize(static_cast<size_t>(out.meta.width) * out.meta.height);
    out.grey.resize(out.cells.size());
    for (int y = 0; y < out.meta.height; ++y) {
        for (int x = 0; x < out.meta.width; ++x) {
            const size_t src = static_cast<size_t>(y / k) * g.meta.width + x / k;
            const size_t dst = static_cast<size_t>(y) * out.meta.width + x;
            out.cells[dst] = g.cells[src];
            out.grey[dst] = g.grey.empty() ? 0 : g.grey[src];
        }
    }
    return out;
}

const OccupancyGrid &bigGrid() {
    static const OccupancyGrid g = [] {
        Params p;
        const std::string shared = AG_SOURCE_DIR "/../shared/maps/bormann/Freiburg101_scan.png";
        return std::filesystem::exists(shared) ? scaled(loadMap(shared, p.map), 2)
                                               : scaled(loadMap(AG_SOURCE_DIR "/maps/office.yaml", p.map), 3);
    }();
    return g;
}

const PipelineResult &bigMap() {
    static const PipelineResult r = [] {
        Params p;
        const OccupancyGrid &g = bigGrid();
        BuildContext ctx;
        PipelineResult res = runPipeline(g, p, ctx);
        std::fprintf(stderr,
                     "map %s: %d x %d = %.2f MP; %zu raw Voronoi edges, %zu topology edges, %zu areas, %zu "
                     "passages\n",
                     g.meta.name.c_str(), g.meta.width, g.meta.height, g.meta.width * double(g.meta.height) / 1e6,
                     res.voronoi.rawEdges.size(), res.voronoi.graph.edges.size(), res.areaGraph.areas.size(),
                     res.areaGraph.passages.size());
        return res;
    }();
    return r;
}

FigureOptions allLayers() {
    FigureOptions o;
    o.style = loadStyle("paper");
    o.layers = layerNames();
    return o;
}

void BM_Baseline_EncodeMapPng(benchmark::State &state) {
    const PipelineResult &r = bigMap();
    const MapMeta &m = r.grid.meta;
    for (auto _ : state) {
        RasterImage img;
        img.width = m.width;
        img.height = m.height;
        img.rgba.resize(r.grid.cells.size() * 4);
        for (size_t i = 0; i < r.grid.cells.size(); ++i) {
            const uint8_t v = r.grid.grey[i];
            img.rgba[4 * i] = img.rgba[4 * i + 1] = img.rgba[4 * i + 2] = v;
            img.rgba[4 * i + 3] = 255;
        }
        benchmark::DoNotOptimize(encodePng(img));
    }
}
BENCHMARK(BM_Baseline_EncodeMapPng)->Unit(benchmark::kMillisecond);

void BM_AllLayers(benchmark::State &state, Format f) {
    const PipelineResult &r = bigMap();
    const FigureOptions o = allLayers();
    size_t bytes = 0;
    for (auto _ : state) {
        const std::string out = renderFigure(f, r, PlanOverlay{}, o);
        bytes = out.size();
        benchmark::DoNotOptimize(out.data());
    }
    state.counters["MB"] = static_cast<double>(bytes) / 1e6;
}
BENCHMARK_CAPTURE(BM_AllLayers, png, Format::kPng)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_AllLayers, svg, Format::kSvg)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_AllLayers, pdf, Format::kPdf)->Unit(benchmark::kMillisecond);

/// Everything `areagraph run` renders with --layers of every layer: figure.{png,svg,pdf}, 13 layer PNGs, overview.
void BM_WriteFiguresAndOverview(benchmark::State &state) {
    const PipelineResult &r = bigMap();
    const FigureOptions o = allLayers();
    const std::string dir =
        (std::filesystem::temp_directory_path() / ("ag_bench_render_" + std::to_string(::getpid()))).string();
    for (auto _ : state) {
        benchmark::DoNotOptimize(writeFigures(r, PlanOverlay{}, o, dir));
        benchmark::DoNotOptimize(writeOverview(r, o, dir));
    }
    std::filesystem::remove_all(dir);
}
BENCHMARK(BM_WriteFiguresAndOverview)->Unit(benchmark::kMillisecond)->Iterations(2);

// ---- the default run's outputs on the 4.3 MP map against its pipeline (issue 15: writing outputs takes no more
// time than computing the Area Graph). The figures of `run` with the paper style's layers, the overview,
// areagraph.json and report.html, each to disk, next to the pipeline (steps 1-5) on the same map in the same run.

void BM_Big_Pipeline(benchmark::State &state) {
    for (auto _ : state) {
        BuildContext ctx;
        benchmark::DoNotOptimize(runPipeline(bigGrid(), Params{}, ctx));
    }
}
BENCHMARK(BM_Big_Pipeline)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_Big_DefaultOutputs(benchmark::State &state) {
    const PipelineResult &r = bigMap();
    FigureOptions o;
    o.style = loadStyle("paper");
    const std::string dir =
        (std::filesystem::temp_directory_path() / ("ag_bench_big_" + std::to_string(::getpid()))).string();
    for (auto _ : state) {
        benchmark::DoNotOptimize(writeFigures(r, PlanOverlay{}, o, dir));
        benchmark::DoNotOptimize(writeOverview(r, o, dir));
        const nlohmann::json doc = areaGraphJson(r, nullptr);
        benchmark::DoNotOptimize(dumpJson(doc));
        benchmark::DoNotOptimize(report::runReportHtml(doc, report::scanFigures(dir)));
    }
    std::filesystem::remove_all(dir);
}
BENCHMARK(BM_Big_DefaultOutputs)->Unit(benchmark::kMillisecond)->Iterations(3);

// ---- fixed costs of a small run (issue 15): where `run` spends its time on a small plan ----
// Map: Freiburg52_scan_furnitures (643 x 354) from ../shared, else maps/office.yaml (800 x 500). Each item is
// one part of what the default `run` writes: style loading, text layout, each format, the layer PNGs with their
// legends, the overview and the report; the pipeline itself for comparison.

const OccupancyGrid &smallGrid() {
    static const OccupancyGrid g = [] {
        Params p;
        const std::string shared = AG_SOURCE_DIR "/../shared/maps/bormann/Freiburg52_scan_furnitures.png";
        return loadMap(std::filesystem::exists(shared) ? shared : AG_SOURCE_DIR "/maps/office.yaml", p.map);
    }();
    return g;
}

const PipelineResult &smallMap() {
    static const PipelineResult r = [] {
        BuildContext ctx;
        return runPipeline(smallGrid(), Params{}, ctx);
    }();
    return r;
}

FigureOptions paperDefault() {
    FigureOptions o;
    o.style = loadStyle("paper");
    return o;
}

void BM_Small_Pipeline(benchmark::State &state) {
    for (auto _ : state) {
        BuildContext ctx;
        benchmark::DoNotOptimize(runPipeline(smallGrid(), Params{}, ctx));
    }
}
BENCHMARK(BM_Small_Pipeline)->Unit(benchmark::kMillisecond);

void BM_Small_LoadStyle(benchmark::State &state) {
    for (auto _ : state) {
        benchmark::DoNotOptimize(loadStyle("paper"));
    }
}
BENCHMARK(BM_Small_LoadStyle)->Unit(benchmark::kMillisecond);

void BM_Small_MeasureText(benchmark::State &state) {
    const Style s = loadStyle("paper");
    int k = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(measureText("areas (" + std::to_string(k++) + " rooms)", s.legendText));
    }
}
BENCHMARK(BM_Small_MeasureText)->Unit(benchmark::kMicrosecond);

void BM_Small_Figure(benchmark::State &state, Format f) {
    const PipelineResult &r = smallMap();
    const FigureOptions o = paperDefault();
    for (auto _ : state) {
        benchmark::DoNotOptimize(renderFigure(f, r, PlanOverlay{}, o));
    }
}
BENCHMARK_CAPTURE(BM_Small_Figure, png, Format::kPng)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Small_Figure, svg, Format::kSvg)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Small_Figure, pdf, Format::kPdf)->Unit(benchmark::kMillisecond);

void BM_Small_LayerAndLegendPngs(benchmark::State &state) {
    const PipelineResult &r = smallMap();
    const FigureOptions o = paperDefault();
    for (auto _ : state) {
        for (const std::string &l : effectiveLayers(o)) {
            if (layerHasContent(l, r, PlanOverlay{})) {
                benchmark::DoNotOptimize(renderLayerPng(l, r, PlanOverlay{}, o));
                benchmark::DoNotOptimize(renderLayerLegendPng(l, r, PlanOverlay{}, o));
            }
        }
    }
}
BENCHMARK(BM_Small_LayerAndLegendPngs)->Unit(benchmark::kMillisecond);

void BM_Small_Overview(benchmark::State &state) {
    const PipelineResult &r = smallMap();
    const FigureOptions o = paperDefault();
    for (auto _ : state) {
        benchmark::DoNotOptimize(renderOverviewPng(r, o));
    }
}
BENCHMARK(BM_Small_Overview)->Unit(benchmark::kMillisecond);

/// The default run's figures written to disk (figure.png/svg/pdf, layer and legend PNGs, overview).
void BM_Small_WriteAllFigures(benchmark::State &state) {
    const PipelineResult &r = smallMap();
    const FigureOptions o = paperDefault();
    const std::string dir =
        (std::filesystem::temp_directory_path() / ("ag_bench_small_" + std::to_string(::getpid()))).string();
    for (auto _ : state) {
        benchmark::DoNotOptimize(writeFigures(r, PlanOverlay{}, o, dir));
        benchmark::DoNotOptimize(writeOverview(r, o, dir));
    }
    std::filesystem::remove_all(dir);
}
BENCHMARK(BM_Small_WriteAllFigures)->Unit(benchmark::kMillisecond);

/// areagraph.json and report.html (images embedded) of the written run folder.
void BM_Small_JsonAndReport(benchmark::State &state) {
    const PipelineResult &r = smallMap();
    const FigureOptions o = paperDefault();
    const std::string dir =
        (std::filesystem::temp_directory_path() / ("ag_bench_report_" + std::to_string(::getpid()))).string();
    writeFigures(r, PlanOverlay{}, o, dir);
    writeOverview(r, o, dir);
    for (auto _ : state) {
        const nlohmann::json doc = areaGraphJson(r, nullptr);
        benchmark::DoNotOptimize(dumpJson(doc));
        benchmark::DoNotOptimize(report::runReportHtml(doc, report::scanFigures(dir)));
    }
    std::filesystem::remove_all(dir);
}
BENCHMARK(BM_Small_JsonAndReport)->Unit(benchmark::kMillisecond);

// ---- one map's figure files one at a time (issue 14: where the figures' CPU time goes on a real map).
// AG_BENCH_RENDER_MAP=PATH (default ../shared/maps/ros/hospital.yaml; skipped when absent): each file `run` writes
// by default, rendered alone on one thread (CPU time), figure.pdf with one layer at a time (BM_Map_PdfLayer), and
// all of them as writeFigures and writeOverview write them.
//   build/tests/bench/ag_bench_render --benchmark_filter=BM_Map

const std::string &mapPath() {
    static const std::string p = [] {
        const char *env = std::getenv("AG_BENCH_RENDER_MAP");
        return std::string(env != nullptr ? env : AG_SOURCE_DIR "/../shared/maps/ros/hospital.yaml");
    }();
    return p;
}

const PipelineResult &namedMap() {
    static const PipelineResult r = [] {
        Params p;
        BuildContext ctx;
        return runPipeline(loadMap(mapPath(), p.map), p, ctx);
    }();
    return r;
}

void BM_Map_Figure(benchmark::State &state, Format f) {
    const PipelineResult &r = namedMap();
    const FigureOptions o = paperDefault();
    for (auto _ : state) {
        benchmark::DoNotOptimize(renderFigure(f, r, PlanOverlay{}, o));
    }
}

void BM_Map_Layer(benchmark::State &state, const std::string &layer, bool legend) {
    const PipelineResult &r = namedMap();
    const FigureOptions o = paperDefault();
    for (auto _ : state) {
        benchmark::DoNotOptimize(legend ? renderLayerLegendPng(layer, r, PlanOverlay{}, o)
                                        : renderLayerPng(layer, r, PlanOverlay{}, o));
    }
}

void BM_Map_PdfLayer(benchmark::State &state, const std::string &layer) {
    const PipelineResult &r = namedMap();
    FigureOptions o = paperDefault();
    o.layers = {layer};
    for (auto _ : state) {
        benchmark::DoNotOptimize(renderFigure(Format::kPdf, r, PlanOverlay{}, o));
    }
}

void BM_Map_Overview(benchmark::State &state) {
    const PipelineResult &r = namedMap();
    const FigureOptions o = paperDefault();
    for (auto _ : state) {
        benchmark::DoNotOptimize(renderOverviewPng(r, o));
    }
}

void BM_Map_WriteAllFigures(benchmark::State &state) {
    const PipelineResult &r = namedMap();
    const FigureOptions o = paperDefault();
    const std::string dir =
        (std::filesystem::temp_directory_path() / ("ag_bench_map_" + std::to_string(::getpid()))).string();
    for (auto _ : state) {
        benchmark::DoNotOptimize(writeFigures(r, PlanOverlay{}, o, dir));
        benchmark::DoNotOptimize(writeOverview(r, o, dir));
    }
    std::filesystem::remove_all(dir);
}

void registerMapBenchmarks() {
    if (!std::filesystem::exists(mapPath())) {
        return;
    }
    for (const Format f : {Format::kPng, Format::kSvg, Format::kPdf}) {
        const char *ext = f == Format::kPng ? "png" : f == Format::kSvg ? "svg" : "pdf";
        benchmark::RegisterBenchmark((std::string("BM_Map_Figure/") + ext).c_str(), BM_Map_Figure, f)
            ->Unit(benchmark::kMillisecond);
    }
    for (const std::string &l : effectiveLayers(paperDefault())) {
        for (const bool legend : {false, true}) {
            benchmark::RegisterBenchmark(("BM_Map_" + std::string(legend ? "Legend/" : "Layer/") + l).c_str(),
                                         BM_Map_Layer, l, legend)
                ->Unit(benchmark::kMillisecond);
        }
    }
    for (const std::string &l : effectiveLayers(paperDefault())) {
        benchmark::RegisterBenchmark(("BM_Map_PdfLayer/" + l).c_str(), BM_Map_PdfLayer, l)
            ->Unit(benchmark::kMillisecond);
    }
    benchmark::RegisterBenchmark("BM_Map_Overview", BM_Map_Overview)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("BM_Map_WriteAllFigures", BM_Map_WriteAllFigures)->Unit(benchmark::kMillisecond);
}

/// Console output plus, at the end, each benchmark's time as a ratio of the baseline from the same run.
class RatioReporter : public benchmark::ConsoleReporter {
  public:
    void ReportRuns(const std::vector<Run> &runs) override {
        ConsoleReporter::ReportRuns(runs);
        for (const Run &run : runs) {
            if (run.run_type == Run::RT_Iteration) {
                ms_[run.benchmark_name()] = run.GetAdjustedRealTime();
            }
        }
    }
    void Finalize() override {
        ConsoleReporter::Finalize();
        const auto base = ms_.find("BM_Baseline_EncodeMapPng");
        if (base == ms_.end() || base->second <= 0.0) {
            return;
        }
        const auto pipe = ms_.find("BM_Big_Pipeline/iterations:3");
        const auto outs = ms_.find("BM_Big_DefaultOutputs/iterations:3");
        if (pipe != ms_.end() && outs != ms_.end() && pipe->second > 0.0) {
            std::printf("\n4.3 MP default outputs / pipeline: %.1f / %.1f ms = %.2f (issue 15: at most 1)\n",
                        outs->second, pipe->second, outs->second / pipe->second);
        }
        std::printf("\nratio vs baseline (PNG encoding of the bare map, %.1f ms):\n", base->second);
        for (const auto &[name, ms] : ms_) {
            std::printf("  %-36s %9.1f ms  %6.2fx%s\n", name.c_str(), ms, ms / base->second,
                        name.rfind("BM_AllLayers", 0) == 0
                            ? (ms < 1000.0 ? "  (target < 1 s: met)" : "  (target < 1 s: MISSED)")
                            : "");
        }
    }

  private:
    std::map<std::string, double> ms_;
};

} // namespace

int main(int argc, char **argv) {
    benchmark::Initialize(&argc, argv);
    registerMapBenchmarks();
    bigMap();
    RatioReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    benchmark::Shutdown();
    return 0;
}
