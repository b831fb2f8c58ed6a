// The batch scripts of `sweep --slurm` (issue 17), run by bash with a recording stand-in for areagraph: every
// array task's --shard for every task count N up to the job count (each job run by exactly one task), quoting of
// paths with spaces and shell characters (in the command and in the #SBATCH lines, read as Slurm reads them),
// and the --slurm-opt pass-through.
#include "ag/errors.hpp"
#include "ag/report/slurm.hpp"
#include "ag/report/sweep.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

namespace fs = std::filesystem;
using ag::report::SlurmOpt;
using ag::report::SlurmPlan;

std::string readAll(const fs::path &p) {
    std::ifstream f(p, std::ios::binary);
    std::ostringstream os;
    os << f.rdbuf();
    return os.str();
}

void writeAll(const fs::path &p, const std::string &s) {
    std::ofstream f(p, std::ios::binary | std::ios::trunc);
    f << s;
}

std::vector<std::string> lines(const std::string &s) {
    std::vector<std::string> out;
    std::istringstream is(s);
    for (std::string l; std::getline(is, l);) {
        out.push_back(l);
    }
    return out;
}

class SlurmScript : public ::testing::Test {
  protected:
    void SetUp() override {
        // A folder name with a space, a quote and shell specials, as users' folders have.
        root_ = fs::temp_directory_path() / ("ag slurm unit " + std::to_string(::getpid()) + " it's $x `y`");
        fs::remove_all(root_);
        fs::create_directories(root_ / "areagraph bin");
        recorder_ = root_ / "areagraph bin" / "fake areagraph";
        // Records its arguments, one per line, into args_<task> next to itself.
        writeAll(recorder_, "#!/bin/sh\nout=\"$(dirname \"$0\")/args_${SLURM_ARRAY_TASK_ID}\"\n"
                            ": > \"$out\"\nfor a in \"$@\"; do printf '%s\\n' \"$a\" >> \"$out\"; done\n");
        fs::permissions(recorder_, fs::perms::owner_all);
    }
    void TearDown() override {
        std::error_code ec;
        fs::remove_all(root_, ec);
    }

    /// Runs the script as array task `task` (bash, like slurmd) and returns the arguments areagraph got.
    std::vector<std::string> runTask(const std::string &script, int task, const std::string &cpus = "") {
        const fs::path file = root_ / "sweep.sbatch";
        writeAll(file, script);
        const fs::path argsFile = root_ / "areagraph bin" / ("args_" + std::to_string(task));
        fs::remove(argsFile);
        std::string cmd = "env -u SLURM_CPUS_PER_TASK SLURM_ARRAY_TASK_ID=" + std::to_string(task);
        if (!cpus.empty()) {
            cmd += " SLURM_CPUS_PER_TASK=" + cpus;
        }
        cmd += " bash " + ag::report::shellQuote(file.string()) + " </dev/null";
        const int rc = std::system(cmd.c_str());
        EXPECT_EQ(rc, 0) << cmd;
        return lines(readAll(argsFile));
    }

    SlurmPlan plan(int tasks, int jobs) const {
        SlurmPlan p;
        p.exe = recorder_.string();
        p.outDir = (root_ / "out dir").string();
        p.tasks = tasks;
        p.jobCount = jobs;
        p.sweepArgs = {(root_ / "my maps/office map.yaml").string(), "--param", "voronoi.clearance_m=0.1,0.2"};
        return p;
    }

    fs::path root_;
    fs::path recorder_;
};

/// The value of `#SBATCH --key=...` as sbatch reads it: double quotes group, a backslash escapes the next
/// character, an unescaped '#' ends the line.
std::string sbatchValue(const std::string &script, const std::string &key) {
    const std::string prefix = "#SBATCH --" + key + "=";
    for (const std::string &l : lines(script)) {
        if (l.rfind(prefix, 0) != 0) {
            continue;
        }
        std::string v;
        bool quoted = false;
        for (size_t i = prefix.size(); i < l.size(); ++i) {
            const char c = l[i];
            if (c == '\\' && i + 1 < l.size()) {
                v += l[++i];
            } else if (c == '"') {
                quoted = !quoted;
            } else if (c == '#' || (!quoted && (c == ' ' || c == '\t'))) {
                break;
            } else {
                v += c;
            }
        }
        return v;
    }
    return "<no #SBATCH --" + key + ">";
}

