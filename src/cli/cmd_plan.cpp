// areagraph plan / bench-plan (issue 4): path queries with the grid, astar and voronoi planners, and the
// Table-I style benchmark over random start/goal pairs.
#include "ag/errors.hpp"
#include "ag/fs_util.hpp"
#include "ag/map_io.hpp"
#include "ag/params.hpp"
#include "ag/parse_number.hpp"
#include "ag/passage_graph.hpp"
#include "ag/pipeline.hpp"
#include "ag/plan.hpp"
#include "ag/plan_bench.hpp"
#include "ag/plan_json.hpp"
#include "ag/planning.hpp"
#include "ag/render/figure.hpp"
#include "ag/render/style.hpp"
#include "cli_util.hpp"
#include "commands.hpp"
#include "figure_flags.hpp"
#include "map_flags.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ag::cli {

namespace {

/// Options shared by plan and bench-plan (map, pipeline parameters, output folder).
struct MapOptions {
    std::string map;
    std::string outDir;
    MapFlags flags;                ///< --config, --set, --resolution, --door-width, --corridor-width (as run)
    double robotRadiusM = 0.0;     ///< used only when robotRadiusGiven
    bool robotRadiusGiven = false; ///< --robot-radius was on the command line
};

struct PlanOptions {
    MapOptions m;
    std::string from;
    std::string to;
    std::string units = "m";
    std::string planner = "all";
    bool json = false;
    FigureFlags fig; ///< as run's; figure.* gets the style's layers plus paths
};

struct BenchOptions {
    MapOptions m;
    int pairs = 100;
    unsigned seed = 1;
};

/// --config, --door-width / --corridor-width, then --robot-radius, then every --set in order, then validate() (the
/// same order as `run`).
Params effectiveParams(const MapOptions &opt) {
    return paramsFromFlags(opt.flags, [&opt](Params &p) {
        if (opt.robotRadiusGiven) {
            if (!std::isfinite(opt.robotRadiusM) || opt.robotRadiusM < 0.0) {
                throw UsageError("--robot-radius: value " + fmt(opt.robotRadiusM, 6) + " must be >= 0");
            }
            setParam(p, "plan.robot_radius_m", fmt(opt.robotRadiusM, 9));
        }
    });
}

/// Everything a query needs, built once: the pipeline result and the planning stage.
struct Session {
    Params params;
    PipelineResult result;
    std::string outDir;
    Planning planning;
};

/// Loads the map, runs the pipeline and the planning stage (with the Passage Graphs that are needed).
/// `precheck` runs on the loaded map before the pipeline, so a bad query costs no pipeline run.
Session prepare(const MapOptions &opt, const PlanningNeeds &needs, BuildContext &ctx,
                const std::function<void(const OccupancyGrid &)> &precheck = {}) {
    Session s;
    s.params = effectiveParams(opt);
    const OccupancyGrid grid = loadMapWithFlags(opt.map, opt.flags, s.params);
    if (precheck) {
        precheck(grid);
    }
    s.outDir = outputFolder(opt.outDir, grid.meta, "plan");
    ensureDir(s.outDir);
    s.result = runPipeline(grid, s.params, ctx);
    const AreaGraph &ag = s.result.areaGraph;
    ctx.info("map " + grid.meta.name + ": " + std::to_string(grid.meta.width) + " x " +
             std::to_string(grid.meta.height) + " cells, " + std::to_string(ag.areas.size()) + " areas, " +
             std::to_string(ag.passages.size()) + " passages");
    s.planning = buildPlanning(s.result, s.params.plan, ctx, needs);
    return s;
}

/// "X,Y" -> point. @throws UsageError naming the flag.
Point2 parseXY(const std::string &flag, const std::string &text) {
    const auto comma = text.find(',');
    if (comma == std::string::npos) {
        throw UsageError(flag + " '" + text + "': expected X,Y (e.g. 1.5,-2.0)");
    }
    auto num = [&](const std::string &part) {
        double v = 0.0;
        if (!parseNumber(part, v)) {
            throw UsageError(flag + " '" + text + "': '" + part + "' is not a number");
        }
        return v;
    };
    return {num(text.substr(0, comma)), num(text.substr(comma + 1))};
}

/// Units of --from/--to and of the printed path. Pixels are (column, row): integer values are cell centres.
struct Units {
    bool metres = true;
    [[nodiscard]] Point2 toPx(const MapMeta &m, Point2 p) const {
        return metres ? m.toPixel(p) : Point2{p.x + 0.5, p.y + 0.5};
    }
};

/// The planner as the paper names it (Table I).
const char *paperName(PlannerKind k) {
    switch (k) {
    case PlannerKind::kAStar:
        return "A*-P";
    case PlannerKind::kVoronoi:
        return "Voro-P";
    case PlannerKind::kGrid:
        break;
    }
    return "grid A*";
}

render::PlanOverlay overlayFor(const Session &s, const std::vector<PlanResult> &results, Point2 start, Point2 goal) {
    render::PlanOverlay ov;
    for (const PlanResult &r : results) {
        if (r.found) {
            ov.paths.push_back(r.path);
            // "Voro-P (voronoi): 23.41 m, 1.2 ms": the paper's name, the --planner name, length and query time.
            ov.names.push_back(std::string(paperName(r.planner)) + " (" + plannerName(r.planner) +
                               "): " + fmt(r.lengthM, 2) + " m, " + fmt(r.timeMs, r.timeMs < 10.0 ? 2 : 0) + " ms");
        }
    }
    ov.hasEnds = true;
    ov.start = start;
    ov.goal = goal;
    const Planning &pl = s.planning;
    const render::PlanOverlay graph = passageGraphOverlay(pl.hasVoronoi || !pl.hasAStar ? pl.voronoi : pl.astar);
    ov.passageVertices = graph.passageVertices;
    ov.passageEdges = graph.passageEdges;
    return ov;
}

/// Writes figure.{png,svg,pdf} (the --format list; the style's or --layers' layers, plus paths), plan.png (the
/// PNG figure) and layers/paths.png (the `paths` layer alone, in the figure's frame). The other layers/NAME.png
/// of a run in the same folder are left as they are.
std::vector<std::string> writePlanFigures(const Session &s, const render::PlanOverlay &ov, const FigureFlags &flags) {
    render::FigureOptions fo = figureOptionsFrom(flags, "png,svg,pdf");
    if (flags.layers.empty()) {
        fo.layers = fo.style.layers;
        fo.layers.push_back("paths");
    }
    fo.layerPngs = false;
    std::vector<std::string> written = render::writeFigures(s.result, ov, fo, s.outDir);
    render::FigureOptions png = fo;
    png.formats = {"png"};
    writeFileAtomic(s.outDir + "/plan.png", render::renderFigure(render::Format::kPng, s.result, ov, png));
    written.emplace_back("plan.png");
    ensureDir(s.outDir + "/layers");
    writeFileAtomic(s.outDir + "/layers/paths.png", render::renderLayerPng("paths", s.result, ov, png));
    written.emplace_back("layers/paths.png");
    return written;
}

void planCommand(const PlanOptions &opt) {
    if (opt.units != "m" && opt.units != "px") {
        throw UsageError("--units '" + opt.units + "': expected m or px");
    }
    std::vector<PlannerKind> kinds;
    if (opt.planner == "all") {
        kinds = {PlannerKind::kGrid, PlannerKind::kAStar, PlannerKind::kVoronoi};
    } else {
        kinds = {parsePlannerKind(opt.planner)};
    }
    const Point2 fromIn = parseXY("--from", opt.from);
    const Point2 toIn = parseXY("--to", opt.to);
    const Units units{opt.units == "m"};
    BuildContext ctx;
    ctx.log = logLine;
    auto has = [&](PlannerKind k) { return std::find(kinds.begin(), kinds.end(), k) != kinds.end(); };
    // Outside the map or on a non-free cell of the map as loaded: refused before the pipeline runs.
    auto precheck = [&](const OccupancyGrid &g) {
        PlanGrid raw;
        raw.meta = g.meta;
        raw.traversable.resize(g.cells.size());
        for (size_t i = 0; i < g.cells.size(); ++i) {
            raw.traversable[i] = g.cells[i] == Cell::kFree ? 1 : 0;
        }
        raw.clearancePx.assign(g.cells.size(), 0.0f);
        queryCell(raw, units.toPx(g.meta, fromIn), "start --from " + opt.from);
        queryCell(raw, units.toPx(g.meta, toIn), "goal --to " + opt.to);
    };
    // The voronoi Passage Graph is cheap and feeds the passage-graph layer, so it is always built.
    const Session s = prepare(opt.m, PlanningNeeds{has(PlannerKind::kAStar), true}, ctx, precheck);
    const MapMeta &meta = s.planning.grid.meta;
    const Point2 startPx = units.toPx(meta, fromIn);
    const Point2 goalPx = units.toPx(meta, toIn);
    // Denoising and the robot radius may still close a cell.
    queryCell(s.planning.grid, startPx, "start --from " + opt.from);
    queryCell(s.planning.grid, goalPx, "goal --to " + opt.to);

    PlanWorkspace ws;
    std::vector<PlanResult> results;
    for (const PlannerKind k : kinds) {
        results.push_back(planPath(k, s.planning, startPx, goalPx, s.params.plan, ws));
    }
    const nlohmann::json doc = planJson(results, meta, units.metres);
    const std::vector<std::string> figs = writePlanFigures(s, overlayFor(s, results, startPx, goalPx), opt.fig);
    writeFileAtomic(s.outDir + "/plan.json", doc.dump(2) + "\n");
    if (opt.json) {
        std::cout << doc.dump() << std::endl;
    } else {
        std::printf("%-8s %-5s %10s %9s %6s  %s\n", "planner", "found", "length_m", "time_ms", "areas", "note");
        for (const PlanResult &r : results) {
            std::printf("%-8s %-5s %10s %9.3f %6zu  %s\n", plannerName(r.planner), r.found ? "yes" : "no",
                        r.found ? fmt(r.lengthM, 3).c_str() : "-", r.timeMs, r.areas.size(), r.note.c_str());
        }
        std::fflush(stdout);
    }
    std::string files;
    for (const std::string &f : figs) {
        files += ", " + f;
    }
    logLine("wrote " + s.outDir + "/: plan.json" + files);
    for (const PlanResult &r : results) {
        if (!r.found) {
            throw Error(ExitCode::kNoPath, std::string("plan: ") + plannerName(r.planner) + ": " + r.note);
        }
    }
}

void benchCommand(const BenchOptions &opt) {
    if (opt.pairs < 1 || opt.pairs > 1000000) {
        throw UsageError("--pairs: value " + std::to_string(opt.pairs) + " must be in [1, 1000000]");
    }
    BuildContext ctx;
    ctx.log = logLine;
    const Session s = prepare(opt.m, PlanningNeeds{true, true}, ctx);
    const MapMeta &meta = s.planning.grid.meta;
    if (s.planning.grid.components < 1) {
        throw InputError("bench-plan: " + (opt.m.map.empty() ? std::string("default map") : opt.m.map) +
                         ": no free space to plan in");
    }
    const PlanBench bench = benchPlanners(s.planning, s.params.plan, opt.pairs, opt.seed);
    writeFileAtomic(s.outDir + "/bench_plan.csv", benchPlanCsv(bench, meta));
    writeFileAtomic(s.outDir + "/bench_plan.json",
                    benchPlanJson(bench, s.planning, s.params.plan, opt.pairs, opt.seed).dump(2) + "\n");

    auto num = [](double v, int d) { return std::isfinite(v) ? fmt(v, d) : std::string("-"); };
    std::printf("map %s (%d x %d, %.3f m/px), %d pairs, seed %u\n", meta.name.c_str(), meta.width, meta.height,
                meta.resolutionM, opt.pairs, opt.seed);
    std::printf("Passage Graph build: astar %.1f ms, voronoi %.1f ms (planning grid %.1f ms)\n",
                s.planning.astar.buildMs, s.planning.voronoi.buildMs, s.planning.gridMs);
    for (const auto &[title, sums] :
         {std::pair<const char *, const std::array<PlanBenchSummary, 3> *>{"all pairs", &bench.all},
          {"long pairs (top quarter by grid length)", &bench.longest}}) {
        std::printf("\n%s:\n%-8s %6s %6s %11s %11s %11s %7s %10s %10s %9s\n", title, "planner", "found", "fallbk",
                    "med_len_m", "med_time_ms", "max_time_ms", "areas", "len/grid", "worst", "speedup");
        for (size_t k = 0; k < kBenchPlanners.size(); ++k) {
            const PlanBenchSummary &j = (*sums)[k];
            std::printf("%-8s %6d %6d %11s %11s %11s %7s %10s %10s %9s\n", plannerName(kBenchPlanners[k]), j.found,
                        j.fallbacks, num(j.medianLengthM, 3).c_str(), num(j.medianTimeMs, 4).c_str(),
                        num(j.maxTimeMs, 3).c_str(), num(j.medianAreasCrossed, 1).c_str(),
                        num(j.lengthRatioMedian, 4).c_str(), num(j.lengthRatioWorst, 4).c_str(),
                        num(j.speedupMedian, 1).c_str());
        }
    }
    std::fflush(stdout);
    logLine("wrote " + s.outDir + "/: bench_plan.csv, bench_plan.json");
}

/// @return the --robot-radius option (its count() tells whether it was given).
CLI::Option *addMapOptions(CLI::App *cmd, MapOptions &m) {
    cmd->add_option("MAP", m.map, "ROS map_server YAML or bare PGM/PNG (default: the embedded office map)");
    cmd->add_option("-o,--out", m.outDir, "output folder (default: out/<map name>/)");
    addMapFlags(cmd, m.flags, "plan.min_clearance_m=0.2");
    return cmd->add_option("--robot-radius", m.robotRadiusM,
                           "robot radius [m]: obstacles are inflated by it (sets plan.robot_radius_m; default 0)");
}

} // namespace

