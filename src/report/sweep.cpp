// areagraph sweep: job planning, running each job as its own `areagraph run` process, collecting results.
#include "ag/report/sweep.hpp"

#include "ag/errors.hpp"
#include "ag/fs_util.hpp"
#include "ag/params.hpp"
#include "ag/parse_number.hpp"
#include "ag/report/compare.hpp"
#include "ag/report/gallery.hpp"
#include "ag/report/report.hpp"
#include "ag/report/slurm.hpp"
#include "thumbnail.hpp"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <spawn.h>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

extern char **environ;

namespace ag::report {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr size_t kMaxValues = 10000;
constexpr int kThumbW = 360;
constexpr int kThumbH = 270;

/// Decimals written in a number's text ("0.25" -> 2, "3" -> 0); -1 when it uses an exponent.
int decimalsOf(const std::string &s) {
    if (s.find_first_of("eE") != std::string::npos) {
        return -1;
    }
    const auto dot = s.find('.');
    return dot == std::string::npos ? 0 : static_cast<int>(s.size() - dot - 1);
}

std::string formatValue(double v, int decimals) {
    char buf[64];
    if (decimals < 0) {
        std::snprintf(buf, sizeof buf, "%.12g", v);
    } else {
        std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    }
    std::string s = buf;
    if (s == "-0" || (s.rfind("-0.", 0) == 0 && s.find_first_not_of("-0.") == std::string::npos)) {
        s.erase(0, 1); // no "-0.0" from rounding
    }
    return s;
}

std::string sanitize(const std::string &s) {
    std::string out;
    for (const char c : s) {
        const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                        c == '_' || c == '=' || c == '+' || c == '-';
        out += ok ? c : '_';
    }
    return out;
}

std::string mapStem(const std::string &path) {
    const std::string stem = fs::path(path).stem().string();
    return stem.empty() ? "map" : stem;
}

std::string fmtDuration(double s) {
    if (!std::isfinite(s) || s < 0) {
        return "--:--";
    }
    const long t = std::lround(s);
    char buf[32];
    if (t >= 3600) {
        std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
    } else {
        std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
    }
    return buf;
}

std::string signalName(int sig) {
    const char *n = strsignal(sig);
    return n ? n : "unknown signal";
}

struct Outcome {
    int exitCode = 0;
    std::string error;
    double elapsedS = 0.0;
};

/// Runs one job as a child process; never throws for a job's own failure.
Outcome runProcess(const SweepJob &job, const std::string &jobDir, const SweepOptions &opt) {
    std::vector<std::string> args = jobCommand(job, jobDir, opt, false);
    std::vector<char *> argv;
    for (std::string &a : args) {
        argv.push_back(a.data());
    }
    argv.push_back(nullptr);

    const std::string outLog = jobDir + "/stdout.log";
    const std::string errLog = jobDir + "/stderr.log";
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, outLog.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, errLog.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);

    Outcome out;
    const auto t0 = std::chrono::steady_clock::now();
    pid_t pid = -1;
    // Each job gets its share of the cores: OpenCV (built with TBB here) would otherwise start a worker per core
    // in every job, and N jobs would fight over the same cores (and spin waiting for each other).
    std::vector<std::string> envStore;
    const int threads =
        opt.threadsPerJob > 0 ? opt.threadsPerJob : std::max(1, availableCores() / std::max(1, opt.jobs));
    for (const char *var : {"OPENCV_FOR_THREADS_NUM", "OMP_NUM_THREADS"}) {
        if (std::getenv(var) == nullptr) {
            envStore.push_back(std::string(var) + "=" + std::to_string(threads));
        }
    }
    std::vector<char *> envp;
    for (char **e = environ; e != nullptr && *e != nullptr; ++e) {
        envp.push_back(*e);
    }
    for (std::string &e : envStore) {
        envp.push_back(e.data());
    }
    envp.push_back(nullptr);
    const int rc = posix_spawn(&pid, opt.exe.c_str(), &fa, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) {
        out.exitCode = 127;
        out.error = "cannot start " + opt.exe + ": " + std::strerror(rc);
        return out;
    }
    int status = 0;
    while (waitpid(pid, &status, 0) < 0) {
        if (errno != EINTR) {
            out.exitCode = 127;
            out.error = std::string("waitpid failed: ") + std::strerror(errno);
            return out;
        }
    }
    out.elapsedS = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::string errText;
    try {
        errText = readFile(errLog);
    } catch (const Error &) {
        errText.clear();
    }
    if (WIFEXITED(status)) {
        out.exitCode = WEXITSTATUS(status);
        if (out.exitCode != 0) {
            out.error = lastLine(errText);
            if (out.error.empty()) {
                out.error = "exited with code " + std::to_string(out.exitCode) + " and no message";
            }
        }
    } else if (WIFSIGNALED(status)) {
        const int sig = WTERMSIG(status);
        out.exitCode = 128 + sig;
        const std::string last = lastLine(errText);
        out.error = "crashed: " + signalName(sig) + " (signal " + std::to_string(sig) + ")" +
                    (last.empty() ? "" : "; last message: " + last);
    }
    return out;
}

