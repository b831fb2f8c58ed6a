#pragma once
/// @file gallery.hpp
/// The sweep results table (results.json / results.csv) and the `index.html` gallery, both generated from the
/// results.json document so they can be rebuilt (and shards merged) without running anything.
///
/// results.json layout:
///   format "areagraph-sweep", version 1, params[{key, values[]}], maps[name...], shards["K/N"...],
///   jobs[{id, index, map, map_path, dir, params{key: value}, status "ok"|"failed"|"pending", exit_code, error,
///         elapsed_s, gt, alpha{radius_m, source}, counts{...}, timings{stage: ms}, scores{...},
///         files{figure, thumb, report, svg}}]
/// `dir` is relative to the folder of results.json; `files` are relative to `dir`.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ag::report {

/// Metrics a gallery can sort, filter and pick the best cell by (key, label, higher is better).
struct Metric {
    std::string key; ///< e.g. "f1_per_room", "recall_per_room", "areas", "time_total_ms"
    std::string label;
    bool higherIsBetter = true;
};

/// All metrics known to the gallery, scores first.
const std::vector<Metric> &galleryMetrics();

/// The value of a metric in a job row, or NaN when absent (failed job, no ground truth).
double metricValue(const nlohmann::json &row, const std::string &metric);

/// The index (into results["jobs"]) of the best ok job of `map` by `metric`, or -1 if none has the metric.
int bestJob(const nlohmann::json &results, const std::string &map, const std::string &metric);

/// results.csv: a header and one row per job; columns map, params..., status, exit_code, error, elapsed_s,
/// alpha, counts, timings (time_<stage>_ms), scores, f1_per_room (harmonic mean of the per-room recall and
/// precision), room_f1 and matched_rooms (one-to-one matching, when the scores have them), dir. RFC 4180 quoting.
std::string resultsCsv(const nlohmann::json &results);

/// index.html: one grid per map (rows = first parameter, columns = combinations of the others), captions
/// with values and scores, a metric selector / minimum filter / sortable table (inline JS), best cell marked,
/// failed jobs listed with their error. Self-contained (no network).
std::string galleryHtml(const nlohmann::json &results);

/// Writes results.json, results.csv and index.html into `dir` atomically.
void writeSweepOutputs(const nlohmann::json &results, const std::string &dir);

/// Merges the results.json of several sweep (shard) folders into one document for `outDir`: jobs are
/// united by id (a finished row wins over a pending one; job.json markers in the folders are read too),
/// `dir` paths are rewritten relative to `outDir`, jobs are ordered by index. A folder written by
/// `sweep --slurm` also contributes every job of its slurm/plan.json (pending until a marker says otherwise) and
/// its "slurm" block (tasks, job ids) to the merged document.
/// @throws InputError naming a folder without results.json or with an unreadable one.
nlohmann::json mergeSweeps(const std::vector<std::string> &dirs, const std::string &outDir);

/// `gallery --ended`: the sweep has ended (the Slurm gallery job runs after every array task), so a job still
/// pending or running never finished: it is marked failed, the error naming its array task and that task's log
/// when the document has a "slurm" block. @return how many jobs were marked.
int markUnfinishedFailed(nlohmann::json &results);

} // namespace ag::report
