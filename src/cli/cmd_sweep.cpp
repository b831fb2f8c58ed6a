// areagraph sweep / gallery / report (issue 5): argument parsing only; the work is in ag_report.
#include "ag/errors.hpp"
#include "ag/fs_util.hpp"
#include "ag/report/compare.hpp"
#include "ag/report/gallery.hpp"
#include "ag/report/report.hpp"
#include "ag/report/slurm.hpp"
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
    bool shardGiven = false;
    bool jobsGiven = false;
    std::string keep = report::kDefaultKeep; ///< --keep LIST
    MapFlags flags;                          ///< passed on to every job's `run`
    // --slurm (issue 17)
    bool slurm = false;
    int slurmTasks = 0; ///< 0 = min(jobs, kDefaultSlurmTasks)
    bool slurmTasksGiven = false;
    std::vector<std::string> slurmOpts;
    bool dryRun = false;
};

/// Array tasks when --slurm-tasks is not given: every job its own task up to this many (Slurm's default
/// MaxArraySize is 1001), then jobs share tasks.
constexpr int kDefaultSlurmTasks = 100;

std::string absPath(const std::string &p) {
    return std::filesystem::absolute(p).lexically_normal().string();
}

std::string selfExe() {
    std::error_code ec;
    const fs::path p = fs::read_symlink("/proc/self/exe", ec);
    return ec ? std::string("/proc/self/exe") : p.string();
}

