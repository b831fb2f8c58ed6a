#pragma once
/// @file slurm.hpp
/// `areagraph sweep --slurm` (issue 17): a sweep as a Slurm job array. DIR/sweep.sbatch runs N array tasks, task
/// T running the same sweep with `--shard T+1/N --resume` into DIR; DIR/gallery.sbatch, submitted with
/// `--dependency=afterany` on the array, merges every job folder into DIR/index.html, results.csv, results.json
/// (`areagraph gallery DIR --ended`). DIR/slurm/ holds the tasks' logs and plan.json, the full job list with the
/// job ids of the last submission, so jobs of a task that died still show (as failed) in the gallery.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ag::report {

/// One `--slurm-opt KEY=VALUE` (or a bare `KEY`): becomes `#SBATCH --KEY=VALUE` in both scripts.
struct SlurmOpt {
    std::string key;   ///< without leading dashes, e.g. "partition"
    std::string value; ///< "" with hasValue false for a flag such as "exclusive"
    bool hasValue = false;
    bool operator==(const SlurmOpt &) const = default;
};

/// Parses `--slurm-opt`: `KEY=VALUE` or `KEY` (leading dashes allowed), KEY made of letters, digits and '-'.
/// @throws UsageError naming the option for a bad key, a newline, or a key the scripts set themselves (array,
///         output, error, chdir, dependency, parsable, wrap, cpus-per-task: use -j).
SlurmOpt parseSlurmOpt(const std::string &spec);

/// Everything the scripts are made from.
struct SlurmPlan {
    std::string exe;                    ///< absolute path of the areagraph binary the tasks run
    std::string outDir;                 ///< absolute DIR, on a file system every node shares
    std::vector<std::string> sweepArgs; ///< the sweep's own arguments (maps, --param, --gt, flags, --keep) with
                                        ///< absolute paths; -o, -j, --shard and --resume are added by the script
    int tasks = 1;                      ///< array tasks N [1, jobCount]
    int jobCount = 1;                   ///< jobs of the whole sweep
    int cpusPerTask = 0;                ///< `#SBATCH --cpus-per-task` (from -j); 0 = Slurm's default (1)
    std::vector<SlurmOpt> opts;         ///< --slurm-opt, in order, for both scripts
};

/// The two batch scripts of a plan.
struct SlurmScripts {
    std::string sweep;   ///< DIR/sweep.sbatch: the job array
    std::string gallery; ///< DIR/gallery.sbatch: `areagraph gallery DIR --ended`
};

/// The scripts' text. Shell words are single-quoted; #SBATCH values double-quoted with `"`, `\` and `#` escaped
/// (Slurm's own reading of those lines) and `%` doubled in file name patterns.
SlurmScripts slurmScripts(const SlurmPlan &plan);

/// `s` single-quoted for bash (`'` written as `'\''`).
std::string shellQuote(const std::string &s);

/// `s` as one value of an `#SBATCH --key=VALUE` line.
std::string sbatchQuote(const std::string &s);

/// Checks that DIR can be named in the scripts: no newline, and no backslash (Slurm's --output reads a backslash
/// as "no % substitution" and drops it). @throws UsageError naming the folder.
void checkSlurmDir(const std::string &dir);

/// The absolute path of `name` found in the folders of $PATH (executable), or "" when there is none.
std::string findOnPath(const std::string &name);

/// Writes DIR/sweep.sbatch, DIR/gallery.sbatch (executable) and DIR/slurm/plan.json (`planDoc` plus a "slurm"
/// block: tasks, scripts, the job ids once submitted). @throws OutputError naming the file.
void writeSlurmFiles(const SlurmPlan &plan, const nlohmann::json &planDoc);

/// Ids of a submission.
struct SlurmSubmission {
    std::string arrayJob;   ///< the array's job id
    std::string galleryJob; ///< the gallery job's id
};

/// Submits DIR/sweep.sbatch with `sbatch --parsable`, then DIR/gallery.sbatch with
/// `--dependency=afterany:<array id>`, and records both ids in DIR/slurm/plan.json.
/// @param[in] sbatch  the sbatch binary (findOnPath("sbatch"))
/// @throws Error (internal) quoting sbatch's own message when a submission fails.
SlurmSubmission submitSlurm(const std::string &sbatch, const std::string &outDir);

/// The array task (0-based SLURM_ARRAY_TASK_ID) that runs job `index` of a sweep split into `tasks` shards:
/// shard K = index % tasks + 1 runs it, and task T runs shard T + 1 (shardJobs).
inline int slurmTaskOf(int index, int tasks) {
    return tasks > 0 ? index % tasks : 0;
}

} // namespace ag::report