/// sbatch reads #SBATCH lines only up to the first line that is not a comment: all of them must come first.
void expectDirectivesFirst(const std::string &script) {
    bool body = false;
    for (const std::string &l : lines(script)) {
        if (!l.empty() && l[0] != '#') {
            body = true;
        }
        if (body) {
            EXPECT_NE(l.rfind("#SBATCH", 0), 0u) << "directive after the script body starts: " << l;
        }
    }
}

TEST_F(SlurmScript, EveryTaskCountSplitsTheJobsSoEachRunsExactlyOnce) {
    // Two maps x four values: the tasks' --shard values are checked for every N from 1 to the job count.
    std::vector<ag::report::SweepJob> jobs =
        ag::report::planJobs({"a.yaml", "b.yaml"}, {{"voronoi.clearance_m", {"0.1", "0.2", "0.3", "0.4"}}}, "");
    const int m = static_cast<int>(jobs.size());
    ASSERT_EQ(m, 8);
    for (int n = 1; n <= m; ++n) {
        const ag::report::SlurmScripts s = ag::report::slurmScripts(plan(n, m));
        EXPECT_EQ(sbatchValue(s.sweep, "array"), "0-" + std::to_string(n - 1)) << "N = " << n;
        expectDirectivesFirst(s.sweep);
        std::map<int, int> runs; // job index -> tasks that run it
        for (int t = 0; t < n; ++t) {
            const std::vector<std::string> args = runTask(s.sweep, t);
            ASSERT_GE(args.size(), 3u) << "N = " << n << ", task " << t;
            EXPECT_EQ(args[0], "sweep");
            EXPECT_EQ(args.back(), "--resume");
            std::string shard;
            for (size_t i = 0; i + 1 < args.size(); ++i) {
                if (args[i] == "--shard") {
                    shard = args[i + 1];
                }
            }
            EXPECT_EQ(shard, std::to_string(t + 1) + "/" + std::to_string(n)) << "task " << t;
            for (const ag::report::SweepJob &j : ag::report::shardJobs(jobs, ag::report::parseShard(shard))) {
                ++runs[j.index];
                EXPECT_EQ(ag::report::slurmTaskOf(j.index, n), t) << "job " << j.index; // the gallery's task
            }
        }
        ASSERT_EQ(static_cast<int>(runs.size()), m) << "N = " << n << ": some job is run by no task";
        for (const auto &[index, count] : runs) {
            EXPECT_EQ(count, 1) << "N = " << n << ": job " << index << " runs " << count << " times";
        }
    }
}

TEST_F(SlurmScript, PathsWithSpacesAndQuotesReachAreagraphIntact) {
    SlurmPlan p = plan(3, 6);
    p.outDir = (root_ / "out dir \"q\" #1 50%").string();
    const ag::report::SlurmScripts s = ag::report::slurmScripts(p);
    const std::vector<std::string> args = runTask(s.sweep, 2, "4");
    const std::vector<std::string> want = {"sweep",   (root_ / "my maps/office map.yaml").string(),
                                           "--param", "voronoi.clearance_m=0.1,0.2",
                                           "-o",      p.outDir,
                                           "-j",
                                           "4", // the task's CPUs
                                           "--shard", "3/3",
                                           "--resume"};
    EXPECT_EQ(args, want);
    EXPECT_EQ(runTask(s.sweep, 0)[7], "1"); // no --cpus-per-task: Slurm's one CPU
    // The #SBATCH values as Slurm reads them: the folder itself, and '%' doubled in the log name pattern.
    EXPECT_EQ(sbatchValue(s.sweep, "chdir"), p.outDir);
    EXPECT_EQ(sbatchValue(s.sweep, "output"), root_.string() + "/out dir \"q\" #1 50%%/slurm/sweep_%A_%a.out");
    EXPECT_EQ(sbatchValue(s.gallery, "chdir"), p.outDir);
    EXPECT_EQ(sbatchValue(s.gallery, "output"), root_.string() + "/out dir \"q\" #1 50%%/slurm/gallery_%j.out");
    // The gallery script runs `areagraph gallery DIR --ended`.
    const fs::path gfile = root_ / "gallery.sbatch";
    writeAll(gfile, s.gallery);
    ASSERT_EQ(std::system(("SLURM_ARRAY_TASK_ID=g bash " + ag::report::shellQuote(gfile.string())).c_str()), 0);
    EXPECT_EQ(lines(readAll(root_ / "areagraph bin" / "args_g")),
              (std::vector<std::string>{"gallery", p.outDir, "--ended"}));
    // A folder Slurm cannot name in --output is refused up front.
    EXPECT_THROW(ag::report::checkSlurmDir("/tmp/a\\b"), ag::UsageError);
    EXPECT_THROW(ag::report::checkSlurmDir("/tmp/a\nb"), ag::UsageError);
    EXPECT_NO_THROW(ag::report::checkSlurmDir(p.outDir));
}