json readJsonFile(const std::string &path) {
    try {
        return json::parse(readFile(path));
    } catch (const json::exception &) {
        return json();
    } catch (const Error &) {
        return json();
    }
}

const std::vector<std::string> kKeepItems = {"thumb",    "areagraph.json", "labels.png", "log",
                                             "report",   "figure",         "svg",        "pdf",
                                             "overview", "layers",         "exports",    "all"};

bool keeps(const std::vector<std::string> &keep, const std::string &item) {
    return std::find(keep.begin(), keep.end(), "all") != keep.end() ||
           std::find(keep.begin(), keep.end(), item) != keep.end();
}

/// Deletes what a finished job does not keep; areagraph.json stays until the caller has read it.
void pruneJob(const std::string &jobDir, const std::vector<std::string> &keep) {
    std::error_code ec;
    std::vector<fs::path> drop;
    for (const auto &e : fs::directory_iterator(jobDir, ec)) {
        const std::string item = keepItemOf(e.path().filename().string());
        if (!item.empty() && item != "areagraph.json" && !keeps(keep, item)) {
            drop.push_back(e.path());
        }
    }
    for (const fs::path &p : drop) {
        fs::remove_all(p, ec);
    }
}

std::string progressLine(int done, int total, int failed, double elapsed, int ranNow) {
    const int width = 28;
    const double frac = total > 0 ? static_cast<double>(done) / total : 1.0;
    const int filled = static_cast<int>(frac * width);
    std::string bar = "[" + std::string(static_cast<size_t>(filled), '#') +
                      std::string(static_cast<size_t>(width - filled), '.') + "]";
    const double rate = elapsed > 0 && ranNow > 0 ? ranNow / elapsed : 0.0;
    const int left = total - done;
    char buf[200];
    std::snprintf(buf, sizeof buf, "sweep %s %d/%d %3.0f%% | %.2f jobs/s | left %s | %s elapsed%s", bar.c_str(), done,
                  total, frac * 100.0, rate, rate > 0 ? fmtDuration(left / rate).c_str() : "--:--",
                  fmtDuration(elapsed).c_str(), failed ? (" | " + std::to_string(failed) + " failed").c_str() : "");
    return buf;
}

} // namespace

std::vector<std::string> parseKeepList(const std::string &list) {
    std::vector<std::string> items;
    for (const std::string &item : split(list, ',')) {
        if (std::find(kKeepItems.begin(), kKeepItems.end(), item) == kKeepItems.end()) {
            std::string known;
            for (const std::string &k : kKeepItems) {
                known += (known.empty() ? "" : ", ") + k;
            }
            throw UsageError("--keep '" + list + "': unknown item '" + item + "' (known: " + known + ")");
        }
        if (std::find(items.begin(), items.end(), item) == items.end()) {
            items.push_back(item);
        }
    }
    return items;
}

