#pragma once
// Helpers shared by the sub-commands: number formatting, the stderr log line, and `--set KEY=VALUE`.
#include "ag/errors.hpp"
#include "ag/params.hpp"
#include "ag/passage_graph.hpp"
#include "ag/render/layers.hpp"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace ag::cli {

/// `v` with a fixed number of decimals.
inline std::string fmt(double v, int decimals) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return buf;
}

/// One progress line on stderr, in one write (the planning stage logs from its own thread while outputs are
/// written).
inline void logLine(const std::string &msg) {
    std::cerr << ("areagraph: " + msg + '\n');
}

/// The process's start as `main` sees it, so a command's timings can hold the time before its own first line.
struct ProcessStart {
    std::chrono::steady_clock::time_point mainEntry = std::chrono::steady_clock::now(); ///< main's first line
    double beforeMainMs = 0.0; ///< from exec to main: loading the shared libraries, static initialisation [ms]
};

/// Measures ProcessStart; call it first thing in main. The time before main is the larger of the CPU time the
/// process has used so far (exact, but without waits for a CPU on a loaded machine) and the elapsed time since the
/// kernel's start time of the process (/proc/self/stat, in clock ticks, so less half a tick).
inline ProcessStart measureProcessStart() {
    ProcessStart s;
    timespec cpu{};
    if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &cpu) == 0) {
        s.beforeMainMs = static_cast<double>(cpu.tv_sec) * 1e3 + static_cast<double>(cpu.tv_nsec) * 1e-6;
    }
    std::ifstream in("/proc/self/stat");
    std::string stat;
    std::getline(in, stat);
    const size_t paren = stat.rfind(')'); // the command name may hold spaces; field 22 (starttime) counts from 3
    timespec boot{};
    const long tick = sysconf(_SC_CLK_TCK);
    if (paren != std::string::npos && tick > 0 && clock_gettime(CLOCK_BOOTTIME, &boot) == 0) {
        std::istringstream fields(stat.substr(paren + 1));
        std::string f;
        for (int i = 3; i < 22 && fields >> f; ++i) {
        }
        unsigned long long startTicks = 0;
        if (fields >> startTicks) {
            const double nowMs = static_cast<double>(boot.tv_sec) * 1e3 + static_cast<double>(boot.tv_nsec) * 1e-6;
            const double tickMs = 1e3 / static_cast<double>(tick);
            const double elapsedMs = nowMs - static_cast<double>(startTicks) * tickMs - tickMs / 2.0;
            if (elapsedMs > s.beforeMainMs && elapsedMs < 60e3) {
                s.beforeMainMs = elapsedMs;
            }
        }
    }
    return s;
}

/// Applies every `--set KEY=VALUE` in order; `example` is shown when an entry has no '='.
inline void applySets(Params &p, const std::vector<std::string> &sets, const std::string &example) {
    for (const std::string &kv : sets) {
        const auto eq = kv.find('=');
        if (eq == std::string::npos || eq == 0) {
            throw UsageError("--set '" + kv + "': expected KEY=VALUE, e.g. " + example);
        }
        setParam(p, kv.substr(0, eq), kv.substr(eq + 1));
    }
}

/// The passage-graph layer's data: the vertices that could be placed and every edge as a straight segment.
inline render::PlanOverlay passageGraphOverlay(const PassageGraph &pg) {
    render::PlanOverlay ov;
    for (const PassageNode &n : pg.nodes) {
        if (n.cell >= 0) {
            ov.passageVertices.push_back(n.p);
        }
    }
    for (const PassageEdge &e : pg.edges) {
        ov.passageEdges.push_back({pg.nodes[e.a].p, pg.nodes[e.b].p});
    }
    return ov;
}

} // namespace ag::cli