TEST_F(SlurmScript, TheScriptRefusesToRunOutsideAnArray) {
    const fs::path file = root_ / "sweep.sbatch";
    writeAll(file, ag::report::slurmScripts(plan(2, 4)).sweep);
    const int rc = std::system(
        ("env -u SLURM_ARRAY_TASK_ID bash " + ag::report::shellQuote(file.string()) + " >/dev/null 2>&1 </dev/null")
            .c_str());
    EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 2) << rc;
}

TEST_F(SlurmScript, SlurmOptionsPassThroughToBothScripts) {
    SlurmPlan p = plan(2, 4);
    p.cpusPerTask = 3;
    for (const char *spec :
         {"partition=short", "time=01:30:00", "--mem=4G", "account=lab one", "comment=a#b\"c", "exclusive"}) {
        p.opts.push_back(ag::report::parseSlurmOpt(spec));
    }
    EXPECT_EQ(p.opts[2], (SlurmOpt{"mem", "4G", true}));
    EXPECT_EQ(p.opts[5], (SlurmOpt{"exclusive", "", false}));
    const ag::report::SlurmScripts s = ag::report::slurmScripts(p);
    for (const std::string *script : {&s.sweep, &s.gallery}) {
        expectDirectivesFirst(*script);
        EXPECT_EQ(sbatchValue(*script, "partition"), "short");
        EXPECT_EQ(sbatchValue(*script, "time"), "01:30:00");
        EXPECT_EQ(sbatchValue(*script, "mem"), "4G");
        EXPECT_EQ(sbatchValue(*script, "account"), "lab one");
        EXPECT_EQ(sbatchValue(*script, "comment"), "a#b\"c");
        EXPECT_NE(script->find("\n#SBATCH --exclusive\n"), std::string::npos);
    }
    // -j is the array tasks' CPU count; the gallery job needs one.
    EXPECT_EQ(sbatchValue(s.sweep, "cpus-per-task"), "3");
    EXPECT_EQ(sbatchValue(s.gallery, "cpus-per-task"), "<no #SBATCH --cpus-per-task>");
    EXPECT_EQ(sbatchValue(s.sweep, "job-name"), "areagraph-sweep");
    EXPECT_EQ(sbatchValue(s.gallery, "job-name"), "areagraph-gallery");
    // A job name of the user's replaces the default one.
    p.opts.push_back(ag::report::parseSlurmOpt("job-name=mine"));
    EXPECT_EQ(sbatchValue(ag::report::slurmScripts(p).sweep, "job-name"), "mine");
}

TEST(SlurmOpt, RefusesWhatTheScriptsSetAndMalformedKeys) {
    for (const char *spec : {"array=0-9", "output=x.out", "error=x.err", "chdir=/tmp", "dependency=afterok:1",
                             "cpus-per-task=4", "o=x", "=short", "part ition=x", "1x=2", "", "time=1\n#SBATCH x"}) {
        try {
            ag::report::parseSlurmOpt(spec);
            ADD_FAILURE() << "no error for '" << spec << "'";
        } catch (const ag::UsageError &e) {
            EXPECT_NE(std::string(e.what()).find("--slurm-opt"), std::string::npos) << e.what();
        }
    }
}

} // namespace
