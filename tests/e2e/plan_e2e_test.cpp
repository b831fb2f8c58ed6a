// End-to-end tests of planning (issue 4): the pipeline on real maps, then random start/goal pairs with all three
// planners (collision-free paths, the same connectivity as grid A*, length ratios), and the plan / bench-plan
// command line.
#include "ag/map_io.hpp"
#include "ag/passage_graph.hpp"
#include "ag/pipeline.hpp"
#include "ag/plan.hpp"
#include "ag/planning.hpp"
#include "ag/result_json.hpp"
#include "e2e/cli_runner.hpp"
#include "plan_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <gtest/gtest.h>
#include <limits>
#include <nlohmann/json.hpp>
#include <queue>
#include <random>
#include <string>
#include <tbb/task_arena.h>
#include <vector>

namespace {

using ag::PlannerKind;
using ag::Point2;
using ag::test::collisionFree;
namespace fs = std::filesystem;

struct Planning {
    ag::PipelineResult r;
    ag::PlanGrid grid;
    ag::PassageGraph astar;
    ag::PassageGraph voronoi;
};

Planning prepare(const std::string &path, double robotRadiusM = 0.0) {
    ag::Params p;
    const ag::OccupancyGrid g = ag::loadMap(path, p.map);
    ag::BuildContext ctx;
    Planning pl;
    pl.r = ag::runPipeline(g, p, ctx);
    const ag::AreaGraph &ag = pl.r.areaGraph;
    pl.grid = ag::buildPlanGrid(pl.r.clean.grid, ag.labels, static_cast<int32_t>(ag.areas.size()), robotRadiusM);
    pl.astar = ag::buildPassageGraph(PlannerKind::kAStar, pl.grid, ag, pl.r.voronoi.graph);
    pl.voronoi = ag::buildPassageGraph(PlannerKind::kVoronoi, pl.grid, ag, pl.r.voronoi.graph,
                                       p.plan.minClearanceM / pl.grid.meta.resolutionM);
    return pl;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

struct Ratios {
    std::vector<double> astar;
    std::vector<double> voronoi;
    int found = 0;
    int fallbacks = 0;
};

/// Random pairs over all traversable cells (so pairs in different free components occur too).
Ratios checkRandomPairs(const Planning &pl, int pairs, unsigned seed) {
    Ratios out;
    std::vector<int32_t> cells;
    for (int32_t i = 0; i < static_cast<int32_t>(pl.grid.traversable.size()); ++i) {
        if (pl.grid.traversable[i] != 0) {
            cells.push_back(i);
        }
    }
    if (cells.empty()) {
        ADD_FAILURE() << "no free cells";
        return out;
    }
    std::mt19937 rng(seed);
    const int w = pl.grid.meta.width;
    ag::PlanWorkspace ws;
    const ag::PlanParams params;
    for (int q = 0; q < pairs; ++q) {
        const int32_t a = cells[rng() % cells.size()];
        const int32_t b = cells[rng() % cells.size()];
        const Point2 s{a % w + 0.5, a / w + 0.5};
        const Point2 g{b % w + 0.5, b / w + 0.5};
        const ag::PlanResult grid = ag::planPath(PlannerKind::kGrid, pl.grid, nullptr, s, g, params, ws);
        out.found += grid.found ? 1 : 0;
        for (const PlannerKind k : {PlannerKind::kAStar, PlannerKind::kVoronoi}) {
            const ag::PassageGraph *pg = k == PlannerKind::kAStar ? &pl.astar : &pl.voronoi;
            const ag::PlanResult r = ag::planPath(k, pl.grid, pg, s, g, params, ws);
            EXPECT_EQ(r.found, grid.found) << pl.grid.meta.name << " " << ag::plannerName(k) << " pair " << q;
            out.fallbacks += r.fallback ? 1 : 0;
            if (!r.found || !grid.found) {
                continue;
            }
            std::string why;
            EXPECT_TRUE(collisionFree(pl.grid, r.path, why))
                << pl.grid.meta.name << " " << ag::plannerName(k) << " pair " << q << ": " << why;
            EXPECT_EQ(r.path.front(), s);
            EXPECT_EQ(r.path.back(), g);
            if (grid.lengthM > 0.0) {
                (k == PlannerKind::kAStar ? out.astar : out.voronoi).push_back(r.lengthM / grid.lengthM);
            }
        }
        if (grid.found) {
            std::string why;
            EXPECT_TRUE(collisionFree(pl.grid, grid.path, why)) << "grid pair " << q << ": " << why;
        }
    }
    return out;
}

void expectLengths(const Ratios &r, const std::string &name, double worstAllowed = 1.15) {
    ASSERT_FALSE(r.voronoi.empty());
    const double vMed = median(r.voronoi);
    const double vWorst = *std::max_element(r.voronoi.begin(), r.voronoi.end());
    const double aMed = median(r.astar);
    std::printf("[ plan ] %s: %d found, voronoi/grid median %.4f worst %.4f, astar/grid median %.4f, %d fallbacks\n",
                name.c_str(), r.found, vMed, vWorst, aMed, r.fallbacks);
    // Issue 4 targets: voronoi median within 5 % of grid, worst within 15 %; astar within 3 % (median).
    EXPECT_LE(vMed, 1.05) << name;
    EXPECT_LE(vWorst, worstAllowed) << name;
    EXPECT_LE(aMed, 1.03) << name;
}

TEST(PlanE2E, OfficeMapRandomPairs) {
    const Planning pl = prepare(ag::test::mapPath("office.yaml"));
    ASSERT_FALSE(pl.voronoi.nodes.empty());
    const Ratios r = checkRandomPairs(pl, 120, 11);
    EXPECT_GT(r.found, 100);
    expectLengths(r, "office");
}

TEST(PlanE2E, ClutteredMapRandomPairs) {
    const Planning pl = prepare(ag::test::mapPath("cluttered.yaml"));
    ASSERT_FALSE(pl.voronoi.nodes.empty());
    const Ratios r = checkRandomPairs(pl, 120, 12);
    EXPECT_GT(r.found, 60);
    expectLengths(r, "cluttered");
}

TEST(PlanE2E, VoronoiBuildOnAllThreadsEqualsTheOneOnOneThread) {
    // The bent edges' grid checks run on all cores at once (buildVoronoiEdges); each writes only its own edges and
    // kept field, so the graph must be the one a single thread builds, edge for edge and field for field. With
    // maxDetour 1 every edge that is not straight is checked (on the office map 27 of them are replaced).
    ag::Params p;
    p.plan.maxDetour = 1.0;
    const ag::OccupancyGrid g = ag::loadMap(ag::test::mapPath("office.yaml"), p.map);
    ag::BuildContext ctx;
    const ag::PipelineResult r = ag::runPipeline(g, p, ctx);
    const ag::AreaGraph &ag = r.areaGraph;
    const ag::PlanGrid grid =
        ag::buildPlanGrid(r.clean.grid, ag.labels, static_cast<int32_t>(ag.areas.size()), p.plan.robotRadiusM);
    const double clearPx = ag::straightClearancePx(p.plan, grid.meta.resolutionM);
    auto build = [&] {
        return ag::buildPassageGraph(PlannerKind::kVoronoi, grid, ag, r.voronoi.graph, clearPx, {}, p.plan);
    };
    ag::PassageGraph one;
    tbb::task_arena(1).execute([&] { one = build(); });
    const ag::PassageGraph all = build();
    EXPECT_GT(one.refinedEdges, 10) << "too few edges replaced to test the checks";
    EXPECT_EQ(all.refinedEdges, one.refinedEdges);
    EXPECT_TRUE(all.edges == one.edges);
    EXPECT_TRUE(all.fields == one.fields);
    EXPECT_EQ(all.missingPairs, one.missingPairs);
}

TEST(PlanE2E, PassageGraphNodeIdsAreTheAreaGraphsPassageIds) {
    // Issue 14: the passages planning needs (contacts where areas touch without a door line) come from the Area
    // Graph stage, so the planning stage's Passage Graphs have one node per areagraph.json passage, same id, same
    // areas, and no others. The cluttered map has contacts (clutter splits open space without door lines).
    ag::Params p;
    const ag::OccupancyGrid g = ag::loadMap(ag::test::mapPath("cluttered.yaml"), p.map);
    ag::BuildContext ctx;
    const ag::PipelineResult r = ag::runPipeline(g, p, ctx);
    const nlohmann::json doc = ag::areaGraphJson(r, nullptr);
    const nlohmann::json &passages = doc.at("passages");
    size_t contacts = 0;
    for (const nlohmann::json &jp : passages) {
        contacts += jp.at("kind") == "contact" ? 1 : 0;
    }
    ASSERT_GT(contacts, 0u) << "the test map has no contact passages; the test would be vacuous";
    EXPECT_EQ(doc.at("counts").at("contact_passages").get<size_t>(), contacts);
    const ag::Planning pl = ag::buildPlanning(r, p.plan, ctx, {.astar = true, .voronoi = true});
    for (const ag::PassageGraph *pg : {&pl.astar, &pl.voronoi}) {
        SCOPED_TRACE(ag::plannerName(pg->kind));
        ASSERT_EQ(pg->nodes.size(), passages.size());
        for (size_t i = 0; i < pg->nodes.size(); ++i) {
            const ag::PassageNode &n = pg->nodes[i];
            EXPECT_EQ(n.passage, static_cast<int32_t>(i));
            EXPECT_EQ(n.passage, passages[i].at("id").get<int32_t>());
            EXPECT_EQ(n.areaA, passages[i].at("areas")[0].get<int32_t>()) << i;
            EXPECT_EQ(n.areaB, passages[i].at("areas")[1].get<int32_t>()) << i;
        }
    }
}

/// Exact grid distances [px] from `source` (8-connected, no corner cutting, steps 1 / sqrt 2, as the planners'
/// grid) over the traversable cells labelled `area`; cells in `sinks` are reached but not searched from.
std::vector<double> areaDistances(const ag::PlanGrid &g, int32_t source, int32_t area,
                                  const std::vector<uint8_t> &sinks) {
    const int w = g.meta.width;
    const int h = g.meta.height;
    std::vector<double> d(g.traversable.size(), std::numeric_limits<double>::infinity());
    using Item = std::pair<double, int32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
    d[static_cast<size_t>(source)] = 0.0;
    open.push({0.0, source});
    auto ok = [&](int c, int r) { return c >= 0 && r >= 0 && c < w && r < h && g.traversable[r * w + c] != 0; };
    while (!open.empty()) {
        const auto [dv, v] = open.top();
        open.pop();
        if (dv > d[static_cast<size_t>(v)] || (v != source && g.labels[v] != area)) {
            continue;
        }
        const int r = v / w;
        const int c = v - r * w;
        for (int dr = -1; dr <= 1; ++dr) {
            for (int dc = -1; dc <= 1; ++dc) {
                if ((dr == 0 && dc == 0) || !ok(c + dc, r + dr) ||
                    (dr != 0 && dc != 0 && !(ok(c + dc, r) && ok(c, r + dr)))) {
                    continue;
                }
                const int32_t u = (r + dr) * w + c + dc;
                if (g.labels[u] != area && sinks[static_cast<size_t>(u)] == 0) {
                    continue;
                }
                const double du = dv + ((dr != 0 && dc != 0) ? std::sqrt(2.0) : 1.0);
                if (du < d[static_cast<size_t>(u)]) {
                    d[static_cast<size_t>(u)] = du;
                    open.push({du, u});
                }
            }
        }
    }
    return d;
}

TEST(PlanE2E, LengthGuaranteeOnRandomPairs) {
    // The one length policy (README method step 6, "Length guarantee"): a route crosses each passage at its node,
    // and every piece of it inside one area is at most plan.max_detour x the grid distance between its ends inside
    // that area. So over the whole path: `voronoi` is at most max_detour x D and `astar` at most D, where D is the
    // shortest path that stays inside the areas and crosses from one to the next only at passage nodes (doors and
    // contacts alike), or the grid distance inside the area for a same-area pair. Checked here against D computed
    // independently (a Dijkstra per node and area, then one over the nodes) on 300 random pairs per map.
    // AG_LENGTH_MAPS=PATH[:PATH...] checks other maps instead (e.g. ../shared/maps), reporting the same numbers.
    std::vector<std::string> maps = {ag::test::mapPath("office.yaml"), ag::test::mapPath("cluttered.yaml")};
    if (const char *env = std::getenv("AG_LENGTH_MAPS"); env != nullptr && *env != '\0') {
        maps.clear();
        std::string list = env;
        for (size_t at = 0; at <= list.size();) {
            const size_t end = std::min(list.find(':', at), list.size());
            maps.push_back(list.substr(at, end - at));
            at = end + 1;
        }
    }
    for (const std::string &mapPath : maps) {
        const char *mapName = mapPath.c_str();
        SCOPED_TRACE(mapName);
        const Planning pl = prepare(mapPath);
        const ag::PlanGrid &g = pl.grid;
        ag::PlanParams params;
        params.refineCells = 1 << 24; // no check may run out of cells here
        const double maxDetour = params.maxDetour;
        const ag::PassageGraph &pg = pl.voronoi;
        EXPECT_EQ(pg.missingPairs, 0) << "every pair of passages of an area is joined";
        const size_t n = pg.nodes.size();
        std::vector<uint8_t> sinks(g.traversable.size(), 0);
        for (const ag::PassageNode &node : pg.nodes) {
            if (node.cell >= 0) {
                sinks[static_cast<size_t>(node.cell)] = 1;
            }
        }
        // between[a][b]: grid distance inside a shared area between the node cells of a and b [px].
        std::vector<std::vector<double>> between(n, std::vector<double>(n, std::numeric_limits<double>::infinity()));
        for (size_t a = 0; a < n; ++a) {
            for (const int32_t area : {pg.nodes[a].areaA, pg.nodes[a].areaB}) {
                if (pg.nodes[a].cell < 0) {
                    continue;
                }
                const std::vector<double> d = areaDistances(g, pg.nodes[a].cell, area, sinks);
                for (size_t b = 0; b < n; ++b) {
                    const ag::PassageNode &nb = pg.nodes[b];
                    if (b != a && nb.cell >= 0 && (nb.areaA == area || nb.areaB == area)) {
                        between[a][b] = std::min(between[a][b], d[static_cast<size_t>(nb.cell)]);
                    }
                }
            }
        }
        std::vector<int32_t> cells;
        for (int32_t i = 0; i < static_cast<int32_t>(g.traversable.size()); ++i) {
            if (g.traversable[i] != 0 && g.labels[i] >= 0) {
                cells.push_back(i);
            }
        }
        std::mt19937 rng(31);
        ag::PlanWorkspace ws;
        const double res = g.meta.resolutionM;
        int checked = 0;
        double worstV = 0.0;
        double worstA = 0.0;
        double worstD = 0.0;
        for (int q = 0; q < 300; ++q) {
            const int32_t s = cells[rng() % cells.size()];
            const int32_t t = cells[rng() % cells.size()];
            const int32_t ls = g.labels[s];
            const int32_t lt = g.labels[t];
            const std::vector<double> fromS = areaDistances(g, s, ls, sinks);
            const std::vector<double> fromT = areaDistances(g, t, lt, sinks);
            double bound = ls == lt ? fromS[static_cast<size_t>(t)] : std::numeric_limits<double>::infinity();
            std::vector<double> dn(n, std::numeric_limits<double>::infinity());
            for (size_t a = 0; a < n; ++a) {
                const ag::PassageNode &na = pg.nodes[a];
                if (na.cell >= 0 && (na.areaA == ls || na.areaB == ls)) {
                    dn[a] = fromS[static_cast<size_t>(na.cell)];
                }
            }
            std::vector<uint8_t> settled(n, 0);
            for (size_t round = 0; round < n; ++round) {
                size_t best = n;
                for (size_t a = 0; a < n; ++a) {
                    if (settled[a] == 0 && std::isfinite(dn[a]) && (best == n || dn[a] < dn[best])) {
                        best = a;
                    }
                }
                if (best == n) {
                    break;
                }
                settled[best] = 1;
                for (size_t b = 0; b < n; ++b) {
                    dn[b] = std::min(dn[b], dn[best] + between[best][b]);
                }
            }
            for (size_t a = 0; a < n; ++a) {
                const ag::PassageNode &na = pg.nodes[a];
                if (na.cell >= 0 && (na.areaA == lt || na.areaB == lt)) {
                    bound = std::min(bound, dn[a] + fromT[static_cast<size_t>(na.cell)]);
                }
            }
            if (!std::isfinite(bound) || bound <= 0.0) {
                continue; // not joined inside the areas (another free component)
            }
            const Point2 sp{s % g.meta.width + 0.5, s / g.meta.width + 0.5};
            const Point2 tp{t % g.meta.width + 0.5, t / g.meta.width + 0.5};
            const ag::PlanResult v = ag::planPath(PlannerKind::kVoronoi, g, &pl.voronoi, sp, tp, params, ws);
            const ag::PlanResult a = ag::planPath(PlannerKind::kAStar, g, &pl.astar, sp, tp, params, ws);
            ASSERT_TRUE(v.found && a.found) << "pair " << q;
            // 2 px: a voronoi node may sit on its Topology point instead of the port cell's centre.
            EXPECT_LE(v.lengthM / res, maxDetour * bound + 2.0) << "voronoi pair " << q << " D " << bound;
            EXPECT_LE(a.lengthM / res, bound + 2.0) << "astar pair " << q << " D " << bound;
            worstV = std::max(worstV, v.lengthM / res / bound);
            worstA = std::max(worstA, a.lengthM / res / bound);
            const ag::PlanResult gr = ag::planPath(PlannerKind::kGrid, g, nullptr, sp, tp, params, ws);
            if (gr.found && gr.lengthM > 0.0) {
                worstD = std::max(worstD, bound * res / gr.lengthM);
            }
            ++checked;
        }
        std::printf("[ plan ] %s: %d pairs, %d missing pairs, worst voronoi / D %.4f, astar / D %.4f, D / grid A* "
                    "%.4f (D: through passage nodes)\n",
                    mapName, checked, pg.missingPairs, worstV, worstA, worstD);
        EXPECT_GT(checked, 200);
    }
}

TEST(PlanE2E, RobotRadiusKeepsPathsOnTheInflatedGrid) {
    const Planning pl = prepare(ag::test::mapPath("office.yaml"), 0.2);
    const Ratios r = checkRandomPairs(pl, 60, 13);
    EXPECT_GT(r.found, 30);
}

TEST(PlanE2E, SharedMapsRandomPairs) {
    const std::string dir = std::string(AG_SOURCE_DIR) + "/../shared/maps/bormann";
    if (!fs::is_directory(dir)) {
        GTEST_SKIP() << "shared maps not found at " << dir;
    }
    int maps = 0;
    // Two maps of the original authors too (../shared/maps/areagraph/input): intel_map's areas include some the
    // Topology Graph never reaches, lab_e has passages without a Topology point on one side. lab_b and lab_d have
    // short pairs round door frames, where a few px of a corner count.
    for (const char *name :
         {"lab_ipa.png", "lab_c_scan_furnitures.png", "Freiburg52_scan.png", "NLB.png", "lab_b_scan.png",
          "lab_d_scan.png", "../areagraph/input/intel_map.png", "../areagraph/input/lab_e.png"}) {
        const std::string path = dir + "/" + name;
        if (!fs::exists(path)) {
            continue;
        }
        ++maps;
        const Planning pl = prepare(path);
        const Ratios r = checkRandomPairs(pl, 60, 21);
        expectLengths(r, name);
        EXPECT_EQ(r.fallbacks, 0) << name << ": a Passage Graph planner fell back to grid A* on the whole map";
    }
    if (maps == 0) {
        GTEST_SKIP() << "none of the chosen shared maps is present in " << dir;
    }
}

// --- command line ---

/// A traversable cell in the largest and one in another free component of a map, as pixel (column, row).
bool twoComponents(const Planning &pl, Point2 &inBig, Point2 &inOther) {
    std::vector<int> size(static_cast<size_t>(pl.grid.components), 0);
    for (const int32_t c : pl.grid.component) {
        if (c >= 0) {
            ++size[static_cast<size_t>(c)];
        }
    }
    if (size.size() < 2) {
        return false;
    }
    const int big = static_cast<int>(std::max_element(size.begin(), size.end()) - size.begin());
    const int w = pl.grid.meta.width;
    bool haveBig = false;
    bool haveOther = false;
    for (int32_t i = 0; i < static_cast<int32_t>(pl.grid.component.size()); ++i) {
        const int c = pl.grid.component[i];
        if (c == big && !haveBig && pl.grid.labels[i] >= 0) {
            inBig = {static_cast<double>(i % w), static_cast<double>(i / w)};
            haveBig = true;
        } else if (c >= 0 && c != big && !haveOther) {
            inOther = {static_cast<double>(i % w), static_cast<double>(i / w)};
            haveOther = true;
        }
    }
    return haveBig && haveOther;
}

std::string xy(Point2 p) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3f,%.3f", p.x, p.y);
    return buf;
}

TEST(PlanCli, JsonInMetresAndPixelsWithFigures) {
    ag::test::TempDir tmp;
    const Planning pl = prepare(ag::test::mapPath("office.yaml"));
    // Two far-apart free cells with areas, picked from the planning grid; given in metres.
    const int w = pl.grid.meta.width;
    int32_t a = -1;
    int32_t b = -1;
    for (int32_t i = 0; i < static_cast<int32_t>(pl.grid.traversable.size()); ++i) {
        if (pl.grid.labels[i] >= 0 && pl.grid.clearancePx[i] > 8.0f) {
            if (a < 0 || (i % w) < (a % w)) {
                a = i;
            }
            if (b < 0 || (i % w) > (b % w)) {
                b = i;
            }
        }
    }
    ASSERT_GE(a, 0);
    const Point2 sPx{a % w + 0.5, a / w + 0.5};
    const Point2 gPx{b % w + 0.5, b / w + 0.5};
    const Point2 sM = pl.grid.meta.toWorld(sPx);
    const Point2 gM = pl.grid.meta.toWorld(gPx);
    const auto r = ag::test::runCli(
        {"plan", ag::test::mapPath("office.yaml"), "--from", xy(sM), "--to", xy(gM), "--json", "-o", tmp / "out"});
    ASSERT_EQ(r.code, 0) << ag::test::describe(r);
    const nlohmann::json doc = nlohmann::json::parse(r.out);
    ASSERT_TRUE(doc.contains("planners"));
    ASSERT_EQ(doc["planners"].size(), 3u);
    std::vector<std::string> names;
    for (const auto &p : doc["planners"]) {
        names.push_back(p["name"]);
        EXPECT_TRUE(p["found"].get<bool>());
        EXPECT_GT(p["length_m"].get<double>(), ag::dist(sM, gM) - 1e-6);
        EXPECT_GE(p["time_ms"].get<double>(), 0.0);
        EXPECT_GE(p["areas"].size(), 2u);
        const auto &path = p["path"];
        ASSERT_GE(path.size(), 2u);
        EXPECT_NEAR(path.front()[0].get<double>(), sM.x, 1e-3);
        EXPECT_NEAR(path.front()[1].get<double>(), sM.y, 1e-3);
        EXPECT_NEAR(path.back()[0].get<double>(), gM.x, 1e-3);
        EXPECT_NEAR(path.back()[1].get<double>(), gM.y, 1e-3);
    }
    EXPECT_EQ(names, (std::vector<std::string>{"grid", "astar", "voronoi"}));
    ag::test::PngHeader h;
    EXPECT_TRUE(ag::test::readPngHeader(ag::test::readAll(tmp / "out/plan.png"), h));
    EXPECT_TRUE(ag::test::readPngHeader(ag::test::readAll(tmp / "out/layers/paths.png"), h));
    EXPECT_TRUE(fs::exists(tmp / "out/plan.json"));

    // The same query in pixels (column, row): the path comes back in pixels.
    const auto rp = ag::test::runCli({"plan", ag::test::mapPath("office.yaml"), "--units", "px", "--from",
                                      xy({sPx.x - 0.5, sPx.y - 0.5}), "--to", xy({gPx.x - 0.5, gPx.y - 0.5}),
                                      "--planner", "voronoi", "--json", "-o", tmp / "out2"});
    ASSERT_EQ(rp.code, 0) << ag::test::describe(rp);
    const nlohmann::json dp = nlohmann::json::parse(rp.out);
    ASSERT_EQ(dp["planners"].size(), 1u);
    EXPECT_EQ(dp["planners"][0]["name"], "voronoi");
    EXPECT_NEAR(dp["planners"][0]["path"][0][0].get<double>(), sPx.x - 0.5, 1e-6);
    EXPECT_NEAR(dp["planners"][0]["path"][0][1].get<double>(), sPx.y - 0.5, 1e-6);

    // Text output: one line per planner.
    const auto rt = ag::test::runCli(
        {"plan", ag::test::mapPath("office.yaml"), "--from", xy(sM), "--to", xy(gM), "-o", tmp / "out3"});
    ASSERT_EQ(rt.code, 0) << ag::test::describe(rt);
    for (const char *n : {"grid", "astar", "voronoi"}) {
        EXPECT_NE(rt.out.find(std::string("\n") + n + " "), std::string::npos) << rt.out;
    }
}

TEST(PlanCli, BadQueriesAndUnreachableGoalHaveTheirExitCodes) {
    ag::test::TempDir tmp;
    const std::string map = ag::test::mapPath("cluttered.yaml");
    const Planning pl = prepare(map);
    Point2 big;
    Point2 other;
    ASSERT_TRUE(twoComponents(pl, big, other)) << "cluttered.yaml should have closed-off free pockets";
    // obstacle: cell (0, 0) is the border wall
    auto r = ag::test::runCli({"plan", map, "--units", "px", "--from", "0,0", "--to", xy(big), "-o", tmp / "o"});
    EXPECT_EQ(r.code, 6) << ag::test::describe(r);
    ASSERT_EQ(r.errLines().size(), 1u) << r.err; // one error line, nothing else on stderr... except logs?
    EXPECT_NE(r.err.find("start"), std::string::npos);
    // outside the map, in metres
    r = ag::test::runCli({"plan", map, "--from", "-1000,0", "--to", "0,0", "-o", tmp / "o"});
    EXPECT_EQ(r.code, 6) << ag::test::describe(r);
    EXPECT_NE(r.err.find("outside the map"), std::string::npos) << r.err;
    // bad syntax
    r = ag::test::runCli({"plan", map, "--from", "1;2", "--to", "0,0", "-o", tmp / "o"});
    EXPECT_EQ(r.code, 2) << ag::test::describe(r);
    r = ag::test::runCli({"plan", map, "--from", "1,2", "--to", "0,0", "--planner", "rrt", "-o", tmp / "o"});
    EXPECT_EQ(r.code, 2) << ag::test::describe(r);
    r = ag::test::runCli({"plan", map, "--from", "1,2", "--to", "0,0", "--robot-radius", "-1", "-o", tmp / "o"});
    EXPECT_EQ(r.code, 2) << ag::test::describe(r);
    r = ag::test::runCli({"plan", map, "--from", "1,2", "--to", "0,0", "--units", "ft", "-o", tmp / "o"});
    EXPECT_EQ(r.code, 2) << ag::test::describe(r);
    // unreachable: results are printed, then exit 5
    r = ag::test::runCli(
        {"plan", map, "--units", "px", "--from", xy(big), "--to", xy(other), "--json", "-o", tmp / "o"});
    EXPECT_EQ(r.code, 5) << ag::test::describe(r);
    const nlohmann::json doc = nlohmann::json::parse(r.out);
    ASSERT_EQ(doc["planners"].size(), 3u);
    for (const auto &p : doc["planners"]) {
        EXPECT_FALSE(p["found"].get<bool>());
        EXPECT_TRUE(p["path"].empty());
    }
}

TEST(PlanCli, BenchPlanWritesTableCsvAndJson) {
    ag::test::TempDir tmp;
    const auto r = ag::test::runCli(
        {"bench-plan", ag::test::mapPath("office.yaml"), "--pairs", "25", "--seed", "3", "-o", tmp / "b"});
    ASSERT_EQ(r.code, 0) << ag::test::describe(r);
    EXPECT_NE(r.out.find("voronoi"), std::string::npos);
    const nlohmann::json doc = nlohmann::json::parse(ag::test::readAll(tmp / "b/bench_plan.json"));
    EXPECT_EQ(doc["rows"].size(), 25u);
    for (const char *n : {"grid", "astar", "voronoi"}) {
        const auto &s = doc["summary"][n];
        EXPECT_EQ(s["queries"].get<int>(), 25) << n;
        EXPECT_EQ(s["same_found_as_grid"].get<int>(), 25) << n;
        EXPECT_TRUE(s["median_time_ms"].is_number());
    }
    EXPECT_GT(doc["build_ms"]["voronoi"].get<double>(), 0.0);
    const std::string csv = ag::test::readAll(tmp / "b/bench_plan.csv");
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 26);
    EXPECT_EQ(csv.rfind("pair,start_x_m", 0), 0u);
    // Same seed, same pairs.
    const auto r2 = ag::test::runCli(
        {"bench-plan", ag::test::mapPath("office.yaml"), "--pairs", "25", "--seed", "3", "-o", tmp / "b2"});
    ASSERT_EQ(r2.code, 0);
    const nlohmann::json doc2 = nlohmann::json::parse(ag::test::readAll(tmp / "b2/bench_plan.json"));
    EXPECT_EQ(doc2["rows"][7]["start_m"], doc["rows"][7]["start_m"]);
    EXPECT_EQ(doc2["rows"][7]["grid"]["length_m"], doc["rows"][7]["grid"]["length_m"]);
}

} // namespace
