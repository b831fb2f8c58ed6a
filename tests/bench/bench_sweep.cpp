// Sweep benchmark (issue 5): a 3 x 3 parameter sweep on a ~1 MP map with `-j 2` against `-j 1`, measured in the
// same run; target ratio (time -j 1) / (time -j 2) >= 1.7 on this 2-core machine.
// Map: ../shared/maps/areagraph/input/Freiburg101_scan.png (1344 x 800 = 1.08 MP); without ../shared,
// maps/office.pgm resampled x1.5 by nearest neighbour (1200 x 750 = 0.9 MP).
// Each job is a full `areagraph run` (pipeline, figures, exports, report) in its own process, as a user's sweep.
// Run: build-*/tests/bench/ag_bench_sweep [--benchmark_repetitions=3 --benchmark_enable_random_interleaving=true]
#include "ag/map_io.hpp"

#include <algorithm>
#include <benchmark/benchmark.h>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace {

namespace fs = std::filesystem;

fs::path workDir() {
    static const fs::path d = fs::temp_directory_path() / ("ag_bench_sweep_" + std::to_string(::getpid()));
    return d;
}

/// The benchmark map: the real 1 MP dev map when ../shared is there, else office resampled to ~0.9 MP.
std::string benchMap() {
    static std::string path;
    if (!path.empty()) {
        return path;
    }
    const fs::path shared = fs::path(AG_SOURCE_DIR) / "../shared/maps/areagraph/input/Freiburg101_scan.png";
    if (fs::exists(shared)) {
        path = fs::weakly_canonical(shared).string();
        return path;
    }
    const ag::OccupancyGrid g = ag::loadMap(std::string(AG_SOURCE_DIR) + "/maps/office.yaml", ag::MapParams{});
    const int w = g.meta.width * 3 / 2;
    const int h = g.meta.height * 3 / 2;
    std::string pgm = "P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n";
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            pgm += static_cast<char>(g.grey[static_cast<size_t>(y * 2 / 3) * g.meta.width + x * 2 / 3]);
        }
    }
    fs::create_directories(workDir());
    std::ofstream(workDir() / "office_x1.5.pgm", std::ios::binary) << pgm;
    std::ofstream(workDir() / "office_x1.5.yaml")
        << "image: office_x1.5.pgm\nresolution: " << g.meta.resolutionM / 1.5
        << "\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    path = (workDir() / "office_x1.5.yaml").string();
    return path;
}

void BM_Sweep3x3(benchmark::State &state) {
    const int jobs = static_cast<int>(state.range(0));
    fs::create_directories(workDir());
    const std::string map = benchMap();
    std::string name = "j";
    name += std::to_string(jobs); // not "j" + std::string: GCC 12 warns falsely (-Wrestrict, bug 105329)
    const fs::path out = workDir() / name;
    std::ostringstream cmdText;
    cmdText << AG_CLI << " sweep '" << map
            << "' --param voronoi.clearance_m=0.1,0.15,0.2 --param areas.min_area_m2=0.3,0.5,1.0 --keep all -j " << jobs
            << " -o '" << out.string() << "' >/dev/null 2>'" << out.string() << ".log'";
    const std::string cmd = cmdText.str();
    double childCpuS = 0.0;
    for (auto _ : state) {
        state.PauseTiming();
        fs::remove_all(out);
        rusage before{};
        getrusage(RUSAGE_CHILDREN, &before);
        state.ResumeTiming();
        const int rc = std::system(cmd.c_str());
        state.PauseTiming();
        rusage after{};
        getrusage(RUSAGE_CHILDREN, &after);
        auto secs = [](const timeval &t) {
            return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) * 1e-6;
        };
        childCpuS += secs(after.ru_utime) + secs(after.ru_stime) - secs(before.ru_utime) - secs(before.ru_stime);
        state.ResumeTiming();
        if (rc != 0) {
            state.SkipWithError(("sweep failed, see " + out.string() + ".log").c_str());
            return;
        }
    }
    // CPU seconds of all job processes per sweep: equal for -j 1 and -j 2 when the jobs really run side by side.
    state.counters["cpu_s"] = childCpuS / static_cast<double>(state.iterations());
    state.counters["jobs_per_s"] =
        benchmark::Counter(9.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Sweep3x3)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

