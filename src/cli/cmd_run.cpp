// areagraph run (issue 2): map -> pipeline -> areagraph.json, labels.png, overview.png (+ figures, plans,
// exports, report added by other parts at the HOOK lines).
//
// How other parts plug in (small str_replace edits, one per HOOK line; keep the HOOK comment in place):
//   HOOK-FIELDS(x)   add fields to RunOptions (your option values)
//   HOOK-OPTIONS(x)  add CLI11 options bound to `opt->...` in registerRun
//   HOOK(x)          add your step in runCommand; available there:
//                      const RunOptions &opt      parsed options
//                      RunState &st               st.result (PipelineResult), st.params (effective Params),
//                                                 st.outDir (the staging folder, renamed onto the output
//                                                 folder at the end; fs_util.hpp StagedDir), st.score (optional GT
//                                                 scores), st.doc (the JSON document; written after HOOK(plan), so plan
//                                                 may add to it), st.writeFile(name, bytes) atomic write into st.outDir
//                      BuildContext &ctx          ctx.info(...) logs a line to stderr
//   Throw ag::Error subclasses (errors.hpp) on failure; main maps them to exit codes.
#include "ag/errors.hpp"
#include "ag/eval.hpp"
#include "ag/fs_util.hpp"
#include "ag/map_io.hpp"
#include "ag/params.hpp"
#include "ag/pipeline.hpp"
#include "ag/result_json.hpp"
#include "cli_util.hpp"
#include "commands.hpp"
#include "figure_flags.hpp"
#include "map_flags.hpp"
// HOOK-INCLUDES: other parts add their headers below this line.
#include "ag/export/export.hpp"
#include "ag/passage_graph.hpp"
#include "ag/planning.hpp"
#include "ag/render/figure.hpp"
#include "ag/report/report.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <malloc.h>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <tbb/task_group.h>
#include <thread>
#include <vector>

namespace ag::cli {

namespace {

struct RunOptions {
    std::string map;    ///< map YAML or bare image; empty = embedded default map
    std::string outDir; ///< empty = out/<map name>/ (map_flags.hpp: outputFolder)
    MapFlags flags;     ///< --config, --set, --resolution, --door-width, --corridor-width
    std::string gt;     ///< ground-truth image
    // HOOK-FIELDS(render)
    FigureFlags fig; ///< --style, --layers, --format, --scale, --dpi, --crop/--no-crop, --width, --height
    // HOOK-FIELDS(plan)
    // HOOK-FIELDS(export)
    std::string exportList = "all"; ///< --export: formats written next to areagraph.json
    std::string osmOrigin;          ///< --osm-origin LAT,LON of the world origin in areagraph.osm
    // HOOK-FIELDS(report)
};

struct RunState {
    Params params;
    std::string outDir;
    PipelineResult result;
    std::optional<SegmentationScore> score;
    nlohmann::json doc;
    std::vector<std::string> written; ///< file names written into outDir, in order

