// areagraph sweep / gallery / report (issue 5): argument parsing only; the work is in ag_report.
#include "ag/errors.hpp"
#include "ag/fs_util.hpp"
#include "ag/report/gallery.hpp"
#include "ag/report/report.hpp"
#include "ag/report/sweep.hpp"
#include "commands.hpp"
#include "map_flags.hpp"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <tuple>
#include <unistd.h>
#include <vector>

namespace ag::cli {

namespace {

namespace fs = std::filesystem;

struct SweepCliOptions {
    std::vector<std::string> maps;
    std::vector<std::string> params;
    int jobs = 0; ///< 0 = number of cores
    std::string gtDir;
    std::string gtPattern = report::kDefaultGtPattern;
    std::string outDir = "sweep";
    std::string shard = "1/1";
    bool resume = false;
    bool gtPatternGiven = false;
    MapFlags flags; ///< passed on to every job's `run`
};

std::string selfExe() {
    std::error_code ec;
    const fs::path p = fs::read_symlink("/proc/self/exe", ec);
    return ec ? std::string("/proc/self/exe") : p.string();
}

void sweepCommand(const SweepCliOptions &o) {
    std::vector<report::SweepParam> params;
    for (const std::string &spec : o.params) {
        params.push_back(report::parseSweepParam(spec));
    }
    report::checkSweepParams(params);
    // The flags every job gets are checked once here (a bad --config or --set is one usage error, not N failed
    // jobs). A job's swept value is a --set before them, so a flag fixing a swept key would win: refused.
    paramsFromFlags(o.flags);
    auto swept = [&](const std::string &key) {
        return std::any_of(params.begin(), params.end(), [&](const report::SweepParam &p) { return p.key == key; });
    };
    for (const auto &[flag, key, on] :
         {std::tuple<const char *, const char *, bool>{"--door-width", "rooms.door_width_m", o.flags.doorGiven()},
          {"--corridor-width", "rooms.corridor_width_m", o.flags.corridorGiven()}}) {
        if (on && swept(key)) {
            throw UsageError(std::string("sweep: ") + flag + " fixes " + key +
                             ", which --param sweeps; give one of them (each job would otherwise run with " + flag +
                             "'s value)");
        }
    }
    for (const std::string &kv : o.flags.sets) {
        const std::string key = kv.substr(0, kv.find('='));
        if (swept(key)) {
            throw UsageError("sweep: --set '" + kv + "' fixes " + key +
                             ", which --param sweeps; give one of them (each job would otherwise run with the --set "
                             "value)");
        }
    }
    if (o.gtPatternGiven && o.gtDir.empty()) {
        throw UsageError("--gt-pattern '" + o.gtPattern + "': needs --gt DIR (the folder the pattern is looked up in)");
    }
    report::checkGtPattern(o.gtPattern);
    if (o.jobs < 0) {
        throw UsageError("-j " + std::to_string(o.jobs) + ": must be >= 1");
    }
    report::SweepOptions opt;
    opt.exe = selfExe();
    opt.outDir = o.outDir;
    while (opt.outDir.size() > 1 && opt.outDir.back() == '/') {
        opt.outDir.pop_back();
    }
    opt.jobs = o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    opt.resume = o.resume;
    opt.shard = report::parseShard(o.shard);
    opt.extraArgs = mapFlagArgs(o.flags);
    opt.gtPattern = o.gtPattern;
    opt.progressBar = isatty(STDERR_FILENO) != 0;
    // Progress-bar redraws start with \r and carry their own line ends; log lines get one.
    opt.out = [](const std::string &s) { std::cerr << s << (!s.empty() && s[0] == '\r' ? "" : "\n") << std::flush; };
    const report::SweepSummary sum = report::runSweep(o.maps, params, o.gtDir, opt);
    std::cerr << "sweep: " << sum.ok << " ok, " << sum.failed << " failed";
    if (sum.skipped) {
        std::cerr << " (" << sum.skipped << " skipped by --resume)";
    }
    std::cerr << "; wrote " << opt.outDir << "/index.html, results.csv, results.json\n";
    if (sum.failed > 0) {
        // The exit code of the first failed job tells a scheduler what went wrong; a crash counts as internal.
        const int code = sum.firstFailedExit >= 2 && sum.firstFailedExit <= 7 ? sum.firstFailedExit : 1;
        throw Error(static_cast<ExitCode>(code),
                    "sweep: " + std::to_string(sum.failed) + " of " + std::to_string(sum.total) +
                        " jobs failed (first: " + sum.firstFailure + "); see " + opt.outDir + "/results.csv");
    }
}

/// The common parent folder of several folders (lexically, after making them absolute).
std::string commonParent(const std::vector<std::string> &dirs) {
    fs::path common = fs::absolute(dirs.front()).lexically_normal().parent_path();
    for (const std::string &d : dirs) {
        const fs::path p = fs::absolute(d).lexically_normal();
        fs::path c;
        auto a = common.begin();
        auto b = p.begin();
        for (; a != common.end() && b != p.end() && *a == *b; ++a, ++b) {
            c /= *a;
        }
        common = c;
    }
    return common.empty() ? "." : common.string();
}

} // namespace

void registerSweep(CLI::App &app) {
    auto o = std::make_shared<SweepCliOptions>();
    CLI::App *cmd = app.add_subcommand(
        "sweep", "Run `areagraph run` over the cartesian product of parameter values on every MAP, in parallel; "
                 "write results.csv, results.json and an index.html gallery into DIR");
    cmd->add_option("MAP", o->maps, "maps (ROS YAML or PGM/PNG)")->required();
    cmd->add_option("--param", o->params,
                    "KEY=V1,V2,... or KEY=START:STOP:STEP (STOP included); repeatable, one axis each")
        ->allow_extra_args(false); // one value per --param, so MAPs after it stay MAPs
    cmd->add_option("-j,--jobs", o->jobs, "jobs run in parallel (default: number of cores)");
    cmd->add_option("--gt", o->gtDir,
                    "folder with the ground truth of every MAP (scores per job): NAME_gt.png for map NAME, see "
                    "--gt-pattern");
    CLI::Option *gtPattern = cmd->add_option(
        "--gt-pattern", o->gtPattern,
        "file name of map NAME's ground truth in the --gt folder, {name} = the map's file stem (default "
        "{name}_gt.png; the Bormann benchmark: {name}_gt_segmentation.png)");
    cmd->add_option("-o,--out", o->outDir, "output folder (default: sweep); one sub-folder per job");
    cmd->add_option("--shard", o->shard, "run only the K-th of N slices of the job list, K/N (default 1/1)");
    cmd->add_flag("--resume", o->resume, "skip jobs whose folder holds a completed job.json (status ok)");
    // The same map and parameter flags as run, passed to every job (not swept).
    addMapFlags(cmd, o->flags, "voronoi.clearance_m=0.2");
    cmd->callback([o, gtPattern]() {
        o->gtPatternGiven = gtPattern->count() > 0;
        sweepCommand(*o);
    });

    auto dirs = std::make_shared<std::vector<std::string>>();
    auto out = std::make_shared<std::string>();
    CLI::App *gal = app.add_subcommand(
        "gallery", "Merge sweep (shard) folders into one results.csv, results.json and index.html, from their "
                   "results.json files (nothing is re-run)");
    gal->add_option("DIR", *dirs, "sweep output folders")->required();
    gal->add_option("-o,--out", *out,
                    "where to write the merged gallery (default: DIR if one, else their common "
                    "parent folder)");
    gal->callback([dirs, out]() {
        const std::string target = !out->empty() ? *out : dirs->size() == 1 ? dirs->front() : commonParent(*dirs);
        const nlohmann::json merged = report::mergeSweeps(*dirs, target);
        report::writeSweepOutputs(merged, target);
        int ok = 0;
        int failed = 0;
        for (const auto &row : merged["jobs"]) {
            ok += row.value("status", "") == "ok" ? 1 : 0;
            failed += row.value("status", "") == "failed" ? 1 : 0;
        }
        std::cerr << "gallery: " << merged["jobs"].size() << " jobs (" << ok << " ok, " << failed << " failed) from "
                  << dirs->size() << " folder(s); wrote " << target << "/index.html, results.csv, results.json\n";
    });

    auto runDirs = std::make_shared<std::vector<std::string>>();
    CLI::App *rep = app.add_subcommand("report", "Rebuild report.html of run folders from their areagraph.json");
    rep->add_option("DIR", *runDirs, "folders written by `areagraph run`")->required();
    rep->callback([runDirs]() {
        for (const std::string &d : *runDirs) {
            report::writeRunReport(d);
            std::cerr << "report: wrote " << d << "/report.html\n";
        }
    });
}

} // namespace ag::cli
