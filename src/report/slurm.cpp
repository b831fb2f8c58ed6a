// areagraph sweep --slurm: the job-array and gallery batch scripts, and their submission with sbatch.
#include "ag/report/slurm.hpp"

#include "ag/errors.hpp"
#include "ag/fs_util.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <spawn.h>
#include <sstream>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

extern char **environ;

namespace ag::report {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Options the scripts set themselves: a second value would silently change where the tasks write or what runs.
const std::vector<std::string> kReservedOpts = {
    "array", "output", "error", "chdir", "dependency", "parsable",      "wrap",      "input", "D",
    "o",     "e",      "a",     "d",     "c",          "cpus-per-task", "test-only", "hold"};

/// `%` doubled: Slurm expands %A, %a, %j... in --output names, "%%" is a literal '%'.
std::string patternEscape(const std::string &s) {
    std::string out;
    for (const char c : s) {
        out += c == '%' ? std::string("%%") : std::string(1, c);
    }
    return out;
}

std::string sbatchLine(const std::string &key, const std::string &value) {
    return "#SBATCH --" + key + "=" + value + "\n";
}

/// The #SBATCH lines both scripts share: the user's options after the script's own.
std::string userOpts(const SlurmPlan &plan) {
    std::string s;
    for (const SlurmOpt &o : plan.opts) {
        s += o.hasValue ? sbatchLine(o.key, sbatchQuote(o.value)) : "#SBATCH --" + o.key + "\n";
    }
    return s;
}

bool hasOpt(const SlurmPlan &plan, const std::string &key) {
    return std::any_of(plan.opts.begin(), plan.opts.end(), [&](const SlurmOpt &o) { return o.key == key; });
}

struct Spawned {
    int exitCode = -1; ///< -1 = could not start
    std::string output;
};

/// Runs argv[0] with stdout and stderr captured together.
Spawned runCaptured(const std::vector<std::string> &args) {
    Spawned res;
    int fds[2];
    if (pipe(fds) != 0) {
        res.output = std::string("pipe: ") + std::strerror(errno);
        return res;
    }
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&fa, fds[1], 1);
    posix_spawn_file_actions_adddup2(&fa, fds[1], 2);
    posix_spawn_file_actions_addclose(&fa, fds[0]);
    posix_spawn_file_actions_addclose(&fa, fds[1]);
    std::vector<std::string> store = args;
    std::vector<char *> argv;
    for (std::string &a : store) {
        argv.push_back(a.data());
    }
    argv.push_back(nullptr);
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, store[0].c_str(), &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    close(fds[1]);
    if (rc != 0) {
        close(fds[0]);
        res.output = "cannot start " + store[0] + ": " + std::strerror(rc);
        return res;
    }
    char buf[4096];
    while (true) {
        const ssize_t n = read(fds[0], buf, sizeof buf);
        if (n > 0) {
            res.output.append(buf, static_cast<size_t>(n));
        } else if (n == 0 || errno != EINTR) {
            break;
        }
    }
    close(fds[0]);
    int status = 0;
    while (waitpid(pid, &status, 0) < 0) {
        if (errno != EINTR) {
            res.output += std::string("waitpid: ") + std::strerror(errno);
            return res;
        }
    }
    res.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
    return res;
}

std::string trimmed(const std::string &s) {
    const auto b = s.find_first_not_of(" \t\r\n");
    if (b == std::string::npos) {
        return "";
    }
    return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

/// The job id `sbatch --parsable` printed ("123" or "123;cluster"); "" if no line holds one.
std::string parsableId(const std::string &output) {
    std::istringstream is(output);
    std::string id;
    for (std::string line; std::getline(is, line);) {
        std::string t = trimmed(line);
        t = t.substr(0, t.find(';'));
        if (!t.empty() && std::all_of(t.begin(), t.end(), [](char c) { return c >= '0' && c <= '9'; })) {
            id = t;
        }
    }
    return id;
}

std::string oneLine(const std::string &s) {
    std::string out = trimmed(s);
    std::replace(out.begin(), out.end(), '\n', ' ');
    return out.empty() ? "(no output)" : out;
}

} // namespace