    /// Writes `bytes` to outDir/name atomically and records it for the final log line.
    void writeFile(const std::string &name, const std::string &bytes) {
        writeFileAtomic(outDir + "/" + name, bytes);
        written.push_back(name);
    }
};

void logSummary(const RunState &st) {
    const PipelineResult &r = st.result;
    const MapMeta &m = r.grid.meta;
    logLine("map " + m.name + ": " + std::to_string(m.width) + " x " + std::to_string(m.height) + " cells, " +
            fmt(m.resolutionM, 4) + " m/cell");
    logLine("alpha (" + r.rooms.alphaSource + "): R = " + fmt(r.rooms.radiusPx, 2) + " px (" +
            fmt(m.resolutionM * r.rooms.radiusPx, 3) + " m), alpha = " + fmt(r.rooms.alphaPx2, 2) + " px^2 - " +
            r.rooms.alphaReason);
    const VoronoiStats &s = r.voronoi.stats;
    logLine("counts: " + std::to_string(s.sites) + " sites, Voronoi " + std::to_string(s.rawVertices) + " vertices / " +
            std::to_string(s.rawEdges) + " edges -> Topology Graph " + std::to_string(r.voronoi.graph.vertices.size()) +
            " vertices / " + std::to_string(r.voronoi.graph.edges.size()) + " edges, " +
            std::to_string(r.rooms.rooms.size()) + " rooms, " + std::to_string(r.areaGraph.areas.size()) + " areas, " +
            std::to_string(r.areaGraph.passages.size()) + " passages");
}

/// The `timings` object of areagraph.json (as result_json writes it: ms per stage, summed over repeats, and the
/// total), for every part of the command timed so far.
nlohmann::json timingsObject(const std::vector<StageTiming> &timings) {
    nlohmann::json out = nlohmann::json::object();
    double total = 0.0;
    for (const StageTiming &tm : timings) {
        out[tm.stage] = (out.contains(tm.stage) ? out[tm.stage].get<double>() : 0.0) + tm.ms;
        total += tm.ms;
    }
    for (auto &[k, v] : out.items()) {
        v = std::round(v.get<double>() * 1e3) / 1e3;
    }
    out["total"] = std::round(total * 1e3) / 1e3;
    return out;
}

/// Where each share of the command's timings lies (indices into the timings): startup [0, pipelineBegin), the
/// pipeline (load and steps 1-5) [pipelineBegin, pipelineEnd), the planning stage (step 6, built only when an output
/// reads it) [planningBegin, planningEnd), the overlap of the stages that ran at the same time (the entries named
/// `overlap`, negative) and the outputs (all the rest: labels, figures, exports, areagraph.json, report, freeing
/// the results, the staging folder's commit).
struct TimingShares {
    size_t pipelineBegin = 0;
    size_t pipelineEnd = 0;
    size_t planningBegin = 0;
    size_t planningEnd = 0;
};

/// The log's timing line: every stage and output, then each share and the total.
void logTimings(const std::vector<StageTiming> &timings, const TimingShares &sh) {
    std::string t = "timings:";
    double total = 0.0;
    double startup = 0.0;
    double pipeline = 0.0;
    double planning = 0.0;
    double overlap = 0.0;
    for (size_t i = 0; i < timings.size(); ++i) {
        t += " " + timings[i].stage + " " + fmt(timings[i].ms, 1) + " ms,";
        total += timings[i].ms;
        startup += i < sh.pipelineBegin ? timings[i].ms : 0.0;
        pipeline += i >= sh.pipelineBegin && i < sh.pipelineEnd ? timings[i].ms : 0.0;
        planning += i >= sh.planningBegin && i < sh.planningEnd ? timings[i].ms : 0.0;
        overlap += timings[i].stage == "overlap" ? timings[i].ms : 0.0;
    }
    logLine(t + " startup " + fmt(startup, 1) + " ms, pipeline " + fmt(pipeline, 1) + " ms, planning " +
            fmt(planning, 1) + " ms, outputs " + fmt(total - startup - pipeline - planning - overlap, 1) +
            " ms, in parallel " + fmt(overlap, 1) + " ms, total " + fmt(total, 1) + " ms");
}

double msSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// The figures' fonts (render::preloadFonts), loaded on a thread of its own while the pipeline runs, when the
/// machine's second core is mostly idle: the first text a figure measured took 17-20 ms of every run's critical
/// path. Joined before the outputs, and when the command throws before them.
class FontPreload {
  public:
    explicit FontPreload(const render::FigureOptions &fo) {
        if (!fo.formats.empty()) {
            thread_ = std::jthread([this, style = fo.style] {
                const auto t0 = std::chrono::steady_clock::now();
                try {
                    render::preloadFonts(style);
                } catch (...) {
                    // Nothing lost: the figures load the fonts themselves (and report what fails).
                }
                ms_ = msSince(t0);
            });
        }
    }

    /// Waits for it, and adds its timings: `fonts` (its own time) and, negative, the part of it that ran beside the
    /// command's thread as `overlap`, so the two add up to the time waited here.
    void joinInto(std::vector<StageTiming> &timings) {
        if (!thread_.joinable()) {
            return;
        }
        const auto tw = std::chrono::steady_clock::now();
        thread_.join();
        const double waited = msSince(tw);
        const double own = std::max(ms_, waited);
        timings.push_back({"fonts", own});
        timings.push_back({"overlap", waited - own});
    }