/// `sweep --slurm`: writes DIR/sweep.sbatch, DIR/gallery.sbatch and DIR/slurm/plan.json, then (unless --dry-run)
/// submits the array and the gallery job. Nothing runs here; the tasks run the same sweep with --shard/--resume.
void slurmSweep(const SweepCliOptions &o, const std::vector<report::SweepParam> &params,
                const std::vector<std::string> &keep) {
    if (o.shardGiven) {
        throw UsageError("--shard " + o.shard +
                         ": --slurm makes the shards itself (one per array task, "
                         "--slurm-tasks N)");
    }
    std::vector<report::SlurmOpt> opts;
    for (const std::string &spec : o.slurmOpts) {
        opts.push_back(report::parseSlurmOpt(spec));
    }
    std::string outDir = o.outDir;
    while (outDir.size() > 1 && outDir.back() == '/') {
        outDir.pop_back();
    }
    outDir = absPath(outDir);
    report::checkSlurmDir(outDir);
    const std::string sbatch = report::findOnPath("sbatch");
    if (sbatch.empty() && !o.dryRun) {
        throw UsageError("sweep --slurm: sbatch is not on PATH, so the job array cannot be submitted; run this on a "
                         "Slurm login node, or add --dry-run to only write the scripts");
    }
    // The tasks run on other nodes in DIR: every path they read is made absolute.
    std::vector<std::string> maps;
    for (const std::string &m : o.maps) {
        maps.push_back(absPath(m));
    }
    const std::string gtDir = o.gtDir.empty() ? "" : absPath(o.gtDir);
    report::checkSweepInputs(maps, gtDir, o.gtPattern);
    const std::vector<report::SweepJob> jobs = report::planJobs(maps, params, gtDir, o.gtPattern);
    const int nJobs = static_cast<int>(jobs.size());
    const int tasks = o.slurmTasksGiven ? o.slurmTasks : std::min(nJobs, kDefaultSlurmTasks);
    if (tasks < 1 || tasks > nJobs) {
        throw UsageError("--slurm-tasks " + std::to_string(tasks) + ": must be between 1 and the sweep's " +
                         std::to_string(nJobs) + " job" + (nJobs == 1 ? "" : "s"));
    }

    report::SlurmPlan plan;
    plan.exe = selfExe();
    plan.outDir = outDir;
    plan.tasks = tasks;
    plan.jobCount = nJobs;
    plan.cpusPerTask = o.jobs; // 0 = not given: Slurm's default of one CPU per task
    plan.opts = opts;
    plan.sweepArgs = maps;
    for (const std::string &spec : o.params) {
        plan.sweepArgs.insert(plan.sweepArgs.end(), {"--param", spec});
    }
    if (!gtDir.empty()) {
        plan.sweepArgs.insert(plan.sweepArgs.end(), {"--gt", gtDir, "--gt-pattern", o.gtPattern});
    }
    MapFlags flags = o.flags;
    if (!flags.config.empty()) {
        flags.config = absPath(flags.config);
    }
    const std::vector<std::string> flagArgs = mapFlagArgs(flags);
    plan.sweepArgs.insert(plan.sweepArgs.end(), flagArgs.begin(), flagArgs.end());
    std::string keepList;
    for (const std::string &k : keep) {
        keepList += (keepList.empty() ? "" : ",") + k;
    }
    plan.sweepArgs.insert(plan.sweepArgs.end(), {"--keep", keepList});

    std::vector<std::string> shards;
    for (int k = 1; k <= tasks; ++k) {
        shards.push_back(std::to_string(k) + "/" + std::to_string(tasks));
    }
    const nlohmann::json planDoc = report::sweepDocument(maps, params, jobs, shards);
    ensureDir(outDir);
    report::writeSlurmFiles(plan, planDoc);
    // The gallery shows every job at once: pending, or what earlier submissions finished.
    if (!fs::exists(outDir + "/results.json")) {
        report::writeSweepOutputs(planDoc, outDir);
    }
    report::writeSweepOutputs(report::mergeSweeps({outDir}, outDir), outDir);

    const std::string n = std::to_string(tasks) + " task" + (tasks == 1 ? "" : "s") + " over " + std::to_string(nJobs) +
                          " job" + (nJobs == 1 ? "" : "s");
    if (o.dryRun) {
        std::cout << "sweep --slurm --dry-run: wrote " << outDir << "/sweep.sbatch (job array, " << n << ") and "
                  << outDir << "/gallery.sbatch; nothing submitted. Submit them with:\n"
                  << "  id=$(sbatch --parsable " << report::shellQuote(outDir + "/sweep.sbatch") << ")\n"
                  << "  sbatch --dependency=afterany:$id " << report::shellQuote(outDir + "/gallery.sbatch") << "\n";
        return;
    }
    const report::SlurmSubmission sub = report::submitSlurm(sbatch, outDir);
    const std::string both = sub.arrayJob + "," + sub.galleryJob;
    std::cout << "sweep --slurm: submitted array job " << sub.arrayJob << " (" << n << ") and gallery job "
              << sub.galleryJob << " (runs when the array has ended)\n"
              << "  follow:  squeue -j " << both << "\n"
              << "           sacct -j " << both << " -X    (state and exit code of every task)\n"
              << "  logs:    " << outDir << "/slurm/sweep_" << sub.arrayJob << "_<task>.out, " << outDir
              << "/slurm/gallery_" << sub.galleryJob << ".out\n"
              << "  results: " << outDir << "/index.html, results.csv, results.json (merged by job " << sub.galleryJob
              << ")\n"
              << "  if tasks fail or are cancelled: run this same command again; only missing or failed jobs run\n";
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
    const std::vector<std::string> keep = report::parseKeepList(o.keep);
    if (!o.slurm) {
        for (const auto &[given, flag] : {std::pair<bool, const char *>{o.slurmTasksGiven, "--slurm-tasks"},
                                          {!o.slurmOpts.empty(), "--slurm-opt"},
                                          {o.dryRun, "--dry-run"}}) {
            if (given) {
                throw UsageError(std::string(flag) + ": needs --slurm (it shapes the Slurm job array)");
            }
        }
    } else {
        slurmSweep(o, params, keep);
        return;
    }
    report::SweepOptions opt;
    opt.exe = selfExe();
    opt.outDir = o.outDir;
    while (opt.outDir.size() > 1 && opt.outDir.back() == '/') {
        opt.outDir.pop_back();
    }
    opt.jobs = o.jobs > 0 ? o.jobs : report::availableCores();
    opt.keep = keep;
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
    CLI::Option *jobsOpt = cmd->add_option(
        "-j,--jobs", o->jobs,
        "jobs run in parallel (default: number of cores, or SLURM_CPUS_PER_TASK in a Slurm task); with --slurm: "
        "the CPUs of each array task (--cpus-per-task), which runs that many jobs at a time");
    cmd->add_option("--gt", o->gtDir,
                    "folder with the ground truth of every MAP (scores per job): NAME_gt.png for map NAME, see "
                    "--gt-pattern");
    CLI::Option *gtPattern = cmd->add_option(
        "--gt-pattern", o->gtPattern,
        "file name of map NAME's ground truth in the --gt folder, {name} = the map's file stem (default "
        "{name}_gt.png; the Bormann benchmark: {name}_gt_segmentation.png)");
    cmd->add_option("-o,--out", o->outDir, "output folder (default: sweep); one sub-folder per job");
    CLI::Option *shardOpt =
        cmd->add_option("--shard", o->shard, "run only the K-th of N slices of the job list, K/N (default 1/1)");
    cmd->add_flag("--resume", o->resume, "skip jobs whose folder holds a completed job.json (status ok)");
    cmd->add_option("--keep", o->keep,
                    "what each job folder keeps, comma-separated: thumb, areagraph.json, labels.png, log, report, "
                    "figure, svg, pdf, overview, layers, exports, all (default " +
                        std::string(report::kDefaultKeep) +
                        "); job.json records the command that remakes all of a job's outputs");
    cmd->add_flag("--slurm", o->slurm,
                  "run the sweep as a Slurm job array: write DIR/sweep.sbatch and DIR/gallery.sbatch and submit "
                  "them with sbatch (README: Running a sweep on a cluster)");
    CLI::Option *tasksOpt =
        cmd->add_option("--slurm-tasks", o->slurmTasks,
                        "array tasks N with --slurm; task T runs shard T+1/N (default: one per job, at most 100)");
    cmd->add_option("--slurm-opt", o->slurmOpts,
                    "KEY=VALUE: an #SBATCH --KEY=VALUE line in both scripts, e.g. partition=short, time=02:00:00, "
                    "mem=4G, account=lab; repeatable")
        ->allow_extra_args(false);
    cmd->add_flag("--dry-run", o->dryRun, "with --slurm: write the scripts, submit nothing");
    // The same map and parameter flags as run, passed to every job (not swept).
    addMapFlags(cmd, o->flags, "voronoi.clearance_m=0.2");
    cmd->callback([o, gtPattern, jobsOpt, shardOpt, tasksOpt]() {
        o->gtPatternGiven = gtPattern->count() > 0;
        o->jobsGiven = jobsOpt->count() > 0;
        o->shardGiven = shardOpt->count() > 0;
        o->slurmTasksGiven = tasksOpt->count() > 0;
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
    auto ended = std::make_shared<bool>(false);
    gal->add_flag("--ended", *ended,
                  "the sweep has ended (the Slurm gallery job runs after the whole array): jobs still pending or "
                  "running never finished and are marked failed");
    gal->callback([dirs, out, ended]() {
        const std::string target = !out->empty() ? *out : dirs->size() == 1 ? dirs->front() : commonParent(*dirs);
        nlohmann::json merged = report::mergeSweeps(*dirs, target);
        if (*ended) {
            report::markUnfinishedFailed(merged);
        }
        report::addComparisonImages(merged, target);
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