SlurmOpt parseSlurmOpt(const std::string &specIn) {
    std::string spec = specIn;
    if (spec.find_first_of("\n\r") != std::string::npos) {
        throw UsageError("--slurm-opt '" + specIn + "': must be one line");
    }
    while (!spec.empty() && spec.front() == '-') {
        spec.erase(0, 1);
    }
    SlurmOpt o;
    const auto eq = spec.find('=');
    o.key = spec.substr(0, eq);
    if (eq != std::string::npos) {
        o.value = spec.substr(eq + 1);
        o.hasValue = true;
    }
    const bool keyOk = !o.key.empty() && std::isalpha(static_cast<unsigned char>(o.key[0])) &&
                       std::all_of(o.key.begin(), o.key.end(), [](char c) {
                           return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_';
                       });
    if (!keyOk) {
        throw UsageError("--slurm-opt '" + specIn +
                         "': expected KEY=VALUE with an sbatch option name as KEY, e.g. partition=short or "
                         "time=01:00:00");
    }
    if (std::find(kReservedOpts.begin(), kReservedOpts.end(), o.key) != kReservedOpts.end()) {
        throw UsageError("--slurm-opt '" + specIn + "': --" + o.key +
                         " is set by the generated scripts (array from --slurm-tasks, cpus-per-task from -j, "
                         "output and chdir from -o)");
    }
    return o;
}

std::string shellQuote(const std::string &s) {
    std::string q = "'";
    for (const char c : s) {
        q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    }
    return q + "'";
}

std::string sbatchQuote(const std::string &s) {
    std::string q = "\"";
    for (const char c : s) {
        if (c == '"' || c == '\\' || c == '#') {
            q += '\\';
        }
        q += c;
    }
    return q + "\"";
}

void checkSlurmDir(const std::string &dir) {
    if (dir.find_first_of("\n\r") != std::string::npos) {
        throw UsageError("sweep --slurm: -o '" + dir +
                         "': a folder name with a line break cannot be named in a "
                         "batch script");
    }
    if (dir.find('\\') != std::string::npos) {
        throw UsageError("sweep --slurm: -o '" + dir +
                         "': Slurm reads a backslash in an --output path as 'no substitution' and drops it; "
                         "choose a folder without one");
    }
}

std::string findOnPath(const std::string &name) {
    const char *path = std::getenv("PATH");
    std::istringstream is(path ? path : "");
    for (std::string d; std::getline(is, d, ':');) {
        const fs::path p = fs::path(d.empty() ? "." : d) / name;
        struct stat st {};
        if (stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && access(p.c_str(), X_OK) == 0) {
            return fs::absolute(p).string();
        }
    }
    return "";
}

SlurmScripts slurmScripts(const SlurmPlan &plan) {
    const std::string dir = plan.outDir;
    const std::string logDir = dir + "/slurm";
    SlurmScripts s;
    std::ostringstream o;
    o << "#!/bin/bash\n"
      << "# areagraph sweep as a Slurm job array, written by `areagraph sweep --slurm` (README: Running a sweep on a "
         "cluster).\n"
      << "# " << plan.tasks << " array tasks over " << plan.jobCount << " jobs: task T runs shard T+1 of " << plan.tasks
      << " (the jobs whose index % " << plan.tasks << " == T) with --resume,\n"
      << "# so submitting it again runs only the jobs that are missing or failed. gallery.sbatch, submitted with\n"
      << "# --dependency=afterany on this array, merges every job into index.html, results.csv and results.json.\n";
    if (!hasOpt(plan, "job-name") && !hasOpt(plan, "J")) {
        o << sbatchLine("job-name", "areagraph-sweep");
    }
    o << sbatchLine("array", "0-" + std::to_string(plan.tasks - 1)) << sbatchLine("chdir", sbatchQuote(dir))
      << sbatchLine("output", sbatchQuote(patternEscape(logDir) + "/sweep_%A_%a.out"));
    if (plan.cpusPerTask > 0) {
        o << sbatchLine("cpus-per-task", std::to_string(plan.cpusPerTask));
    }
    o << userOpts(plan);
    o << "set -u\n"
      << "if [ -z \"${SLURM_ARRAY_TASK_ID:-}\" ]; then\n"
      << "  echo \"error: sweep.sbatch: SLURM_ARRAY_TASK_ID is not set; submit it with sbatch\" >&2\n"
      << "  exit 2\n"
      << "fi\n"
      << "tasks=" << plan.tasks << "\n"
      << "# Jobs at a time follow the task's CPUs; each job then gets one thread (sweep -j, OPENCV_FOR_THREADS_NUM).\n"
      << "exec " << shellQuote(plan.exe) << " sweep";
    for (const std::string &a : plan.sweepArgs) {
        o << " " << shellQuote(a);
    }
    o << " -o " << shellQuote(dir) << " -j \"${SLURM_CPUS_PER_TASK:-1}\""
      << " --shard \"$((SLURM_ARRAY_TASK_ID + 1))/${tasks}\" --resume\n";
    s.sweep = o.str();

    std::ostringstream g;
    g << "#!/bin/bash\n"
      << "# The gallery of the areagraph sweep array, written by `areagraph sweep --slurm`: submitted with\n"
      << "# --dependency=afterany on the array, so it runs when every task has ended (done, failed or cancelled).\n"
      << "# Jobs that no task finished are marked failed (--ended); submit the same sweep again to run them.\n";
    if (!hasOpt(plan, "job-name") && !hasOpt(plan, "J")) {
        g << sbatchLine("job-name", "areagraph-gallery");
    }
    g << sbatchLine("chdir", sbatchQuote(dir))
      << sbatchLine("output", sbatchQuote(patternEscape(logDir) + "/gallery_%j.out")) << userOpts(plan) << "exec "
      << shellQuote(plan.exe) << " gallery " << shellQuote(dir) << " --ended\n";
    s.gallery = g.str();
    return s;
}

