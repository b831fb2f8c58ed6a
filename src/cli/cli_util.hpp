#pragma once
// Helpers shared by the sub-commands: number formatting, the stderr log line, and `--set KEY=VALUE`.
#include "ag/errors.hpp"
#include "ag/params.hpp"
#include "ag/passage_graph.hpp"
#include "ag/render/layers.hpp"

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

namespace ag::cli {

/// `v` with a fixed number of decimals.
inline std::string fmt(double v, int decimals) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return buf;
}

/// One progress line on stderr.
inline void logLine(const std::string &msg) {
    std::cerr << "areagraph: " << msg << '\n';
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