/// Control measured in the same run: 9 fixed CPU-only tasks, in 1 or 2 forked processes at a time. Its ratio
/// is the speed-up this machine can give two processes right now (2.0 when both cores are idle).
void BM_CpuControl(benchmark::State &state) {
    const int par = static_cast<int>(state.range(0));
    auto burn = [] {
        volatile std::uint64_t x = 0;
        for (std::uint64_t i = 0; i < 100000000ULL; ++i) {
            x = x + i * 2654435761ULL;
        }
    };
    for (auto _ : state) {
        for (int done = 0; done < 9;) {
            const int batch = std::min(par, 9 - done);
            std::vector<pid_t> kids;
            for (int k = 0; k < batch; ++k) {
                const pid_t pid = fork();
                if (pid == 0) {
                    burn();
                    _exit(0);
                }
                kids.push_back(pid);
            }
            for (const pid_t pid : kids) {
                int st = 0;
                waitpid(pid, &st, 0);
            }
            done += batch;
        }
    }
}
BENCHMARK(BM_CpuControl)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

/// Console output plus the wall time of every (non-aggregate) run, by job count.
class RecordingReporter : public benchmark::ConsoleReporter {
  public:
    void ReportRuns(const std::vector<Run> &runs) override {
        for (const Run &r : runs) {
            if (r.run_type == Run::RT_Iteration && !r.error_occurred) {
                times[r.benchmark_name()].push_back(r.GetAdjustedRealTime());
            }
        }
        ConsoleReporter::ReportRuns(runs);
    }
    std::map<std::string, std::vector<double>> times;
};

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

} // namespace

int main(int argc, char **argv) {
    benchmark::Initialize(&argc, argv);
    RecordingReporter rep;
    benchmark::RunSpecifiedBenchmarks(&rep);
    double t1 = 0.0;
    double t2 = 0.0;
    double c1 = 0.0;
    double c2 = 0.0;
    for (const auto &[name, v] : rep.times) {
        if (name.rfind("BM_CpuControl/1/", 0) == 0) {
            c1 = median(v);
        } else if (name.rfind("BM_CpuControl/2/", 0) == 0) {
            c2 = median(v);
        }
        if (name.rfind("BM_Sweep3x3/1/", 0) == 0) {
            t1 = median(v);
        } else if (name.rfind("BM_Sweep3x3/2/", 0) == 0) {
            t2 = median(v);
        }
    }
    std::cout << "map: " << benchMap() << "\n";
    double load[3] = {0, 0, 0};
    if (getloadavg(load, 3) == 3) {
        // The ratio needs two idle cores; on a shared machine the load average says how far from idle it was.
        std::printf("load average at the end: %.2f %.2f %.2f (2 cores)\n", load[0], load[1], load[2]);
    }
    if (t1 > 0 && t2 > 0) {
        std::printf("sweep 3x3: -j 1 %.2f s, -j 2 %.2f s, speed-up %.2fx (target >= 1.70x): %s\n", t1, t2, t1 / t2,
                    t1 / t2 >= 1.7 ? "met" : "NOT met");
    }
    if (c1 > 0 && c2 > 0) {
        std::printf("control (CPU-only processes): 1 at a time %.2f s, 2 at a time %.2f s, speed-up %.2fx "
                    "(what the machine allows now; 2.00x when idle)\n",
                    c1, c2, c1 / c2);
    }
    std::error_code ec;
    fs::remove_all(workDir(), ec);
    benchmark::Shutdown();
    return 0;
}