void writeSlurmFiles(const SlurmPlan &plan, const json &planDoc) {
    const SlurmScripts s = slurmScripts(plan);
    ensureDir(plan.outDir + "/slurm");
    for (const auto &[name, text] :
         {std::pair<std::string, std::string>{"sweep.sbatch", s.sweep}, {"gallery.sbatch", s.gallery}}) {
        const std::string path = plan.outDir + "/" + name;
        writeFileAtomic(path, text);
        std::error_code ec;
        fs::permissions(path, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                        fs::perm_options::add, ec);
    }
    json doc = planDoc;
    doc["slurm"] = {{"tasks", plan.tasks},
                    {"scripts", {"sweep.sbatch", "gallery.sbatch"}},
                    {"logs", "slurm/sweep_<array job>_<task>.out"},
                    {"array_job", nullptr},
                    {"gallery_job", nullptr}};
    writeFileAtomic(plan.outDir + "/slurm/plan.json", doc.dump(1, ' ', false, json::error_handler_t::replace) + "\n");
}

SlurmSubmission submitSlurm(const std::string &sbatch, const std::string &outDir) {
    SlurmSubmission sub;
    const Spawned a = runCaptured({sbatch, "--parsable", outDir + "/sweep.sbatch"});
    sub.arrayJob = a.exitCode == 0 ? parsableId(a.output) : "";
    if (sub.arrayJob.empty()) {
        throw Error(ExitCode::kInternal, "sweep --slurm: sbatch " + outDir + "/sweep.sbatch failed (exit " +
                                             std::to_string(a.exitCode) + "): " + oneLine(a.output));
    }
    const Spawned g =
        runCaptured({sbatch, "--parsable", "--dependency=afterany:" + sub.arrayJob, outDir + "/gallery.sbatch"});
    sub.galleryJob = g.exitCode == 0 ? parsableId(g.output) : "";
    if (sub.galleryJob.empty()) {
        throw Error(ExitCode::kInternal, "sweep --slurm: the array is job " + sub.arrayJob + ", but sbatch " + outDir +
                                             "/gallery.sbatch failed (exit " + std::to_string(g.exitCode) +
                                             "): " + oneLine(g.output) + "; run `areagraph gallery " + outDir +
                                             " --ended` when the array has ended");
    }
    const std::string planPath = outDir + "/slurm/plan.json";
    try {
        json doc = json::parse(readFile(planPath));
        doc["slurm"]["array_job"] = sub.arrayJob;
        doc["slurm"]["gallery_job"] = sub.galleryJob;
        writeFileAtomic(planPath, doc.dump(1, ' ', false, json::error_handler_t::replace) + "\n");
    } catch (const json::exception &e) {
        throw OutputError("sweep --slurm: " + planPath + ": " + e.what());
    }
    return sub;
}

} // namespace ag::report