std::string keepItemOf(const std::string &name) {
    static const std::map<std::string, std::string> kItems = {{"job.json", ""},
                                                              {"thumb.png", "thumb"},
                                                              {"areagraph.json", "areagraph.json"},
                                                              {"labels.png", "labels.png"},
                                                              {"stdout.log", "log"},
                                                              {"stderr.log", "log"},
                                                              {"report.html", "report"},
                                                              {"figure.png", "figure"},
                                                              {"figure.svg", "svg"},
                                                              {"figure.pdf", "pdf"},
                                                              {"overview.png", "overview"},
                                                              {"layers", "layers"},
                                                              {"legend", "layers"}}; // per-layer legends
    const auto it = kItems.find(name);
    if (it != kItems.end()) {
        return it->second;
    }
    // The export formats of `run` (GeoJSON, osmAG, GraphML, dot, the ROS label map); a file of any other kind is
    // not the run's to drop and stays.
    const std::string ext = fs::path(name).extension().string();
    for (const char *e : {".geojson", ".osm", ".graphml", ".dot", ".pgm", ".yaml", ".json"}) {
        if (ext == e) {
            return "exports";
        }
    }
    return "";
}

int availableCores() {
    auto count = [](const char *var) {
        const char *v = std::getenv(var);
        char *end = nullptr;
        const long n = v != nullptr ? std::strtol(v, &end, 10) : 0;
        return v != nullptr && end != v && *end == '\0' && n >= 1 && n <= 100000 ? static_cast<int>(n) : 0;
    };
    // In a Slurm job the node's cores are not ours: the job was given SLURM_CPUS_PER_TASK (--cpus-per-task), or
    // else the CPUs it holds on this node (one per task by default).
    if (const int n = count("SLURM_CPUS_PER_TASK")) {
        return n;
    }
    if (std::getenv("SLURM_JOB_ID") != nullptr) {
        const int n = count("SLURM_CPUS_ON_NODE");
        return n > 0 ? n : 1;
    }
    return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

std::vector<std::string> jobCommand(const SweepJob &job, const std::string &jobDir, const SweepOptions &opt,
                                    bool full) {
    std::vector<std::string> args = {opt.exe, "run", job.mapPath, "-o", jobDir};
    for (const auto &[k, v] : job.values) {
        args.push_back("--set");
        args.push_back(k + "=" + v);
    }
    if (!job.gtPath.empty()) {
        args.push_back("--gt");
        args.push_back(job.gtPath);
    }
    args.insert(args.end(), opt.extraArgs.begin(), opt.extraArgs.end());
    if (!full) {
        // Outputs --keep drops are not written at all where run can skip them; the PNG figure stays (thumbnail).
        if (!keeps(opt.keep, "exports")) {
            args.insert(args.end(), {"--export", "none"});
        }
        std::string formats = "png";
        for (const char *f : {"svg", "pdf"}) {
            formats += keeps(opt.keep, f) ? std::string(",") + f : "";
        }
        if (formats != "png,svg,pdf") {
            args.insert(args.end(), {"--format", formats});
        }
    }
    return args;
}

json sweepDocument(const std::vector<std::string> &maps, const std::vector<SweepParam> &params,
                   const std::vector<SweepJob> &jobs, const std::vector<std::string> &shards) {
    json doc = {{"format", "areagraph-sweep"}, {"version", 1}};
    json jp = json::array();
    for (const SweepParam &p : params) {
        jp.push_back({{"key", p.key}, {"values", p.values}});
    }
    doc["params"] = jp;
    json jm = json::array();
    for (const SweepJob &j : planJobs(maps, {}, "")) {
        jm.push_back(j.mapName);
    }
    doc["maps"] = jm;
    doc["shards"] = shards;
    json rows = json::array();
    for (const SweepJob &j : jobs) {
        rows.push_back(pendingRow(j));
    }
    doc["jobs"] = rows;
    return doc;
}

std::string lastLine(const std::string &textIn) {
    size_t end = textIn.size();
    while (end > 0) {
        while (end > 0 && (textIn[end - 1] == '\n' || textIn[end - 1] == '\r')) {
            --end;
        }
        const size_t nl = textIn.rfind('\n', end == 0 ? 0 : end - 1);
        const size_t begin = nl == std::string::npos ? 0 : nl + 1;
        std::string line = textIn.substr(begin, end - begin);
        // A progress redraw ends in carriage returns; only the text after the last one is shown.
        const auto cr = line.rfind('\r');
        if (cr != std::string::npos) {
            line = line.substr(cr + 1);
        }
        if (!trim(line).empty()) {
            return trim(line);
        }
        end = begin;
    }
    return "";
}

SweepParam parseSweepParam(const std::string &spec) {
    const std::string usage = "--param '" + spec + "': expected KEY=V1,V2,... or KEY=START:STOP:STEP";
    const auto eq = spec.find('=');
    if (eq == std::string::npos) {
        throw UsageError(usage);
    }
    SweepParam p;
    p.key = trim(spec.substr(0, eq));
    const std::string rhs = trim(spec.substr(eq + 1));
    if (p.key.empty() || rhs.empty()) {
        throw UsageError(usage);
    }
    if (rhs.find(':') != std::string::npos) {
        const std::vector<std::string> parts = split(rhs, ':');
        double start = 0;
        double stop = 0;
        double step = 0;
        if (parts.size() != 3 || !parseNumber(parts[0], start) || !parseNumber(parts[1], stop) ||
            !parseNumber(parts[2], step)) {
            throw UsageError("--param " + p.key + ": range '" + rhs + "' must be START:STOP:STEP with three numbers");
        }
        if (step == 0.0 || (stop - start) / step < -1e-9) {
            throw UsageError("--param " + p.key + ": range '" + rhs + "': STEP must be non-zero and lead from START " +
                             "to STOP");
        }
        const double steps = std::floor((stop - start) / step + 1e-9);
        if (steps + 1 > static_cast<double>(kMaxValues)) {
            throw UsageError("--param " + p.key + ": range '" + rhs + "' gives more than " +
                             std::to_string(kMaxValues) + " values");
        }
        int decimals = 0;
        for (const std::string &t : parts) {
            const int d = decimalsOf(t);
            decimals = (d < 0 || decimals < 0) ? -1 : std::max(decimals, d);
        }
        for (long i = 0; i <= static_cast<long>(steps); ++i) {
            p.values.push_back(formatValue(start + static_cast<double>(i) * step, decimals));
        }
    } else {
        p.values = split(rhs, ',');
        if (p.values.size() > kMaxValues) {
            throw UsageError("--param " + p.key + ": more than " + std::to_string(kMaxValues) + " values");
        }
    }
    std::set<std::string> seen;
    for (const std::string &v : p.values) {
        if (v.empty()) {
            throw UsageError("--param " + p.key + ": empty value in '" + rhs + "'");
        }
        if (!seen.insert(v).second) {
            throw UsageError("--param " + p.key + ": value '" + v + "' given twice");
        }
    }
    return p;
}

void checkSweepParams(const std::vector<SweepParam> &params) {
    std::set<std::string> keys;
    for (const SweepParam &sp : params) {
        if (!keys.insert(sp.key).second) {
            throw UsageError("--param " + sp.key + ": key given twice; list all its values in one --param");
        }
        for (const std::string &v : sp.values) {
            Params probe;
            try {
                setParam(probe, sp.key, v);
            } catch (const UsageError &e) {
                throw UsageError(std::string("--param ") + sp.key + "=" + v + ": " + e.what());
            }
        }
    }
}

Shard parseShard(const std::string &textIn) {
    const std::string usage = "--shard '" + textIn + "': expected K/N with 1 <= K <= N, e.g. 2/8";
    const auto slash = textIn.find('/');
    if (slash == std::string::npos) {
        throw UsageError(usage);
    }
    const std::string k = trim(textIn.substr(0, slash));
    const std::string n = trim(textIn.substr(slash + 1));
    auto isInt = [](const std::string &s) {
        return !s.empty() && s.size() < 8 &&
               std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
    };
    if (!isInt(k) || !isInt(n)) {
        throw UsageError(usage);
    }
    Shard s{std::stoi(k), std::stoi(n)};
    if (s.count < 1 || s.index < 1 || s.index > s.count) {
        throw UsageError(usage);
    }
    return s;
}

std::string jobId(const std::string &mapName, const std::vector<std::pair<std::string, std::string>> &values) {
    std::string id = sanitize(mapName);
    for (const auto &[k, v] : values) {
        id += "__" + sanitize(k) + "=" + sanitize(v);
    }
    return id;
}

void checkGtPattern(const std::string &pattern) {
    if (pattern.find("{name}") == std::string::npos) {
        throw UsageError("--gt-pattern '" + pattern + "': must contain {name} (the map's file stem), e.g. " +
                         kDefaultGtPattern);
    }
    const fs::path p(pattern);
    if (p.is_absolute() || std::any_of(p.begin(), p.end(), [](const fs::path &part) { return part == ".."; })) {
        throw UsageError("--gt-pattern '" + pattern + "': must be a file name inside the --gt folder");
    }
}

std::string gtFileFor(const std::string &gtDir, const std::string &pattern, const std::string &mapPath) {
    std::string name = pattern;
    const std::string stem = mapStem(mapPath);
    for (size_t at = name.find("{name}"); at != std::string::npos; at = name.find("{name}", at + stem.size())) {
        name.replace(at, 6, stem);
    }
    return (fs::path(gtDir) / name).string();
}

std::vector<SweepJob> planJobs(const std::vector<std::string> &maps, const std::vector<SweepParam> &params,
                               const std::string &gtDir, const std::string &gtPattern) {
    std::vector<SweepJob> jobs;
    std::map<std::string, int> stemCount;
    size_t combos = 1;
    for (const SweepParam &p : params) {
        combos *= p.values.size();
    }
    for (const std::string &mapPath : maps) {
        const std::string stem = mapStem(mapPath);
        const int n = ++stemCount[stem];
        const std::string name = n == 1 ? stem : stem + "-" + std::to_string(n);
        const std::string hash = mapHash(mapPath);
        std::string gt;
        if (!gtDir.empty()) {
            const std::string g = gtFileFor(gtDir, gtPattern, mapPath);
            std::error_code ec;
            if (fs::is_regular_file(g, ec)) {
                gt = g;
            }
        }
        for (size_t c = 0; c < combos; ++c) {
            SweepJob job;
            job.index = static_cast<int>(jobs.size());
            job.mapPath = mapPath;
            job.mapName = name;
            job.gtPath = gt;
            job.mapHash = hash;
            // Mixed-radix digits of c, the last parameter varying fastest.
            std::vector<size_t> digit(params.size());
            size_t rest = c;
            for (size_t i = params.size(); i-- > 0;) {
                digit[i] = rest % params[i].values.size();
                rest /= params[i].values.size();
            }
            for (size_t i = 0; i < params.size(); ++i) {
                job.values.emplace_back(params[i].key, params[i].values[digit[i]]);
            }
            job.id = jobId(name, job.values);
            jobs.push_back(std::move(job));
        }
    }
    return jobs;
}

std::string mapHash(const std::string &mapPath) {
    std::uint64_t h = 1469598103934665603ULL;
    auto mix = [&h](const std::string &bytes) {
        for (const char c : bytes) {
            h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ULL;
        }
    };
    std::string bytes;
    try {
        bytes = readFile(mapPath);
    } catch (const Error &) {
        return "";
    }
    mix(bytes);
    const std::string ext = fs::path(mapPath).extension().string();
    if (ext == ".yaml" || ext == ".yml") {
        // Only the `image:` line matters here; the YAML itself is read (and validated) by the job.
        std::istringstream is(bytes);
        for (std::string line; std::getline(is, line);) {
            const std::string t = trim(line);
            if (t.rfind("image:", 0) != 0) {
                continue;
            }
            std::string img = trim(t.substr(6));
            if (img.size() >= 2 && (img.front() == '"' || img.front() == '\'') && img.back() == img.front()) {
                img = img.substr(1, img.size() - 2);
            }
            const fs::path ip = fs::path(img).is_absolute() ? fs::path(img) : fs::path(mapPath).parent_path() / img;
            try {
                mix(readFile(ip.string()));
            } catch (const Error &) {
                // The job reports the missing image itself.
            }
            break;
        }
    }
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

std::vector<SweepJob> shardJobs(const std::vector<SweepJob> &jobs, const Shard &shard) {
    std::vector<SweepJob> out;
    for (const SweepJob &j : jobs) {
        if (j.index % shard.count == shard.index - 1) {
            out.push_back(j);
        }
    }
    return out;
}

json pendingRow(const SweepJob &job) {
    json params = json::object();
    for (const auto &[k, v] : job.values) {
        params[k] = v;
    }
    return {{"id", job.id},
            {"index", job.index},
            {"map", job.mapName},
            {"map_path", job.mapPath},
            {"dir", job.id},
            {"params", params},
            {"status", "pending"},
            {"exit_code", nullptr},
            {"error", ""},
            {"elapsed_s", nullptr},
            {"gt", job.gtPath},
            {"map_hash", job.mapHash},
            {"files", json::object()}};
}

json jobRow(const SweepJob &job, const std::string &jobDir, int exitCode, const std::string &error, double elapsedS) {
    json row = pendingRow(job);
    row["exit_code"] = exitCode;
    row["elapsed_s"] = std::round(elapsedS * 1000.0) / 1000.0;
    std::string err = error;
    const json doc = exitCode == 0 ? readJsonFile(jobDir + "/areagraph.json") : json();
    if (exitCode == 0 && !doc.is_object()) {
        err = "the job exited successfully but wrote no readable areagraph.json";
    }
    row["status"] = err.empty() ? "ok" : "failed";
    row["error"] = err;
    if (doc.is_object()) {
        const json &alpha = doc.value(json::json_pointer("/params/alpha"), json::object());
        row["alpha"] = {{"radius_m", alpha.value("radius_m", json())},
                        {"radius_px", alpha.value("radius_px", json())},
                        {"source", alpha.value("source", json())}};
        row["counts"] = doc.value("counts", json::object());
        // The full effective parameters of the cell (areagraph.json has them all, alpha aside).
        json eff = doc.value("params", json::object());
        eff.erase("alpha");
        row["effective_params"] = eff;
        row["timings"] = doc.value("timings", json::object());
        if (doc.contains("scores")) {
            row["scores"] = doc["scores"];
        }
    }
    json files = json::object();
    std::error_code ec;
    auto has = [&](const char *name) { return fs::is_regular_file(fs::path(jobDir) / name, ec); };
    if (has("figure.png")) {
        files["figure"] = "figure.png";
    } else if (has("overview.png")) {
        files["figure"] = "overview.png";
    }
    if (has("figure.svg")) {
        files["svg"] = "figure.svg";
    }
    if (has("thumb.png")) {
        files["thumb"] = "thumb.png";
    }
    if (has("report.html")) {
        files["report"] = "report.html";
    }
    if (has("stderr.log")) {
        files["log"] = "stderr.log";
    }
    row["files"] = files;
    return row;
}

void checkSweepInputs(const std::vector<std::string> &maps, const std::string &gtDir, const std::string &gtPattern) {
    for (const std::string &m : maps) {
        std::error_code ec;
        if (!fs::is_regular_file(m, ec)) {
            throw InputError("sweep: " + m + ": " + (fs::exists(m, ec) ? "not a regular file" : "no such file"));
        }
    }
    if (!gtDir.empty()) {
        std::error_code ec;
        if (!fs::is_directory(gtDir, ec)) {
            throw InputError("sweep: --gt " + gtDir + ": not a directory");
        }
        checkGtPattern(gtPattern);
        // Asked for scores: a map without its ground truth is refused before any job runs, naming the file.
        for (const std::string &m : maps) {
            const std::string g = gtFileFor(gtDir, gtPattern, m);
            if (!fs::is_regular_file(g, ec)) {
                throw InputError("sweep: --gt " + gtDir + ": no ground truth for " + m + " (looked for " + g +
                                 ", --gt-pattern '" + gtPattern + "')");
            }
        }
    }
}

SweepSummary runSweep(const std::vector<std::string> &maps, const std::vector<SweepParam> &params,
                      const std::string &gtDir, const SweepOptions &opt) {
    checkSweepInputs(maps, gtDir, opt.gtPattern);
    const std::vector<SweepJob> jobs = shardJobs(planJobs(maps, params, gtDir, opt.gtPattern), opt.shard);
    ensureDir(opt.outDir);
    auto say = [&](const std::string &s) {
        if (opt.out) {
            opt.out(s);
        }
    };

    json doc =
        sweepDocument(maps, params, {}, {std::to_string(opt.shard.index) + "/" + std::to_string(opt.shard.count)});

    SweepSummary sum;
    sum.total = static_cast<int>(jobs.size());
    std::vector<json> rows(jobs.size());
    std::vector<size_t> todo;
    for (size_t i = 0; i < jobs.size(); ++i) {
        const std::string jobDir = opt.outDir + "/" + jobs[i].id;
        if (opt.resume) {
            const json marker = readJsonFile(jobDir + "/job.json");
            if (marker.is_object() && marker.value("status", "") == "ok" && marker.value("id", "") == jobs[i].id &&
                marker.value("map_hash", "") == jobs[i].mapHash) { // an edited map is run again
                rows[i] = marker;
                rows[i]["index"] = jobs[i].index; // the order may differ when maps were added
                ++sum.skipped;
                ++sum.ok;
                continue;
            }
        }
        rows[i] = pendingRow(jobs[i]);
        todo.push_back(i);
    }

    std::mutex mu;
    std::condition_variable cv;
    int finished = sum.skipped;
    int running = 0;
    const auto t0 = std::chrono::steady_clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
    double lastPublish = 0.0; // elapsed() when results were last written
    double publishCost = 0.0; // seconds the last write took
    auto publish = [&]() {    // caller holds mu
        const double start = elapsed();
        doc["jobs"] = json(rows);
        writeSweepOutputs(doc, opt.outDir);
        lastPublish = elapsed();
        publishCost = lastPublish - start;
    };
    // A large sweep's gallery takes long to write (10,000 jobs: 12 MB of HTML), so between jobs the results are
    // rewritten at most every second and never for more than a tenth of the time; always after the last job.
    auto publishDue = [&]() {
        return finished == sum.total || elapsed() - lastPublish >= std::max(1.0, 10 * publishCost);
    };
    {
        std::lock_guard<std::mutex> lock(mu);
        publish();
    }
    if (sum.skipped > 0) {
        say("sweep: --resume: " + std::to_string(sum.skipped) + " of " + std::to_string(sum.total) +
            " jobs already done, skipped");
    }
    say("sweep: " + std::to_string(todo.size()) + " jobs to run, " + std::to_string(std::max(1, opt.jobs)) +
        " at a time, into " + opt.outDir + "/");

    std::atomic<size_t> next{0};
    std::string outputError;
    auto worker = [&]() {
        while (true) {
            const size_t k = next.fetch_add(1);
            if (k >= todo.size()) {
                return;
            }
            const size_t i = todo[k];
            const SweepJob &job = jobs[i];
            const std::string jobDir = opt.outDir + "/" + job.id;
            Outcome res;
            try {
                ensureDir(jobDir);
                std::error_code ec;
                fs::remove(fs::path(jobDir) / "job.json", ec);
                fs::remove(fs::path(jobDir) / "thumb.png", ec);
                {
                    std::lock_guard<std::mutex> lock(mu);
                    rows[i]["status"] = "running";
                    ++running;
                }
                res = runProcess(job, jobDir, opt);
                if (res.exitCode == 0) {
                    std::string src = (fs::path(jobDir) / "figure.png").string();
                    if (!fs::is_regular_file(src, ec)) {
                        src = (fs::path(jobDir) / "overview.png").string();
                    }
                    detail::makeThumbnail(src, jobDir + "/thumb.png", kThumbW, kThumbH);
                    pruneJob(jobDir, opt.keep);
                    const bool figuresGone = std::any_of(
                        kKeepItems.begin() + 5, kKeepItems.begin() + 10, // figure, svg, pdf, overview, layers
                        [&](const std::string &item) { return !keeps(opt.keep, item); });
                    if (keeps(opt.keep, "report") && figuresGone && fs::is_regular_file(jobDir + "/areagraph.json")) {
                        // The report shows the figures that are left, else the thumbnail.
                        FigureFiles figs = scanFigures(jobDir);
                        if (figs.figurePng.empty() && figs.overviewPng.empty() &&
                            fs::is_regular_file(jobDir + "/thumb.png", ec)) {
                            figs.figurePng = "thumb.png";
                        }
                        writeFileAtomic(jobDir + "/report.html", runReportHtml(loadRunDocument(jobDir), figs));
                    }
                }
            } catch (const Error &e) {
                res.exitCode = static_cast<int>(e.code());
                res.error = e.what();
            } catch (const std::exception &e) {
                res.exitCode = 1;
                res.error = std::string("sweep: internal: ") + e.what();
            }
            json row = jobRow(job, jobDir, res.exitCode, res.error, res.elapsedS);
            std::string command;
            SweepJob absJob = job; // absolute paths, so the command works from any folder
            absJob.mapPath = fs::absolute(job.mapPath).lexically_normal().string();
            absJob.gtPath = job.gtPath.empty() ? "" : fs::absolute(job.gtPath).lexically_normal().string();
            for (const std::string &a :
                 jobCommand(absJob, fs::absolute(jobDir).lexically_normal().string(), opt, true)) {
                const bool plain = !a.empty() && std::all_of(a.begin(), a.end(), [](char c) {
                    return std::isalnum(static_cast<unsigned char>(c)) || std::strchr("_./=:,+-", c) != nullptr;
                });
                command += (command.empty() ? "" : " ") + (plain ? a : shellQuote(a));
            }
            row["command"] = command; // remakes every output of the job, whatever --keep dropped
            if (res.exitCode == 0 && !keeps(opt.keep, "areagraph.json")) {
                std::error_code ec;
                fs::remove(fs::path(jobDir) / "areagraph.json", ec);
            }
            try {
                writeFileAtomic(jobDir + "/job.json", row.dump(1, ' ', false, json::error_handler_t::replace) + "\n");
            } catch (const Error &) {
                // The row still reaches results.json; only --resume loses this job.
            }
            std::lock_guard<std::mutex> lock(mu);
            --running;
            rows[i] = row;
            ++finished;
            ++sum.ran;
            const bool ok = row["status"] == "ok";
            ok ? ++sum.ok : ++sum.failed;
            try {
                if (publishDue()) {
                    publish();
                }
            } catch (const Error &e) {
                if (outputError.empty()) {
                    outputError = e.what();
                }
            }
            char tbuf[32];
            std::snprintf(tbuf, sizeof tbuf, "%.1f s", res.elapsedS);
            const std::string line = "sweep: [" + std::to_string(finished) + "/" + std::to_string(sum.total) + "] " +
                                     (ok ? "ok     " : "FAILED ") + job.id + " (" + tbuf + ")" +
                                     (ok ? "" : ": " + row["error"].get<std::string>());
            if (opt.progressBar) {
                if (!ok) {
                    say("\r\033[K" + line + "\n");
                }
            } else {
                say(line);
            }
            cv.notify_all();
        }
    };

    const int nWorkers = std::max(1, std::min<int>(opt.jobs, static_cast<int>(todo.size())));
    std::vector<std::thread> threads;
    if (!todo.empty()) {
        for (int w = 0; w < nWorkers; ++w) {
            threads.emplace_back(worker);
        }
    }
    if (opt.progressBar) {
        std::unique_lock<std::mutex> lock(mu);
        while (finished < sum.total) {
            say("\r\033[K" + progressLine(finished, sum.total, sum.failed, elapsed(), sum.ran));
            cv.wait_for(lock, std::chrono::milliseconds(500));
        }
        say("\r\033[K" + progressLine(finished, sum.total, sum.failed, elapsed(), sum.ran) + "\n");
    }
    for (std::thread &t : threads) {
        t.join();
    }
    if (outputError.empty() && !todo.empty()) {
        // The comparing gallery: every map's jobs in the colours of its reference run (compare.hpp).
        try {
            doc["jobs"] = json(rows);
            addComparisonImages(doc, opt.outDir);
            rows = doc["jobs"].get<std::vector<json>>();
            writeSweepOutputs(doc, opt.outDir);
        } catch (const Error &e) {
            outputError = e.what();
        }
    }
    if (!outputError.empty()) {
        throw OutputError(outputError);
    }
    for (size_t i = 0; i < jobs.size(); ++i) {
        if (rows[i].value("status", "") == "failed") {
            sum.firstFailedExit = rows[i].value("exit_code", 1);
            sum.firstFailure = jobs[i].id + ": " + rows[i].value("error", "");
            break;
        }
    }
    return sum;
}

} // namespace ag::report
