#pragma once
/// @file sweep.hpp
/// Parameter sweeps (issue 5): the cartesian product of parameter values over maps, each job run as its own
/// `areagraph run` process in its own folder, results collected into results.json / results.csv / index.html.
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace ag::report {

/// One swept parameter: a dotted key of the parameter table and its values as text.
struct SweepParam {
    std::string key;
    std::vector<std::string> values;
    bool operator==(const SweepParam &) const = default;
};

/// Parses `KEY=V1,V2,...` or `KEY=START:STOP:STEP` (STOP included when it lies on the grid, within 1e-9 STEP).
/// Does not check the key; see checkSweepParam.
/// @throws UsageError naming the spec on bad syntax, an empty value, a non-positive/misdirected step or
///         more than 10000 values.
SweepParam parseSweepParam(const std::string &spec);

/// Checks key and every value with ag::setParam on a copy of default Params.
/// @throws UsageError naming the key (unknown key, wrong type, out of range) or a key given twice.
void checkSweepParams(const std::vector<SweepParam> &params);

/// `--shard K/N`: run the K-th (1-based) of N slices.
struct Shard {
    int index = 1;
    int count = 1;
    bool operator==(const Shard &) const = default;
};

/// Parses `K/N` with 1 <= K <= N. @throws UsageError naming the value.
Shard parseShard(const std::string &text);

/// One job of a sweep.
struct SweepJob {
    int index = 0;                                           ///< position in the full job order (0-based)
    std::string id;                                          ///< folder name, stable for map + values
    std::string mapPath;                                     ///< MAP argument as given
    std::string mapName;                                     ///< map file stem
    std::vector<std::pair<std::string, std::string>> values; ///< (key, value) in --param order
    std::string gtPath;                                      ///< ground truth (gtFileFor) or ""
    std::string mapHash; ///< FNV-1a 64 of the map file (and the image a YAML names), hex; "" if unreadable
    bool operator==(const SweepJob &) const = default;
};

/// The folder name of a job: `<map>__<key>=<value>__...`, characters outside [A-Za-z0-9._=+-] become '_'.
std::string jobId(const std::string &mapName, const std::vector<std::pair<std::string, std::string>> &values);

/// The default --gt-pattern: the ground truth of map NAME is GT DIR/NAME_gt.png.
inline constexpr const char *kDefaultGtPattern = "{name}_gt.png";

/// Checks a --gt-pattern: a relative file name (may contain folders) with at least one `{name}`.
/// @throws UsageError naming the pattern.
void checkGtPattern(const std::string &pattern);

/// The ground-truth file of map `mapPath` in `gtDir`: `pattern` with every `{name}` replaced by the map's file stem.
std::string gtFileFor(const std::string &gtDir, const std::string &pattern, const std::string &mapPath);

/// All jobs, deterministic order: maps in argument order, then the cartesian product with the last --param
/// varying fastest. Maps with the same stem get a `-2`, `-3`... suffix (argument order).
/// @param[in] gtDir      folder with the ground-truth files, or "" for no ground truth
/// @param[in] gtPattern  file name of map NAME's ground truth in gtDir (gtFileFor); a job whose file does not exist
///                       gets no ground truth (runSweep refuses that before running anything)
std::vector<SweepJob> planJobs(const std::vector<std::string> &maps, const std::vector<SweepParam> &params,
                               const std::string &gtDir, const std::string &gtPattern = kDefaultGtPattern);

/// FNV-1a 64-bit hash (hex) of a map: the file's bytes, plus the image's bytes when it is a YAML naming one.
/// Recorded per job so a gallery cell says exactly which map it ran on. "" if the file cannot be read.
std::string mapHash(const std::string &mapPath);

/// The jobs of one shard: every job whose index % N == K - 1 (round robin, so slices are balanced).
std::vector<SweepJob> shardJobs(const std::vector<SweepJob> &jobs, const Shard &shard);

/// The default of `sweep --keep`: what the gallery and results.csv/json need.
inline constexpr const char *kDefaultKeep = "thumb,areagraph.json,labels.png,log,report";

/// Parses `--keep LIST`, comma-separated items: thumb (thumb.png), areagraph.json, labels.png, log (stdout.log,
/// stderr.log), report (report.html, rebuilt to show only what is kept), figure (figure.png), svg (figure.svg),
/// pdf (figure.pdf), overview (overview.png), layers (layers/), exports (every export file), or all.
/// @throws UsageError naming an unknown item (and listing the known ones).
std::vector<std::string> parseKeepList(const std::string &list);

/// The --keep item a file or folder of a job folder belongs to: a known name's item, "exports" for the export
/// formats of `run` (.geojson, .osm, .graphml, .dot, .pgm, .yaml, other .json), "" for the sweep's own job.json and
/// any other file (always kept).
std::string keepItemOf(const std::string &fileName);

/// The cores a sweep may use: in a Slurm job SLURM_CPUS_PER_TASK, else SLURM_CPUS_ON_NODE (else 1); outside one
/// the machine's cores.
int availableCores();

/// Options of runSweep.
struct SweepOptions {
    std::string exe;                    ///< the `areagraph` binary to run jobs with (the CLI passes /proc/self/exe)
    std::vector<std::string> extraArgs; ///< appended to every `run` command line
    std::string outDir = "sweep";
    int jobs = 1; ///< parallel jobs [>= 1]
    /// Threads each job's libraries may use (OpenCV's parallel_for, OpenMP), passed as OPENCV_FOR_THREADS_NUM /
    /// OMP_NUM_THREADS unless already set; 0 = cores / jobs (at least 1), so parallel jobs do not oversubscribe.
    int threadsPerJob = 0;
    bool resume = false; ///< skip jobs whose folder holds a completed job.json with status ok
    Shard shard;
    bool progressBar = false; ///< redraw one progress line (a terminal) instead of one log line per job
    std::function<void(const std::string &)> out; ///< where progress goes (stderr in the CLI); may be empty
    std::string gtPattern = kDefaultGtPattern;    ///< --gt-pattern: ground-truth file name in the --gt folder
    /// --keep: what each finished job keeps (parseKeepList); outputs not kept are not written where `run` can
    /// skip them (--export none, --format png) and deleted otherwise. job.json records the full command.
    std::vector<std::string> keep = {"thumb", "areagraph.json", "labels.png", "log", "report"};
};

/// The `run` command line (argv) of a job: `exe run MAP -o DIR --set K=V... [--gt GT] extraArgs...`; unless
/// `full`, followed by the flags that skip outputs --keep drops. The full one remakes every output of the job.
std::vector<std::string> jobCommand(const SweepJob &job, const std::string &jobDir, const SweepOptions &opt, bool full);

/// The results.json document of `jobs` before any ran: format, params, maps (of all `maps`), shards, and a pending
/// row per job.
nlohmann::json sweepDocument(const std::vector<std::string> &maps, const std::vector<SweepParam> &params,
                             const std::vector<SweepJob> &jobs, const std::vector<std::string> &shards);

/// Counts of a finished sweep.
struct SweepSummary {
    int total = 0;   ///< jobs in this shard
    int ran = 0;     ///< jobs run now
    int skipped = 0; ///< jobs skipped by --resume
    int ok = 0;      ///< jobs with status ok (ran or skipped)
    int failed = 0;
    int firstFailedExit = 0;  ///< exit code of the first failed job in job order (0 = none)
    std::string firstFailure; ///< "<job id>: <error>" of that job
};

/// The checks runSweep makes before running anything: every MAP is a file and, with a `gtDir`, has its
/// ground-truth file there. @throws InputError naming the file (or the file looked for).
void checkSweepInputs(const std::vector<std::string> &maps, const std::string &gtDir, const std::string &gtPattern);

/// Runs the jobs of the shard, `opt.jobs` at a time, each as `exe run MAP -o DIR/<id> --set K=V... [--gt GT]`
/// with stdout/stderr captured into the job folder. After every finished job results.json, results.csv and
/// index.html in `opt.outDir` are rewritten atomically; each job folder gets a job.json marker.
/// A failing job (non-zero exit, signal, missing areagraph.json) is recorded and never stops the others.
/// @throws OutputError if the output folder cannot be written; InputError if a MAP does not exist or, with a
///         `gtDir`, a map has no ground-truth file there (the message names the file looked for).
SweepSummary runSweep(const std::vector<std::string> &maps, const std::vector<SweepParam> &params,
                      const std::string &gtDir, const SweepOptions &opt);

/// The results row of a finished job, read from its folder: status, error, counts, timings, scores, alpha.
/// @param[in] jobDir     the job folder (with areagraph.json when the job succeeded)
/// @param[in] exitCode   process exit code, or 128 + signal number
/// @param[in] error      error text (last stderr line) or "" when the process succeeded
nlohmann::json jobRow(const SweepJob &job, const std::string &jobDir, int exitCode, const std::string &error,
                      double elapsedS);

/// The row of a job not run (yet): status "pending".
nlohmann::json pendingRow(const SweepJob &job);

/// The last non-empty line of a text (used for a job's error message from its stderr).
std::string lastLine(const std::string &text);

} // namespace ag::report