void registerPlan(CLI::App &app) {
    auto opt = std::make_shared<PlanOptions>();
    CLI::App *cmd = app.add_subcommand(
        "plan", "Plan a path from --from to --to with the grid, astar and/or voronoi planner (runs the pipeline "
                "first); writes plan.json, figure.{png,svg,pdf} (layers plus paths), plan.png and layers/paths.png "
                "into DIR");
    CLI::Option *radius = addMapOptions(cmd, opt->m);
    cmd->add_option("--from", opt->from, "start X,Y (metres in the map's world frame, or column,row with --units px)")
        ->required();
    cmd->add_option("--to", opt->to, "goal X,Y")->required();
    cmd->add_option("--units", opt->units, "units of --from/--to and of the printed path: m (default) or px");
    cmd->add_option("--planner", opt->planner, "grid, astar, voronoi or all (default)");
    cmd->add_flag("--json", opt->json, "print one JSON object {\"planners\":[...]} on stdout");
    addFigureFlags(cmd, opt->fig, "png,svg,pdf");
    cmd->callback([opt, radius]() {
        opt->m.robotRadiusGiven = radius->count() > 0;
        planCommand(*opt);
    });

    auto bopt = std::make_shared<BenchOptions>();
    CLI::App *bench = app.add_subcommand(
        "bench-plan", "Benchmark the planners on random start/goal pairs in free space (Table I of the paper); "
                      "writes bench_plan.csv and bench_plan.json into DIR");
    CLI::Option *bradius = addMapOptions(bench, bopt->m);
    bench->add_option("--pairs", bopt->pairs, "number of random start/goal pairs (default 100)");
    bench->add_option("--seed", bopt->seed, "random seed (default 1)");
    bench->callback([bopt, bradius]() {
        bopt->m.robotRadiusGiven = bradius->count() > 0;
        benchCommand(*bopt);
    });
}

} // namespace ag::cli
