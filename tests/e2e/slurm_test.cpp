// `areagraph sweep --slurm` (issue 17) against a real Slurm: a single-node cluster (munged, slurmctld, slurmd)
// started in a temporary folder, each daemon stopped by its own pid. A 2-map x 3-value sweep runs as a 3-task
// array; one task is cancelled on purpose (its jobs show as failed), the same command submitted again completes
// them, and the merged results equal the same sweep run locally with -j 2. Without root or the Slurm packages
// the cluster test skips, saying why; with CI set it fails instead (CI must run it).
// The command-line checks (--dry-run, no sbatch on PATH, bad values) need no cluster.
// GCC 12 reports a false -Wrestrict inside std::string's operator+ as inlined into runCli (GCC bug 105329).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
#include "e2e/cli_runner.hpp"

#include <arpa/inet.h>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <gtest/gtest.h>
#include <map>
#include <netinet/in.h>
#include <random>
#include <regex>
#include <set>
#include <sys/socket.h>
#include <thread>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using ag::test::describe;
using ag::test::readAll;
using ag::test::readJson;
using ag::test::runCli;
using ag::test::shellQuote;
using ag::test::TempDir;
using ag::test::writeAll;
using nlohmann::json;

/// Runs a shell command, returning its exit code and output (stdout and stderr together).
std::pair<int, std::string> sh(const std::string &cmd) {
    const std::string cap = fs::temp_directory_path() / ("ag_slurm_sh_" + std::to_string(::getpid()));
    const int status = std::system((cmd + " >" + shellQuote(cap) + " 2>&1 </dev/null").c_str());
    std::string out = readAll(cap);
    std::error_code ec;
    fs::remove(cap, ec);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string onPath(const std::string &name) {
    const auto [rc, out] = sh("command -v " + name);
    return rc == 0 ? out.substr(0, out.find('\n')) : "";
}

int freePort() {
    const int s = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = 0;
    socklen_t len = sizeof a;
    int port = 0;
    if (s >= 0 && bind(s, reinterpret_cast<sockaddr *>(&a), sizeof a) == 0 &&
        getsockname(s, reinterpret_cast<sockaddr *>(&a), &len) == 0) {
        port = ntohs(a.sin_port);
    }
    if (s >= 0) {
        close(s);
    }
    return port;
}

bool waitFor(const std::function<bool()> &done, double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
        if (done()) {
            return true;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    return done();
}

/// A single-node Slurm cluster in a temporary folder; the daemons are stopped by their pids when it goes.
class Cluster {
  public:
    /// Starts munged, slurmctld and slurmd. @return "" when the node is up, else why it could not be.
    std::string start() {
        if (geteuid() != 0) {
            return "not root (munged, slurmctld and slurmd are started as root here)";
        }
        for (const char *tool : {"munged", "slurmctld", "slurmd", "sbatch", "scontrol", "scancel", "sinfo"}) {
            if (onPath(tool).empty() && !fs::exists(std::string("/usr/sbin/") + tool)) {
                return std::string(tool) + " not installed (Debian packages slurm-wlm munge; scripts/install-deps.sh)";
            }
        }
        char tmpl[] = "/tmp/ag_slurm_XXXXXX"; // slurm.conf paths may not hold spaces
        if (mkdtemp(tmpl) == nullptr) {
            return "mkdtemp failed";
        }
        dir_ = tmpl;
        // munged wants every folder above its socket searchable by all and its key readable by it alone.
        fs::permissions(dir_, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                                  fs::perms::others_read | fs::perms::others_exec);
        for (const char *d : {"munge", "state", "spool", "log"}) {
            fs::create_directories(dir_ / d);
            fs::permissions(dir_ / d, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                                          fs::perms::others_read | fs::perms::others_exec);
        }
        std::string key(1024, '\0');
        std::random_device rd;
        for (char &c : key) {
            c = static_cast<char>(rd() & 0xff);
        }
        writeAll(dir_ / "munge/munge.key", key);
        fs::permissions(dir_ / "munge/munge.key", fs::perms::owner_read);
        const std::string m = (dir_ / "munge").string();
        const std::string munged = onPath("munged").empty() ? "/usr/sbin/munged" : onPath("munged");
        auto r =
            sh(shellQuote(munged) + " --key-file=" + m + "/munge.key --socket=" + m + "/munge.socket" +
               " --pid-file=" + m + "/munged.pid --log-file=" + m + "/munged.log --seed-file=" + m + "/munged.seed");
        if (r.first != 0) {
            return "munged did not start: " + r.second + readAll(m + "/munged.log");
        }
        pids_.push_back(dir_ / "munge/munged.pid");

        char host[256] = {};
        gethostname(host, sizeof host - 1);
        std::string shortHost = host;
        shortHost = shortHost.substr(0, shortHost.find('.'));
        const std::string d = dir_.string();
        const int ctldPort = freePort();
        int dPort = freePort();
        while (dPort == ctldPort) {
            dPort = freePort();
        }
        writeAll(
            dir_ / "slurm.conf",
            "ClusterName=agtest\nSlurmctldHost=" + shortHost +
                "(127.0.0.1)\nSlurmctldPort=" + std::to_string(ctldPort) + "\nSlurmdPort=" + std::to_string(dPort) +
                "\nAuthType=auth/munge\nCredType=cred/munge\nAuthInfo=socket=" + m +
                "/munge.socket\nSlurmUser=root\nSlurmdUser=root\nStateSaveLocation=" + d +
                "/state\nSlurmdSpoolDir=" + d + "/spool\nSlurmctldPidFile=" + d + "/slurmctld.pid\nSlurmdPidFile=" + d +
                "/slurmd.pid\nSlurmctldLogFile=" + d + "/log/slurmctld.log\nSlurmdLogFile=" + d +
                "/log/slurmd.log\n"
                "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\nSelectType=select/cons_tres\n"
                "SelectTypeParameters=CR_CPU\nSchedulerType=sched/builtin\nJobAcctGatherType=jobacct_gather/none\n"
                "AccountingStorageType=accounting_storage/none\nMpiDefault=none\nReturnToService=2\n"
                "MinJobAge=600\nKillWait=2\nNodeName=" +
                shortHost +
                " NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN\nPartitionName=debug Nodes=ALL Default=YES "
                "MaxTime=INFINITE State=UP\n");
        const std::string conf = (dir_ / "slurm.conf").string();
        setenv("SLURM_CONF", conf.c_str(), 1); // sbatch, squeue, scontrol (and areagraph's sbatch) read it
        for (const char *daemon : {"slurmctld", "slurmd"}) {
            const std::string bin = onPath(daemon).empty() ? std::string("/usr/sbin/") + daemon : onPath(daemon);
            r = sh(shellQuote(bin) + " -f " + conf);
            pids_.push_back(dir_ / (std::string(daemon) + ".pid"));
            if (r.first != 0) {
                return std::string(daemon) + " did not start: " + r.second + log();
            }
        }
        const bool idle = waitFor([] { return sh("sinfo -h -o %T").second.find("idle") != std::string::npos; }, 30);
        if (!idle) {
            return "the node did not come up idle: " + sh("sinfo").second + log();
        }
        return "";
    }

    ~Cluster() {
        // Any job left (a failed test) is cancelled first, then each daemon is stopped by its pid, last started
        // first.
        if (!jobs_.empty()) {
            std::string ids;
            for (const std::string &j : jobs_) {
                ids += (ids.empty() ? "" : ",") + j;
            }
            sh("scancel " + ids);
        }
        for (auto it = pids_.rbegin(); it != pids_.rend(); ++it) {
            const std::string text = readAll(*it);
            const pid_t pid = static_cast<pid_t>(std::atol(text.c_str()));
            if (pid <= 1) {
                continue;
            }
            kill(pid, SIGTERM);
            if (!waitFor([pid] { return kill(pid, 0) != 0; }, 10)) {
                kill(pid, SIGKILL);
            }
        }
        unsetenv("SLURM_CONF");
        std::error_code ec;
        if (!dir_.empty()) {
            fs::remove_all(dir_, ec);
        }
    }

    std::string log() const {
        return "\n--- slurmctld.log:\n" + readAll(dir_ / "log/slurmctld.log") + "\n--- slurmd.log:\n" +
               readAll(dir_ / "log/slurmd.log");
    }

    /// Remembers a job id to cancel if the test ends early.
    void track(const std::string &id) { jobs_.push_back(id); }

  private:
    fs::path dir_;
    std::vector<fs::path> pids_;
    std::vector<std::string> jobs_;
};

/// The job's state from scontrol ("" when unknown).
std::string jobState(const std::string &id) {
    const std::string out = sh("scontrol -o show job " + id).second;
    std::smatch m;
    return std::regex_search(out, m, std::regex("JobState=([A-Z_]+)")) ? m[1].str() : "";
}

bool ended(const std::string &state) {
    return state == "COMPLETED" || state == "FAILED" || state == "CANCELLED" || state == "TIMEOUT" ||
           state == "OUT_OF_MEMORY" || state == "NODE_FAIL" || state == "PREEMPTED";
}

/// Every `src="..."` and `href="..."` of a page that names a file (not a #anchor or a URL), URL-decoded.
std::vector<std::string> linkedFiles(const std::string &html) {
    std::vector<std::string> files;
    const std::regex attr("(?:src|href)=\"([^\"#?][^\"]*)\"");
    for (auto it = std::sregex_iterator(html.begin(), html.end(), attr); it != std::sregex_iterator(); ++it) {
        const std::string v = (*it)[1].str();
        if (v.find("://") != std::string::npos || v.rfind("data:", 0) == 0) {
            continue;
        }
        std::string dec;
        for (size_t i = 0; i < v.size(); ++i) {
            if (v[i] == '%' && i + 2 < v.size()) {
                dec += static_cast<char>(std::stoi(v.substr(i + 1, 2), nullptr, 16));
                i += 2;
            } else {
                dec += v[i];
            }
        }
        files.push_back(dec.substr(0, dec.find('#')));
    }
    return files;
}

/// The rows of a results.json by job id.
std::map<std::string, json> rowsById(const json &results) {
    std::map<std::string, json> rows;
    for (const json &r : results["jobs"]) {
        rows[r.value("id", "")] = r;
    }
    return rows;
}

/// A results.csv without the columns that differ between two runs of the same jobs (times, folders, map path).
std::map<std::string, std::string> csvComparable(const std::string &csv) {
    std::istringstream is(csv);
    std::string header;
    std::getline(is, header);
    std::vector<std::string> cols;
    std::istringstream hs(header);
    for (std::string c; std::getline(hs, c, ',');) {
        cols.push_back(c);
    }
    std::map<std::string, std::string> rows;
    for (std::string line; std::getline(is, line);) {
        std::istringstream ls(line);
        std::string kept;
        std::string id;
        size_t i = 0;
        for (std::string v; std::getline(ls, v, ','); ++i) {
            const std::string c = i < cols.size() ? cols[i] : "?";
            if (c == "id") {
                id = v;
            }
            if (c == "elapsed_s" || c == "dir" || c.rfind("time_", 0) == 0) {
                continue;
            }
            kept += c + "=" + v + ";";
        }
        rows[id] = kept;
    }
    return rows;
}

class SlurmCli : public ::testing::Test {
  protected:
    void SetUp() override {
        if (!fs::exists(AG_CLI)) {
            GTEST_SKIP() << "areagraph binary not built: " << AG_CLI;
        }
    }
    std::string maps = std::string(AG_SOURCE_DIR) + "/maps";
    std::vector<std::string> sweepArgs(const std::string &out) const {
        return {"sweep",
                maps + "/office.yaml",
                maps + "/cluttered.yaml",
                "--param",
                "voronoi.clearance_m=0.1,0.15,0.2",
                "--gt",
                maps,
                "-o",
                out};
    }
};

TEST_F(SlurmCli, DryRunWritesTheScriptsAndAPendingGallery) {
    TempDir t;
    auto args = sweepArgs(t / "dry run");
    args.insert(args.end(), {"--slurm", "--dry-run", "--slurm-opt", "partition=short", "--slurm-tasks", "4"});
    const auto r = runCli(args);
    ASSERT_EQ(r.code, 0) << describe(r);
    const std::string script = readAll(t / "dry run/sweep.sbatch");
    EXPECT_NE(script.find("#SBATCH --array=0-3\n"), std::string::npos) << script;
    EXPECT_NE(script.find("#SBATCH --partition=\"short\"\n"), std::string::npos) << script;
    EXPECT_NE(script.find("--shard \"$((SLURM_ARRAY_TASK_ID + 1))/${tasks}\" --resume"), std::string::npos);
    EXPECT_NE(script.find("--keep"), std::string::npos);
    EXPECT_NE(readAll(t / "dry run/gallery.sbatch").find("gallery"), std::string::npos);
    EXPECT_NE(r.out.find("nothing submitted"), std::string::npos) << r.out;
    const json plan = readJson(t / "dry run/slurm/plan.json");
    EXPECT_EQ(plan["jobs"].size(), 6u);
    EXPECT_EQ(plan["slurm"]["tasks"], 4);
    const json res = readJson(t / "dry run/results.json");
    ASSERT_EQ(res["jobs"].size(), 6u);
    for (const json &j : res["jobs"]) {
        EXPECT_EQ(j["status"], "pending");
    }
    // The gallery's --ended marks every job of the never-submitted array failed, naming its task.
    const auto g = runCli({"gallery", t / "dry run", "--ended"});
    ASSERT_EQ(g.code, 0) << describe(g);
    const json ended = readJson(t / "dry run/results.json");
    EXPECT_EQ(ended["jobs"][5]["status"], "failed");
    EXPECT_NE(ended["jobs"][5]["error"].get<std::string>().find("Slurm array task 1 (shard 2/4)"), std::string::npos)
        << ended["jobs"][5];
}

TEST_F(SlurmCli, WithoutSbatchOnPathItIsAnErrorUnlessDryRun) {
    TempDir t;
    fs::create_directories(t / "empty");
    const std::string oldPath = std::getenv("PATH") ? std::getenv("PATH") : "";
    setenv("PATH", (t / "empty").c_str(), 1);
    auto args = sweepArgs(t / "out");
    args.push_back("--slurm");
    const auto r = runCli(args);
    const bool wrote = fs::exists(t / "out/sweep.sbatch");
    auto dry = args;
    dry.push_back("--dry-run");
    const auto d = runCli(dry);
    setenv("PATH", oldPath.c_str(), 1);
    EXPECT_EQ(r.code, 2) << describe(r);
    EXPECT_NE(r.err.find("error: sweep --slurm: sbatch is not on PATH"), std::string::npos) << r.err;
    EXPECT_FALSE(wrote);
    EXPECT_EQ(d.code, 0) << describe(d);
    EXPECT_TRUE(fs::exists(t / "out/sweep.sbatch"));
}

TEST_F(SlurmCli, BadSlurmValuesAreUsageErrorsNamingThem) {
    TempDir t;
    const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
        {{"--slurm", "--dry-run", "--slurm-tasks", "7"}, "--slurm-tasks 7"},
        {{"--slurm", "--dry-run", "--slurm-tasks", "0"}, "--slurm-tasks 0"},
        {{"--slurm", "--dry-run", "--slurm-opt", "array=0-3"}, "--slurm-opt 'array=0-3'"},
        {{"--slurm", "--dry-run", "--shard", "1/2"}, "--shard 1/2"},
        {{"--dry-run"}, "--dry-run: needs --slurm"},
        {{"--slurm-opt", "partition=x"}, "--slurm-opt: needs --slurm"},
        {{"--keep", "thumb,bogus"}, "unknown item 'bogus'"},
    };
    for (const auto &[extra, want] : cases) {
        auto args = sweepArgs(t / "bad");
        args.insert(args.end(), extra.begin(), extra.end());
        const auto r = runCli(args);
        EXPECT_EQ(r.code, 2) << want << "\n" << describe(r);
        EXPECT_NE(r.err.find(want), std::string::npos) << r.err;
    }
    EXPECT_FALSE(fs::exists(t / "bad/sweep.sbatch"));
}

TEST_F(SlurmCli, ArrayOnARealClusterMatchesTheLocalSweepAndResumesACancelledTask) {
    Cluster cluster;
    const std::string why = cluster.start();
    if (!why.empty()) {
        if (std::getenv("CI") != nullptr) {
            FAIL() << "CI must run the Slurm test, but the cluster could not start: " << why;
        }
        GTEST_SKIP() << "Slurm test skipped: " << why;
    }
    TempDir t;
    const auto t0 = std::chrono::steady_clock::now();
    // The same sweep locally, the reference.
    auto local = sweepArgs(t / "local");
    local.insert(local.end(), {"-j", "2"});
    const auto lr = runCli(local);
    ASSERT_EQ(lr.code, 0) << describe(lr);

    // On the cluster, into a folder whose name has a space; task 2 is cancelled right after submission.
    const std::string out = t / "on slurm";
    auto onSlurm = sweepArgs(out);
    onSlurm.insert(onSlurm.end(), {"--slurm", "--slurm-tasks", "3"});
    const auto s1 = runCli(onSlurm);
    ASSERT_EQ(s1.code, 0) << describe(s1) << cluster.log();
    std::smatch m;
    ASSERT_TRUE(std::regex_search(s1.out, m, std::regex("array job ([0-9]+) .* gallery job ([0-9]+)"))) << s1.out;
    const std::string array1 = m[1].str();
    const std::string gallery1 = m[2].str();
    cluster.track(array1);
    cluster.track(gallery1);
    EXPECT_NE(s1.out.find("squeue -j " + array1 + "," + gallery1), std::string::npos) << s1.out;
    EXPECT_NE(s1.out.find("sacct -j"), std::string::npos) << s1.out;
    const json plan = readJson(out + "/slurm/plan.json");
    EXPECT_EQ(plan["slurm"]["array_job"], array1);
    EXPECT_EQ(plan["slurm"]["gallery_job"], gallery1);
    const auto c = sh("scancel " + array1 + "_2");
    EXPECT_EQ(c.first, 0) << c.second;
    ASSERT_TRUE(waitFor([&] { return ended(jobState(gallery1)); }, 120))
        << "gallery job " << gallery1 << ": " << jobState(gallery1) << "\n"
        << sh("squeue").second << cluster.log();
    EXPECT_EQ(jobState(gallery1), "COMPLETED") << readAll(out + "/slurm/gallery_" + gallery1 + ".out");

    // Task 2 runs jobs 2 and 5 (index % 3 == 2): the cancelled task's jobs show as failed, the others ok.
    json res = readJson(out + "/results.json");
    ASSERT_EQ(res["jobs"].size(), 6u) << res.dump(1);
    std::map<std::string, std::string> firstRun;
    for (const json &j : res["jobs"]) {
        const int index = j["index"];
        if (index % 3 == 2) {
            EXPECT_EQ(j["status"], "failed") << j;
            EXPECT_NE(j.value("error", "").find("Slurm array task 2"), std::string::npos) << j;
        } else {
            EXPECT_EQ(j["status"], "ok") << j << "\n" << readAll(out + "/slurm/sweep_" + array1 + "_0.out");
            firstRun[j["id"]] = readAll(out + "/" + j["dir"].get<std::string>() + "/job.json");
        }
    }
    const std::string html1 = readAll(out + "/index.html");
    EXPECT_NE(html1.find("Failed jobs (2)"), std::string::npos);
    EXPECT_NE(html1.find("Slurm array task 2"), std::string::npos);

    // The same command again: only the two failed jobs run, and the gallery is complete.
    const auto s2 = runCli(onSlurm);
    ASSERT_EQ(s2.code, 0) << describe(s2);
    ASSERT_TRUE(std::regex_search(s2.out, m, std::regex("array job ([0-9]+) .* gallery job ([0-9]+)"))) << s2.out;
    const std::string array2 = m[1].str();
    const std::string gallery2 = m[2].str();
    cluster.track(array2);
    cluster.track(gallery2);
    ASSERT_TRUE(waitFor([&] { return ended(jobState(gallery2)); }, 120))
        << "gallery job " << gallery2 << ": " << jobState(gallery2) << cluster.log();
    EXPECT_EQ(jobState(array2 + "_2"), "COMPLETED") << readAll(out + "/slurm/sweep_" + array2 + "_2.out");
    res = readJson(out + "/results.json");
    ASSERT_EQ(res["jobs"].size(), 6u);
    for (const json &j : res["jobs"]) {
        EXPECT_EQ(j["status"], "ok") << j;
        const auto it = firstRun.find(j["id"]);
        if (it != firstRun.end()) { // finished the first time: skipped by --resume, its marker unchanged
            EXPECT_EQ(readAll(out + "/" + j["dir"].get<std::string>() + "/job.json"), it->second) << j["id"];
        }
    }
    EXPECT_NE(readAll(out + "/slurm/sweep_" + array2 + "_0.out").find("already done"), std::string::npos);

    // Same rows and scores as the local sweep.
    const json ref = readJson(t / "local/results.json");
    const auto a = rowsById(ref);
    const auto b = rowsById(res);
    ASSERT_EQ(a.size(), b.size());
    for (const auto &[id, row] : a) {
        ASSERT_TRUE(b.count(id)) << id;
        const json &o = b.at(id);
        EXPECT_EQ(o["index"], row["index"]) << id;
        EXPECT_EQ(o["params"], row["params"]) << id;
        EXPECT_EQ(o["counts"], row["counts"]) << id;
        EXPECT_EQ(o["scores"], row["scores"]) << id;
        EXPECT_EQ(o["alpha"], row["alpha"]) << id;
        EXPECT_EQ(o["map_hash"], row["map_hash"]) << id;
        EXPECT_TRUE(o.contains("scores")) << id;
    }
    const auto csvLocal = csvComparable(readAll(t / "local/results.csv"));
    const auto csvSlurm = csvComparable(readAll(out + "/results.csv"));
    EXPECT_EQ(csvLocal, csvSlurm);

    // Every file the gallery links exists (thumbnails, reports, logs, the data files).
    const std::string html = readAll(out + "/index.html");
    const std::vector<std::string> links = linkedFiles(html);
    size_t images = 0;
    for (const std::string &f : links) {
        EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
        images += f.size() > 4 && f.compare(f.size() - 4, 4, ".png") == 0 ? 1 : 0;
    }
    EXPECT_GE(images, 6u) << "a thumbnail per job";
    EXPECT_EQ(html.find("Failed jobs (0)") != std::string::npos, true);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "slurm e2e: local sweep, two submissions and galleries in " << s << " s\n";
}

} // namespace