  private:
    double ms_ = 0.0;
    std::jthread thread_; // declared last: joined before ms_ goes
};

void runCommand(const RunOptions &opt, const ProcessStart &start) {
    BuildContext ctx;
    ctx.log = logLine;
    RunState st;

    // Parameters and flags first: a usage error must not cost a pipeline run.
    st.params = paramsFromFlags(opt.flags);

    // Input data: the map, then the ground truth (checked before any work is done).
    const auto t0 = std::chrono::steady_clock::now();
    // Everything before this line: the process's start (loading the shared libraries, static initialisation),
    // parsing the command line and the parameters.
    const double startupMs =
        start.beforeMainMs + std::chrono::duration<double, std::milli>(t0 - start.mainEntry).count();
    OccupancyGrid grid = loadMapWithFlags(opt.map, opt.flags, st.params);
    std::vector<uint8_t> gt;
    if (!opt.gt.empty()) {
        int gw = 0;
        int gh = 0;
        gt = loadGreyImage(opt.gt, gw, gh);
        if (gw != grid.meta.width || gh != grid.meta.height) {
            throw InputError("run: " + opt.gt + ": ground truth is " + std::to_string(gw) + " x " + std::to_string(gh) +
                             " but the map is " + std::to_string(grid.meta.width) + " x " +
                             std::to_string(grid.meta.height));
        }
    }

    // Figure and export choices, so the planning stage is built only when an output reads it.
    render::FigureOptions fo = figureOptionsFrom(opt.fig, "png,svg,pdf");
    if (!opt.gt.empty() && opt.fig.layers.empty()) {
        // With a ground truth the figure shows where the segmentation is wrong, over the style's layers.
        fo.layers = fo.style.layers;
        fo.layers.push_back("errors");
    }
    const std::vector<ExportFormat> exportFormats = parseExportFormats(opt.exportList);
    const std::vector<std::string> layers = render::effectiveLayers(fo);
    const bool figureNeedsPlanning =
        !fo.formats.empty() && std::find(layers.begin(), layers.end(), std::string("passage-graph")) != layers.end();
    // The graph exports (GraphML, dot) read the Passage Graph; the others do not wait for it.
    std::vector<ExportFormat> graphFormats;
    std::vector<ExportFormat> otherFormats;
    for (const ExportFormat f : exportFormats) {
        (f == ExportFormat::kGraphMl || f == ExportFormat::kDot ? graphFormats : otherFormats).push_back(f);
    }
    const bool exportNeedsPlanning = !graphFormats.empty();

    // Output folder: checked (or refused) before the pipeline runs. Everything is written into a staging folder
    // beside it that replaces it at the end, so a failed run leaves no new folder and an old one as it was.
    StagedDir staged(outputFolder(opt.outDir, grid.meta, "run"));
    st.outDir = staged.path();
    const double loadMs = msSince(t0); // the map, the ground truth, the output folder's check

    // Once the inputs and the output folder are checked (a run refused before this point loads no fonts).
    FontPreload fonts(fo);
    st.result = runPipeline(grid, st.params, ctx);
    std::vector<StageTiming> &timings = st.result.timings;
    timings.insert(timings.begin(), StageTiming{"load_map", loadMs});
    timings.insert(timings.begin(), StageTiming{"startup", startupMs});
    TimingShares shares;
    shares.pipelineBegin = 1;
    shares.pipelineEnd = timings.size();
    fonts.joinInto(timings);
    // Every later part of the command is timed too, so the logged timings add up to its wall time.
    auto timedInto = [&staged](std::vector<StageTiming> &into, const char *stage, const auto &work) {
        const auto ts = std::chrono::steady_clock::now();
        try {
            work();
        } catch (const OutputError &e) {
            throw OutputError(staged.inTarget(e.what())); // name the folder the user asked for
        }
        into.push_back({stage, msSince(ts)});
    };
    auto timed = [&](const char *stage, const auto &work) { timedInto(timings, stage, work); };

    std::vector<uint16_t> labels;
    SegmentationErrors errors;
    timed("labels", [&] {
        labels = labelsImage(st.result.areaGraph);
        if (!opt.gt.empty()) {
            const GroundTruthRooms gtRooms = groundTruthFromGrey(gt, grid.meta.width, grid.meta.height);
            st.score = scoreRooms(gtRooms, labels).score;
            // Where it is wrong: the `errors` layer and the report's per-room table (same best segments).
            errors = classifyErrors(gtRooms, labels);
        }
    });
    logSummary(st);

    // HOOK(plan): passage graph
    // Step 6, the planning stage, for the passage-graph layer and the passage_graph.* exports (only if one is
    // written). It runs as a task, with the graph exports after it, while this thread writes the outputs that do
    // not read it (on the machine's other core; the files are independent). The stages' own times are
    // logged as they are, and the time they ran at the same time as one negative `overlap` entry, so the timings
    // still add up to the command's wall time.
    const auto sectionStart = std::chrono::steady_clock::now();
    Planning planning;
    std::vector<StageTiming> planTimings; // plan_grid, passage_graph_voronoi, then the graph exports' "export"
    size_t planStages = 0;
    std::vector<std::string> graphFiles;
    std::exception_ptr planFailed;
    auto planWork = [&] {
        try {
            BuildContext pctx;
            pctx.log = logLine;
            planning = buildPlanning(st.result, st.params.plan, pctx);
            planTimings = std::move(pctx.timings);
            planStages = planTimings.size();
            if (!graphFormats.empty()) {
                timedInto(planTimings, "export", [&] {
                    ExportOptions ex;
                    ex.formats = graphFormats;
                    ex.passageGraph = planning.hasVoronoi ? &planning.voronoi : nullptr;
                    ex.planPassageGraph = false; // the planning stage above is the only build
                    graphFiles = writeExports(st.result, st.outDir, ex);
                });
            }
        } catch (...) {
            planFailed = std::current_exception();
        }
    };
    std::vector<StageTiming> mainTimings;   // write (labels.png), figures
    std::vector<StageTiming> exportTimings; // the exports that do not read the Passage Graph
    std::vector<StageTiming> docTimings;
    std::vector<std::string> otherFiles;
    std::vector<std::string> figureFiles;
    render::PlanOverlay planOverlay;
    {
        // A TBB task, so the figures' files (TBB tasks too) take both cores when it is done and one while it runs.
        // Declared last, so it is waited for (also when this thread throws) before what it writes to goes away.
        tbb::task_group planTask;
        bool planRunning = false;
        auto joinPlanning = [&] {
            if (planRunning) {
                planTask.wait();
                planRunning = false;
                if (planFailed) {
                    std::rethrow_exception(planFailed);
                }
                planOverlay = passageGraphOverlay(planning.voronoi);
            }
        };
        if (figureNeedsPlanning || exportNeedsPlanning) {
            planTask.run(planWork);
            planRunning = true;
        }
        // areagraph.json's document (all but its timings) and the exports that do not read the Passage Graph read
        // only the pipeline result: tasks too, taken by whichever thread is free (the figures start at once).
        tbb::task_group sideTasks;
        sideTasks.run([&] {
            timedInto(docTimings, "write", [&] {
                st.doc = areaGraphJson(st.result, st.score ? &*st.score : nullptr);
                if (!errors.empty()) {
                    st.doc["room_errors"] = roomErrorsJson(errors);
                }
            });
        });
        // HOOK(export): exports (those that do not read the Passage Graph; the graph exports follow planning)
        sideTasks.run([&] {
            timedInto(exportTimings, "export", [&] {
                ExportOptions ex;
                ex.formats = otherFormats;
                ex.planPassageGraph = false;
                if (!opt.osmOrigin.empty()) {
                    ex.osm = parseOsmOrigin(opt.osmOrigin);
                }
                otherFiles = writeExports(st.result, st.outDir, ex);
            });
        });

        // The core outputs; each file is written to a temporary name and renamed (fs_util.hpp).
        timedInto(mainTimings, "write",
                  [&] { st.writeFile("labels.png", encodeLabelPng(labels, grid.meta.width, grid.meta.height)); });

        // HOOK(render): figures
        if (figureNeedsPlanning) {
            joinPlanning();
        }
        planOverlay.errors = errors;
        timedInto(mainTimings, "figures", [&] {
            // overview.png with them: where figure.png starts with its layers, they are drawn once for both.
            render::FigureOptions withOverview = fo;
            withOverview.overview = true;
            const std::vector<std::string> names =
                render::writeFigures(st.result, planOverlay, withOverview, st.outDir);
            size_t layerPngs = 0;
            size_t legendPngs = 0;
            for (const std::string &name : names) {
                if (name.rfind("layers/", 0) == 0) {
                    ++layerPngs;
                } else if (name.rfind("legend/", 0) == 0) {
                    ++legendPngs;
                } else {
                    figureFiles.push_back(name);
                }
            }
            if (layerPngs > 0) {
                figureFiles.push_back("layers/*.png (" + std::to_string(layerPngs) + ")");
            }
            if (legendPngs > 0) {
                figureFiles.push_back("legend/*.png (" + std::to_string(legendPngs) + ")");
            }
        });
        joinPlanning(); // its errors name the target folder already (timedInto)
        sideTasks.wait();
    }
    planOverlay.errors = std::move(errors);
    const double sectionMs = msSince(sectionStart);

    // The timings in the order the outputs were written before they ran in parallel: labels.png, planning,
    // figures, exports.
    double sectionSum = 0.0;
    for (const StageTiming &t : mainTimings) {
        sectionSum += t.ms;
    }
    for (const StageTiming &t : planTimings) {
        sectionSum += t.ms;
    }
    for (const auto *part : {&docTimings, &exportTimings}) {
        for (const StageTiming &t : *part) {
            sectionSum += t.ms;
        }
    }
    timings.push_back(mainTimings[0]); // write (labels.png)
    shares.planningBegin = timings.size();
    timings.insert(timings.end(), planTimings.begin(), planTimings.begin() + static_cast<std::ptrdiff_t>(planStages));
    shares.planningEnd = timings.size();
    timings.push_back(mainTimings[1]);   // figures
    timings.push_back(exportTimings[0]); // export (not reading the Passage Graph)
    timings.insert(timings.end(), planTimings.begin() + static_cast<std::ptrdiff_t>(planStages), planTimings.end());
    timings.insert(timings.end(), docTimings.begin(), docTimings.end()); // write (areagraph.json's document)
    timings.push_back({"overlap", sectionMs - sectionSum});
    st.written.insert(st.written.end(), figureFiles.begin(), figureFiles.end());
    // Export files in the order of --export, as one call wrote them.
    for (const ExportFormat f : exportFormats) {
        for (const std::string &name : exportFileNames(f)) {
            if (std::find(otherFiles.begin(), otherFiles.end(), name) != otherFiles.end() ||
                std::find(graphFiles.begin(), graphFiles.end(), name) != graphFiles.end()) {
                st.written.push_back(name);
            }
        }
    }

    // areagraph.json after the outputs, so its timings hold them; its own writing goes to the log line.
    // HOOK(report): report.html
    // Written last, so it finds every figure; rebuilt any time by `areagraph report DIR`. The two files read only
    // the document, so they are written at once; and nothing reads the pipeline result or the planning stage any
    // more: they are freed, and the memory given back to the system, meanwhile instead of at exit, where that took
    // 5-35 ms of wall time (strace: last log line to the end of the process) that no timing showed.
    st.doc["timings"] = timingsObject(timings);
    std::vector<StageTiming> log = std::move(timings);
    {
        struct Done {
            PipelineResult result;
            Planning planning;
            OccupancyGrid grid;
            std::vector<uint16_t> labels;
        };
        auto done =
            std::make_unique<Done>(Done{std::move(st.result), std::move(planning), std::move(grid), std::move(labels)});
        // The document too, by whichever of its two readers (areagraph.json, report.html) ends last: at the end of
        // the command it took 10-20 ms (willow-full) that no timing showed.
        auto doc = std::make_unique<nlohmann::json>(std::move(st.doc));
        std::atomic<int> docReaders{2};
        std::vector<StageTiming> docFreeTiming; // written by that reader only
        auto doneReading = [&] {
            if (docReaders.fetch_sub(1, std::memory_order_acq_rel) == 1) {
                timedInto(docFreeTiming, "free", [&] { doc.reset(); });
            }
        };
        const auto ts = std::chrono::steady_clock::now();
        std::vector<StageTiming> jsonTiming;
        std::vector<StageTiming> freeTiming;
        // Waited for before `done` and `doc` go (declared after them), also when the report throws.
        tbb::task_group tail;
        tail.run([&] {
            timedInto(jsonTiming, "write", [&] { writeFileAtomic(st.outDir + "/areagraph.json", dumpJson(*doc)); });
            doneReading();
        });
        tail.run([&] {
            timedInto(freeTiming, "free", [&] {
                done.reset();
                malloc_trim(0);
            });
        });
        std::vector<StageTiming> reportTiming;
        timedInto(reportTiming, "report", [&] {
            writeFileAtomic(st.outDir + "/report.html", report::runReportHtml(*doc, report::scanFigures(st.outDir)));
        });
        doneReading();
        tail.wait();
        double sum = 0.0;
        for (const auto *part : {&jsonTiming, &reportTiming, &freeTiming, &docFreeTiming}) {
            log.insert(log.end(), part->begin(), part->end());
            sum += part->front().ms;
        }
        log.push_back({"overlap", msSince(ts) - sum});
        st.written.push_back("areagraph.json");
        st.written.push_back("report.html");
    }

    const auto tc = std::chrono::steady_clock::now();
    try {
        staged.commit();
    } catch (const OutputError &e) {
        throw OutputError("run: " + std::string(e.what()));
    }
    log.push_back({"commit", msSince(tc)});
    logTimings(log, shares);
    if (st.score) {
        std::cout << scoreText(*st.score);
    }
    std::string files;
    for (const std::string &f : st.written) {
        files += (files.empty() ? "" : ", ") + f;
    }
    logLine("wrote " + staged.target() + "/: " + files);
}

} // namespace

void registerRun(CLI::App &app, const ProcessStart &start) {
    auto opt = std::make_shared<RunOptions>();
    CLI::App *cmd = app.add_subcommand("run", "Build the Area Graph of a map and write areagraph.json, labels.png, "
                                              "overview.png (and figures, exports, report) into DIR");
    cmd->add_option("MAP", opt->map, "ROS map_server YAML or bare PGM/PNG (default: the embedded office map)");
    cmd->add_option("-o,--out", opt->outDir, "output folder (default: out/<map name>/)");
    addMapFlags(cmd, opt->flags, "voronoi.clearance_m=0.2");
    cmd->add_option("--gt", opt->gt, "ground-truth image (scoring format) to score the segmentation against");
    // HOOK-OPTIONS(render)
    // Checked while parsing, so a bad style, layer or format is a usage error before any pipeline work.
    addFigureFlags(cmd, opt->fig, "png,svg,pdf");
    // HOOK-OPTIONS(plan)
    // HOOK-OPTIONS(export)
    // The checks run while parsing, so a bad value is a usage error before any pipeline work.
    cmd->add_option("--export", opt->exportList,
                    "exports next to areagraph.json: comma-separated geojson,osmag,graphml,dot,rosmap, "
                    "or all (default) or none")
        ->each([](const std::string &v) { parseExportFormats(v); });
    cmd->add_option("--osm-origin", opt->osmOrigin,
                    "LAT,LON [deg] of the world-frame origin in areagraph.osm (default 0,0)")
        ->each([](const std::string &v) { parseOsmOrigin(v); });
    // HOOK-OPTIONS(report)
    cmd->callback([opt, start]() { runCommand(*opt, start); });
}

} // namespace ag::cli
