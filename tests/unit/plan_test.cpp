// Unit tests of the planners (issue 4) on tiny hand-built grids and Area Graphs (no pipeline involved).
#include "ag/errors.hpp"
#include "ag/passage_graph.hpp"
#include "ag/plan.hpp"
#include "ag/plan_bench.hpp"
#include "ag/plan_json.hpp"
#include "ag/planning.hpp"
#include "plan/plan_internal.hpp"
#include "plan/plan_parts.hpp"
#include "plan_check.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <gtest/gtest.h>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace {

using ag::Cell;
using ag::PlannerKind;
using ag::Point2;
using ag::test::collisionFree;

/// Map built from ASCII rows: '#' obstacle, '?' unknown, digits = free cell of that area, '.' = free, no area.
struct TinyMap {
    ag::OccupancyGrid grid;
    std::vector<int32_t> labels;
    int32_t areaCount = 0;
};

TinyMap fromAscii(const std::vector<std::string> &rows) {
    TinyMap m;
    m.grid.meta.name = "tiny";
    m.grid.meta.width = static_cast<int>(rows[0].size());
    m.grid.meta.height = static_cast<int>(rows.size());
    m.grid.meta.resolutionM = 0.05;
    for (const std::string &row : rows) {
        for (const char ch : row) {
            m.grid.cells.push_back(ch == '#' ? Cell::kOccupied : (ch == '?' ? Cell::kUnknown : Cell::kFree));
            const int32_t lab = (ch >= '0' && ch <= '9') ? ch - '0' : -1;
            m.labels.push_back(lab);
            m.areaCount = std::max(m.areaCount, lab + 1);
        }
    }
    return m;
}

std::vector<Point2> line(Point2 a, Point2 b) {
    std::vector<Point2> out;
    const int n = std::max(1, static_cast<int>(std::ceil(ag::dist(a, b))));
    for (int i = 0; i <= n; ++i) {
        const double f = static_cast<double>(i) / n;
        out.push_back({a.x + f * (b.x - a.x), a.y + f * (b.y - a.y)});
    }
    return out;
}

void addEdge(ag::TopologyGraph &t, int32_t a, int32_t b) {
    ag::TopoEdge e;
    e.a = a;
    e.b = b;
    e.polyline = line(t.vertices[a].p, t.vertices[b].p);
    e.clearancePx.assign(e.polyline.size(), 3.0);
    e.faces.assign(e.polyline.size(), -1);
    e.lengthPx = ag::dist(t.vertices[a].p, t.vertices[b].p);
    t.edges.push_back(e);
}

/// Three rooms side by side (areas 0, 1, 2) joined by two doors; a free pocket without area in the top-left
/// corner; a closed box inside room 2 (its inside labelled 2 but cut off); a dead-end branch in room 1.
struct ThreeRooms {
    TinyMap map;
    ag::AreaGraph areas;
    ag::TopologyGraph topo;
};

/// A passage (door) from a to b between two areas; its centre is the middle of the line.
ag::Passage door(int32_t id, Point2 a, Point2 b, int32_t areaA, int32_t areaB) {
    ag::Passage p;
    p.id = id;
    p.line = {a, b};
    p.areaA = areaA;
    p.areaB = areaB;
    p.center = {0.5 * (a.x + b.x), 0.5 * (a.y + b.y)};
    return p;
}

/// ASCII rows (see fromAscii) of a width x height map walled all round; inside it, cell (c, r) is inside(c, r).
template <class Inside> std::vector<std::string> walledRows(int width, int height, Inside &&inside) {
    std::vector<std::string> rows(static_cast<size_t>(height), std::string(static_cast<size_t>(width), '#'));
    for (int r = 1; r + 1 < height; ++r) {
        for (int c = 1; c + 1 < width; ++c) {
            rows[static_cast<size_t>(r)][static_cast<size_t>(c)] = inside(c, r);
        }
    }
    return rows;
}

/// A scene from ASCII rows (see fromAscii), its passages, and Topology vertices joined by the given edges.
ThreeRooms scene(const std::vector<std::string> &rows, std::vector<ag::Passage> passages,
                 const std::vector<Point2> &vertices, const std::vector<std::pair<int32_t, int32_t>> &edges) {
    ThreeRooms t;
    t.map = fromAscii(rows);
    t.areas.meta = t.map.grid.meta;
    t.areas.labels = t.map.labels;
    for (int32_t i = 0; i < t.map.areaCount; ++i) {
        ag::Area a;
        a.id = i;
        t.areas.areas.push_back(a);
    }
    t.areas.passages = std::move(passages);
    t.topo.meta = t.map.grid.meta;
    for (const Point2 p : vertices) {
        t.topo.vertices.push_back({p, 3.0});
    }
    for (const auto &[a, b] : edges) {
        addEdge(t.topo, a, b);
    }
    ag::addContactPassages(t.areas, ag::AreaParams{}); // as buildAreaGraph does
    return t;
}

ThreeRooms threeRooms() {
    std::vector<std::string> rows = walledRows(
        60, 24, [](int c, int) { return (c == 20 || c == 40) ? '#' : (c < 20 ? '0' : (c < 40 ? '1' : '2')); });
    for (int r = 10; r <= 13; ++r) {
        rows[r][20] = '0';
    }
    for (int r = 4; r <= 7; ++r) {
        rows[r][40] = '1';
    }
    for (int r = 1; r <= 3; ++r) {
        for (int c = 1; c <= 5; ++c) {
            rows[r][c] = '.';
        }
    }
    for (int r = 14; r <= 20; ++r) {
        for (int c = 48; c <= 56; ++c) {
            rows[r][c] = (r == 14 || r == 20 || c == 48 || c == 56) ? '#' : '2';
        }
    }
    return scene(rows, {door(0, {20.5, 9.5}, {20.5, 14.5}, 0, 1), door(1, {40.5, 3.5}, {40.5, 8.5}, 1, 2)},
                 {{10.5, 12.0}, {20.5, 12.0}, {30.5, 9.0}, {40.5, 6.0}, {50.5, 6.0}, {30.5, 20.0}, {50.5, 11.0}},
                 {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {2, 5}, {4, 6}});
}

/// threeRooms with the Topology Graph of room 1 (its edges 1-2, 2-3 and 2-5) left out, as when the Voronoi edges
/// there were pruned.
ThreeRooms threeRoomsWithoutRoom1Graph() {
    ThreeRooms t = threeRooms();
    t.topo.edges.clear();
    addEdge(t.topo, 0, 1);
    addEdge(t.topo, 3, 4);
    addEdge(t.topo, 4, 6);
    return t;
}

struct Planners {
    ag::PlanGrid grid;
    ag::PassageGraph astar;
    ag::PassageGraph voronoi;
};

Planners makePlanners(const ThreeRooms &t, double robotRadiusM = 0.0) {
    Planners p;
    p.grid = ag::buildPlanGrid(t.map.grid, t.map.labels, t.map.areaCount, robotRadiusM);
    p.astar = ag::buildPassageGraph(PlannerKind::kAStar, p.grid, t.areas, t.topo);
    p.voronoi = ag::buildPassageGraph(PlannerKind::kVoronoi, p.grid, t.areas, t.topo, 3.0);
    return p;
}

ag::PlanResult plan(const Planners &p, PlannerKind k, Point2 s, Point2 g, ag::PlanWorkspace &ws,
                    ag::PlanParams params = {}) {
    const ag::PassageGraph *pg =
        k == PlannerKind::kAStar ? &p.astar : (k == PlannerKind::kVoronoi ? &p.voronoi : nullptr);
    return ag::planPath(k, p.grid, pg, s, g, params, ws);
}

/// Plans s -> g with planner k and checks that it is found, without a fall-back, collision-free and passing
/// through `areas` (unless empty). @return the plan, for further checks.
ag::PlanResult expectFound(const Planners &p, PlannerKind k, Point2 s, Point2 g, ag::PlanWorkspace &ws,
                           const std::vector<int32_t> &areas = {}) {
    const ag::PlanResult r = plan(p, k, s, g, ws);
    const std::string what = std::string(ag::plannerName(k)) + " from " + std::to_string(s.x) + "," +
                             std::to_string(s.y) + " to " + std::to_string(g.x) + "," + std::to_string(g.y);
    EXPECT_TRUE(r.found) << what;
    if (!r.found) {
        return r;
    }
    EXPECT_FALSE(r.fallback) << what << ": " << r.note;
    if (!areas.empty()) {
        EXPECT_EQ(r.areas, areas) << what;
    }
    std::string why;
    EXPECT_TRUE(collisionFree(p.grid, r.path, why)) << what << ": " << why;
    return r;
}

/// expectFound for both Passage Graph planners.
void expectFoundByGraphPlanners(const Planners &p, Point2 s, Point2 g, const std::vector<int32_t> &areas) {
    ag::PlanWorkspace ws;
    for (const PlannerKind k : {PlannerKind::kAStar, PlannerKind::kVoronoi}) {
        expectFound(p, k, s, g, ws, areas);
    }
}

/// expectFound, and at most `maxRatio` times as long as grid A*'s path.
ag::PlanResult expectNearGrid(const Planners &p, PlannerKind k, Point2 s, Point2 g, double maxRatio,
                              ag::PlanWorkspace &ws) {
    const ag::PlanResult grid = plan(p, PlannerKind::kGrid, s, g, ws);
    EXPECT_TRUE(grid.found);
    const ag::PlanResult r = expectFound(p, k, s, g, ws);
    if (grid.found && r.found) {
        EXPECT_LT(r.lengthM, maxRatio * grid.lengthM) << ag::plannerName(k) << " vs grid " << grid.lengthM;
    }
    return r;
}

TEST(PlanGrid, ClearanceMatchesBruteForce) {
    std::mt19937 rng(7);
    std::vector<std::string> rows(17, std::string(23, '.'));
    for (auto &row : rows) {
        for (char &ch : row) {
            ch = (rng() % 9 == 0) ? '#' : '.';
        }
    }
    const TinyMap m = fromAscii(rows);
    const ag::PlanGrid g = ag::buildPlanGrid(m.grid, m.labels, 0, 0.0);
    for (int r = 0; r < 17; ++r) {
        for (int c = 0; c < 23; ++c) {
            double best = 1e30;
            for (int rr = 0; rr < 17; ++rr) {
                for (int cc = 0; cc < 23; ++cc) {
                    if (rows[rr][cc] == '#') {
                        best = std::min(best, std::hypot(rr - r, cc - c));
                    }
                }
            }
            ASSERT_NEAR(g.clearancePx[g.index(c, r)], best, 1e-3) << c << "," << r;
        }
    }
}

TEST(PlanGrid, RobotRadiusInflatesObstaclesAndComponentsFollowIt) {
    // A 3-cell-wide gap between two halves: passable without radius, closed with a 0.1 m (2 px) radius.
    std::vector<std::string> rows = {
        "###########", "#....#....#", "#....#....#", "#.........#", "#.........#",
        "#.........#", "#....#....#", "#....#....#", "###########",
    };
    const TinyMap m = fromAscii(rows);
    const ag::PlanGrid g0 = ag::buildPlanGrid(m.grid, m.labels, 0, 0.0);
    EXPECT_EQ(g0.components, 1);
    EXPECT_TRUE(g0.free(5, 4));
    const ag::PlanGrid g2 = ag::buildPlanGrid(m.grid, m.labels, 0, 0.1);
    EXPECT_FALSE(g2.free(5, 4));
    EXPECT_FALSE(g2.free(1, 1));
    EXPECT_TRUE(g2.free(3, 4));
    EXPECT_TRUE(g2.free(7, 4));
    EXPECT_NE(g2.component[g2.index(3, 4)], g2.component[g2.index(7, 4)]);
}

TEST(GridAStar, OctileLengthOnOpenGridAndNoCornerCutting) {
    std::vector<std::string> rows(12, std::string(15, '.'));
    const TinyMap open = fromAscii(rows);
    const ag::PlanGrid g = ag::buildPlanGrid(open.grid, open.labels, 0, 0.0);
    ag::PlanWorkspace ws;
    const auto path = ag::gridAStar(g, g.index(1, 1), g.index(11, 5), ws);
    ASSERT_FALSE(path.empty());
    EXPECT_NEAR(ag::polylineLengthPx(path), 6.0 + 4.0 * std::sqrt(2.0), 1e-6);
    // Two obstacles touching at a corner: the diagonal between them is closed.
    std::vector<std::string> corner = {"...", ".#.", "#..", "..."};
    corner = {"....", ".#..", "#...", "...."};
    const TinyMap cm = fromAscii({"##.", "#..", "..."});
    const ag::PlanGrid cg = ag::buildPlanGrid(cm.grid, cm.labels, 0, 0.0);
    const TinyMap diag = fromAscii({".#", "#."});
    const ag::PlanGrid dg = ag::buildPlanGrid(diag.grid, diag.labels, 0, 0.0);
    EXPECT_TRUE(ag::gridAStar(dg, dg.index(0, 0), dg.index(1, 1), ws).empty());
    EXPECT_FALSE(ag::segmentTraversable(dg, {0.5, 0.5}, {1.5, 1.5}));
    EXPECT_TRUE(ag::segmentTraversable(cg, {2.5, 0.5}, {0.5, 2.5}) == false);
    EXPECT_TRUE(ag::segmentTraversable(cg, {2.5, 1.5}, {1.5, 2.5}));
}

TEST(PassageGraph, BuildsNodesAndEdgesForBothVariants) {
    const ThreeRooms t = threeRooms();
    const Planners p = makePlanners(t);
    for (const ag::PassageGraph *pg : {&p.astar, &p.voronoi}) {
        ASSERT_EQ(pg->nodes.size(), 2u);
        EXPECT_GE(pg->nodes[0].cell, 0);
        EXPECT_GE(pg->nodes[1].cell, 0);
        // Area 1 holds both passages: exactly one edge, through area 1, about as long as the straight line.
        ASSERT_EQ(pg->edges.size(), 1u) << ag::plannerName(pg->kind);
        EXPECT_EQ(pg->edges[0].area, 1);
        EXPECT_EQ(pg->missingPairs, 0);
        const double straight = ag::dist(pg->nodes[0].p, pg->nodes[1].p) * 0.05;
        EXPECT_GE(pg->edges[0].lengthM, straight - 1e-6);
        EXPECT_LT(pg->edges[0].lengthM, straight * 1.3);
        std::string why;
        EXPECT_TRUE(collisionFree(p.grid, ag::edgePoints(*pg, pg->edges[0]), why)) << why;
    }
    // Nodes sit at the passage centres; voronoi nodes are joined to the Topology Graph on both sides.
    EXPECT_LE(ag::dist(p.voronoi.nodes[0].p, {20.5, 12.0}), 1.0);
    EXPECT_LE(ag::dist(p.astar.nodes[1].p, {40.5, 6.0}), 1.0);
    for (const ag::PassageNode &n : p.voronoi.nodes) {
        EXPECT_GE(n.port[0], 0);
        EXPECT_GE(n.port[1], 0);
    }
}

TEST(PassageGraph, TuningParametersReachTheBuild) {
    // The build's tuning constants are PlanParams fields (issue 14): changing one changes the graph.
    const ThreeRooms t = threeRooms();
    const ag::PlanGrid grid = ag::buildPlanGrid(t.map.grid, t.map.labels, t.map.areaCount, 0.0);
    auto zoneCells = [](const ag::PassageGraph &g) {
        return std::count_if(g.zone.begin(), g.zone.end(), [](int32_t z) { return z >= 0; });
    };
    ag::PlanParams params;
    const ag::PassageGraph astar = ag::buildPassageGraph(PlannerKind::kAStar, grid, t.areas, t.topo, -1.0, {}, params);
    params.portZoneSteps = 1;
    const ag::PassageGraph narrow = ag::buildPassageGraph(PlannerKind::kAStar, grid, t.areas, t.topo, -1.0, {}, params);
    EXPECT_LT(zoneCells(narrow), zoneCells(astar));
    params = {};
    const ag::PassageGraph voronoi =
        ag::buildPassageGraph(PlannerKind::kVoronoi, grid, t.areas, t.topo, 3.0, {}, params);
    params.topoMaxChordM = 0.1;
    const ag::PassageGraph dense = ag::buildPassageGraph(PlannerKind::kVoronoi, grid, t.areas, t.topo, 3.0, {}, params);
    EXPECT_GT(dense.topo.points.size(), voronoi.topo.points.size());
}

TEST(PassageGraph, ContactsFarFromAWidePassagesNodeGetPassagesWithContactNodePx) {
    // Two areas open to each other along their whole 22-cell border, whose one passage line spans all of it: with
    // no node limit the door covers the whole border; with contact_node_px its ends are contact passages of their
    // own, in the Area Graph, and the Passage Graph has one node per passage of either kind (node id = passage id).
    const std::vector<std::string> rows = walledRows(60, 24, [](int c, int) { return c < 30 ? '0' : '1'; });
    ThreeRooms t = scene(rows, {door(0, {30.0, 1.0}, {30.0, 23.0}, 0, 1)}, {{10.5, 12.0}, {30.0, 12.0}, {50.5, 12.0}},
                         {{0, 1}, {1, 2}});
    const ag::PlanGrid grid = ag::buildPlanGrid(t.map.grid, t.map.labels, t.map.areaCount, 0.0);
    const ag::PlanParams params;
    ASSERT_EQ(t.areas.passages.size(), 1u);
    const ag::PassageGraph whole = ag::buildPassageGraph(PlannerKind::kAStar, grid, t.areas, t.topo, -1.0, {}, params);
    EXPECT_EQ(whole.nodes.size(), 1u);
    t.areas.passages.resize(1);
    ag::AreaParams ap;
    ap.contactNodePx = 5.0;
    ag::addContactPassages(t.areas, ap);
    ASSERT_GE(t.areas.passages.size(), 3u); // the door and at least one contact passage at each end of it
    const ag::PassageGraph ends = ag::buildPassageGraph(PlannerKind::kAStar, grid, t.areas, t.topo, -1.0, {}, params);
    ASSERT_EQ(ends.nodes.size(), t.areas.passages.size());
    for (size_t i = 0; i < ends.nodes.size(); ++i) {
        const ag::Passage &p = t.areas.passages[i];
        EXPECT_EQ(p.id, static_cast<int32_t>(i));
        EXPECT_EQ(ends.nodes[i].passage, p.id);
        EXPECT_EQ(p.kind, i == 0 ? ag::PassageKind::kDoor : ag::PassageKind::kContact);
        if (i > 0) {
            EXPECT_GT(std::abs(ends.nodes[i].p.y - 12.0), 5.0) << i;
            // A contact's line is its piece of the border (x = 30), at least one cell long, its width its length.
            EXPECT_DOUBLE_EQ(p.line.a.x, 30.0);
            EXPECT_DOUBLE_EQ(p.line.b.x, 30.0);
            EXPECT_GE(p.widthM, t.areas.meta.resolutionM);
            EXPECT_NEAR(p.widthM, ag::dist(p.line.a, p.line.b) * t.areas.meta.resolutionM, 1e-12);
        }
    }
}

TEST(AreaGraph, ContactPassagesCoverABorderWithoutADoorLine) {
    // Two areas touching along a 22-cell border with no door line: one stretch, split into pieces of at most
    // contact_span_px (here 8 px, so 3 pieces), each a contact passage listed by both areas.
    const std::vector<std::string> rows = walledRows(60, 24, [](int c, int) { return c < 30 ? '0' : '1'; });
    ThreeRooms t = scene(rows, {}, {}, {});
    t.areas.passages.clear();
    for (ag::Area &a : t.areas.areas) {
        a.passages.clear();
        a.neighbours.clear();
    }
    ag::AreaParams ap;
    ap.contactSpanPx = 8.0;
    ag::addContactPassages(t.areas, ap);
    ASSERT_EQ(t.areas.passages.size(), 3u);
    for (const ag::Passage &p : t.areas.passages) {
        EXPECT_EQ(p.kind, ag::PassageKind::kContact);
        EXPECT_LE(ag::dist(p.line.a, p.line.b), 8.0 + 1e-9);
    }
    EXPECT_EQ(t.areas.areas[0].passages, (std::vector<int32_t>{0, 1, 2}));
    EXPECT_EQ(t.areas.areas[1].neighbours, (std::vector<int32_t>{0}));
    EXPECT_STREQ(ag::passageKindName(ag::PassageKind::kContact), "contact");
    EXPECT_STREQ(ag::passageKindName(ag::PassageKind::kDoor), "door");
}

TEST(Plan, AllPlannersCrossThreeRoomsCollisionFree) {
    const ThreeRooms t = threeRooms();
    const Planners p = makePlanners(t);
    ag::PlanWorkspace ws;
    const Point2 s{8.5, 18.5};
    const Point2 g{45.5, 3.5};
    const ag::PlanResult grid = plan(p, PlannerKind::kGrid, s, g, ws);
    ASSERT_TRUE(grid.found);
    for (const PlannerKind k : {PlannerKind::kGrid, PlannerKind::kAStar, PlannerKind::kVoronoi}) {
        const ag::PlanResult r = plan(p, k, s, g, ws);
        ASSERT_TRUE(r.found) << ag::plannerName(k);
        EXPECT_FALSE(r.fallback) << r.note;
        EXPECT_EQ(r.path.front(), (Point2{8.5, 18.5}));
        EXPECT_EQ(r.path.back(), (Point2{45.5, 3.5}));
        EXPECT_EQ(r.areas, (std::vector<int32_t>{0, 1, 2})) << ag::plannerName(k);
        std::string why;
        EXPECT_TRUE(collisionFree(p.grid, r.path, why)) << ag::plannerName(k) << ": " << why;
        EXPECT_NEAR(r.lengthM, ag::polylineLengthPx(r.path) * 0.05, 1e-9);
        EXPECT_GE(r.timeMs, 0.0);
    }
    const ag::PlanResult astar = plan(p, PlannerKind::kAStar, s, g, ws);
    const ag::PlanResult vor = plan(p, PlannerKind::kVoronoi, s, g, ws);
    EXPECT_LE(astar.lengthM, grid.lengthM * 1.03);
    EXPECT_LE(vor.lengthM, grid.lengthM * 1.05);
    // The ends are 2 m apart, a short pair (plan.short_query_m): without the short-pair grid A*, the Passage Graph's
    // route, with and without shortening.
    ag::PlanParams graphOnly;
    graphOnly.shortQueryCells = 0;
    const ag::PlanResult vorGraph = plan(p, PlannerKind::kVoronoi, s, g, ws, graphOnly);
    ASSERT_TRUE(vorGraph.found);
    EXPECT_LE(vorGraph.lengthM, grid.lengthM * 1.05);
    ag::PlanParams raw = graphOnly;
    raw.shorten = false;
    Planners unshortened = makePlanners(t);
    unshortened.voronoi = ag::buildPassageGraph(PlannerKind::kVoronoi, unshortened.grid, t.areas, t.topo, -1.0);
    const ag::PlanResult vorRaw = plan(unshortened, PlannerKind::kVoronoi, s, g, ws, raw);
    ASSERT_TRUE(vorRaw.found);
    EXPECT_GT(vorRaw.lengthM, vorGraph.lengthM * 1.05) << "shortening should matter on this map";
}

TEST(Plan, SameAreaQueryStaysInsideTheArea) {
    const ThreeRooms t = threeRooms();
    expectFoundByGraphPlanners(makePlanners(t), {22.5, 2.5}, {38.5, 21.5}, {1});
}

TEST(Plan, StartOutsideEveryAreaIsJoinedToTheNearestArea) {
    const ThreeRooms t = threeRooms();
    expectFoundByGraphPlanners(makePlanners(t), {1.5, 1.5}, {30.5, 15.5}, {0, 1});
}

TEST(Plan, UnreachableGoalIsNotFoundByAnyPlanner) {
    const ThreeRooms t = threeRooms();
    const Planners p = makePlanners(t);
    ag::PlanWorkspace ws;
    for (const PlannerKind k : {PlannerKind::kGrid, PlannerKind::kAStar, PlannerKind::kVoronoi}) {
        const ag::PlanResult r = plan(p, k, {10.5, 10.5}, {52.5, 17.5}, ws);
        EXPECT_FALSE(r.found) << ag::plannerName(k);
        EXPECT_TRUE(r.path.empty());
        EXPECT_FALSE(r.note.empty());
    }
}

TEST(Plan, EndsTheTopologyGraphDoesNotReachAreJoinedOnTheGrid) {
    // Both cells in area 2 but inside the closed box: no Topology point in reach, so voronoi plans on the grid
    // inside the area, as astar does, instead of falling back to the whole grid.
    {
        const ThreeRooms t = threeRooms();
        expectFoundByGraphPlanners(makePlanners(t), {49.5, 15.5}, {55.5, 19.5}, {2});
    }
    // Room 1 has no Topology Graph at all: a query from inside it reaches its passages by grid legs.
    const ThreeRooms t = threeRoomsWithoutRoom1Graph();
    const Planners p = makePlanners(t);
    ag::PlanWorkspace ws;
    const ag::PlanResult v = expectNearGrid(p, PlannerKind::kVoronoi, {30.5, 15.5}, {10.5, 12.5}, 1.15, ws);
    EXPECT_EQ(v.areas, (std::vector<int32_t>{1, 0}));
}

TEST(Plan, EndsBoxedInBySpecksNextToThemStillGetShortPaths) {
    // A query end tucked into the corner of an L-shaped speck that hides room 1's Topology Graph from it (and
    // closer to it than the clearance), as start and as goal: the voronoi path (which moves that end out of the
    // corner first) still starts and ends exactly at the query points, is collision-free and about as short as
    // grid A*'s.
    ThreeRooms t = threeRooms();
    const int w = t.map.grid.meta.width;
    auto block = [&](int c, int r) {
        t.map.grid.cells[static_cast<size_t>(r * w + c)] = Cell::kOccupied;
        t.map.labels[static_cast<size_t>(r * w + c)] = -1;
    };
    for (const auto &[c, r] : {std::pair{25, 15}, {26, 15}, {27, 15}, {27, 16}, {27, 17}}) {
        block(c, r); // above and right of the start (26.5, 16.5), towards room 1's Topology Graph
    }
    t.areas.labels = t.map.labels;
    const Planners p = makePlanners(t);
    ag::PlanWorkspace ws;
    for (const auto &[s, g] : {std::pair<Point2, Point2>{{26.5, 16.5}, {52.5, 7.5}},
                               {{52.5, 7.5}, {26.5, 16.5}},
                               {{26.5, 16.5}, {10.5, 18.5}}}) {
        const ag::PlanResult r = expectNearGrid(p, PlannerKind::kVoronoi, s, g, 1.15, ws);
        ASSERT_TRUE(r.found);
        EXPECT_EQ(r.path.front(), s);
        EXPECT_EQ(r.path.back(), g);
    }
}

TEST(Plan, VoronoiTakesTheShortSideOfAnObstacleNextToAnEnd) {
    // One long room with a tall, thin block near its right end. Its Topology Graph only passes below the block,
    // while the grid passes above it. The query runs near the top to just beside the block, its ends too far
    // apart for the same-area grid check: the voronoi path follows the graph below the block (1.35x grid A*), and
    // only the check of its last metres, near the goal, finds the way above it.
    const std::vector<std::string> rows =
        walledRows(240, 90, [](int c, int r) { return (c >= 203 && c <= 208 && r >= 8 && r <= 75) ? '#' : '0'; });
    const ThreeRooms t = scene(rows, {}, {{5.0, 45.0}, {150.0, 82.0}, {205.5, 82.0}, {225.0, 82.0}, {235.0, 45.0}},
                               {{0, 1}, {1, 2}, {2, 3}, {3, 4}});
    const Planners p = makePlanners(t);
    ag::PlanWorkspace ws;
    for (const auto &[s, g] : {std::pair<Point2, Point2>{{5.5, 12.5}, {215.5, 12.5}}, {{215.5, 12.5}, {5.5, 12.5}}}) {
        const ag::PlanResult r = expectNearGrid(p, PlannerKind::kVoronoi, s, g, 1.05, ws);
        EXPECT_EQ(r.path.front(), s);
        EXPECT_EQ(r.path.back(), g);
    }
}

TEST(Plan, AStarCrossesAWidePassageWhereTheGridPathDoes) {
    // Two rooms joined by an opening as tall as they are: the passage node sits in its middle, but a query near
    // its top end must not be sent down to the middle and back (astar re-plans the crossing on the grid, voronoi
    // pulls the string through it).
    const std::vector<std::string> rows = walledRows(41, 24, [](int c, int) { return c <= 20 ? '0' : '1'; });
    const ThreeRooms t = scene(rows, {door(0, {20.5, 1.0}, {20.5, 23.0}, 0, 1)},
                               {{10.5, 12.0}, {20.5, 12.0}, {30.5, 12.0}}, {{0, 1}, {1, 2}});
    const Planners p = makePlanners(t);
    ag::PlanWorkspace ws;
    for (const auto &[s, g] : {std::pair<Point2, Point2>{{17.5, 5.5}, {24.5, 4.5}}, {{24.5, 18.5}, {15.5, 19.5}}}) {
        for (const PlannerKind k : {PlannerKind::kAStar, PlannerKind::kVoronoi}) {
            const ag::PlanResult r = expectNearGrid(p, k, s, g, 1.02, ws);
            EXPECT_EQ(r.areas, (std::vector<int32_t>{g.x > 20.0 ? 0 : 1, g.x > 20.0 ? 1 : 0}));
        }
    }
}

TEST(Plan, AStarCrossingRepairSettlesAtMostItsCellBudget) {
    // The wide opening of AStarCrossesAWidePassageWhereTheGridPathDoes, planned through the Passage Graph (no
    // short-pair grid A*, no straight pair): the route goes down to the node in the opening's middle and back, and
    // the crossing repair (plan.astar_cross_replan_m) finds grid A*'s way within plan.astar_cross_cells_per_px
    // cells per px of the piece. With a budget of no cells it cannot, and the path keeps its detour.
    const std::vector<std::string> rows = walledRows(41, 24, [](int c, int) { return c <= 20 ? '0' : '1'; });
    const ThreeRooms t = scene(rows, {door(0, {20.5, 1.0}, {20.5, 23.0}, 0, 1)},
                               {{10.5, 12.0}, {20.5, 12.0}, {30.5, 12.0}}, {{0, 1}, {1, 2}});
    const Planners p = makePlanners(t);
    ag::PlanWorkspace ws;
    ag::PlanParams params;
    params.shortQueryCells = 0;
    params.straightPairs = false;
    const Point2 s{17.5, 5.5};
    const Point2 g{24.5, 4.5};
    const double grid = plan(p, PlannerKind::kGrid, s, g, ws, params).lengthM;
    EXPECT_LT(plan(p, PlannerKind::kAStar, s, g, ws, params).lengthM, 1.02 * grid);
    params.astarCrossCellsPerPx = 1e-9;
    EXPECT_GT(plan(p, PlannerKind::kAStar, s, g, ws, params).lengthM, 1.5 * grid);
}

TEST(Plan, AStarCrossesTwoClosePassagesAsOnePiece) {
    // A strip of area 1, three cells wide, between rooms 0 and 2, all open along their whole height: both
    // passage nodes sit in the middle. A query across near the top crosses both passages within a few cells, so
    // astar re-plans the two crossings as one piece inside all three areas (each alone, inside its own two
    // areas, cannot reach the far room, and the path would go down to the nodes and back up).
    const std::vector<std::string> rows =
        walledRows(48, 40, [](int c, int) { return c < 22 ? '0' : (c < 25 ? '1' : '2'); });
    const ThreeRooms t =
        scene(rows, {door(0, {22.0, 1.0}, {22.0, 39.0}, 0, 1), door(1, {25.0, 1.0}, {25.0, 39.0}, 1, 2)},
              {{10.5, 20.0}, {23.5, 20.0}, {35.5, 20.0}}, {{0, 1}, {1, 2}});
    const Planners p = makePlanners(t);
    ag::PlanWorkspace ws;
    for (const auto &[s, g] : {std::pair<Point2, Point2>{{19.5, 3.5}, {28.5, 4.5}}, {{29.5, 35.5}, {18.5, 36.5}}}) {
        for (const PlannerKind k : {PlannerKind::kAStar, PlannerKind::kVoronoi}) {
            const ag::PlanResult r = expectNearGrid(p, k, s, g, 1.03, ws);
            EXPECT_EQ(r.areas.size(), 3U) << ag::plannerName(k);
        }
    }
}

TEST(Plan, PathsStartAndEndAtTheQueryPointsNotTheirCellCentres) {
    // Query points anywhere in a cell (here near its corners, one tucked against a wall): every planner's path
    // begins and ends exactly there and stays collision-free; two points in one cell give their segment.
    const ThreeRooms t = threeRooms();
    const Planners p = makePlanners(t);
    ag::PlanWorkspace ws;
    for (const PlannerKind k : {PlannerKind::kGrid, PlannerKind::kAStar, PlannerKind::kVoronoi}) {
        for (const auto &[s, g] : {std::pair<Point2, Point2>{{10.1, 11.95}, {50.9, 6.02}},
                                   {{1.01, 22.99}, {57.98, 1.03}},
                                   {{30.2, 9.3}, {30.8, 9.7}}}) {
            const ag::PlanResult r = expectFound(p, k, s, g, ws);
            ASSERT_FALSE(r.path.empty());
            EXPECT_EQ(r.path.front(), s) << ag::plannerName(k);
            EXPECT_EQ(r.path.back(), g) << ag::plannerName(k);
            EXPECT_NEAR(r.lengthM, ag::polylineLengthPx(r.path) * 0.05, 1e-9);
        }
    }
}

TEST(Plan, BadQueriesThrowQueryError) {
    const ThreeRooms t = threeRooms();
    const Planners p = makePlanners(t);
    ag::PlanWorkspace ws;
    for (const PlannerKind k : {PlannerKind::kGrid, PlannerKind::kAStar, PlannerKind::kVoronoi}) {
        EXPECT_THROW(plan(p, k, {-1.0, 3.0}, {10.5, 10.5}, ws), ag::QueryError);
        EXPECT_THROW(plan(p, k, {10.5, 10.5}, {60.0, 3.0}, ws), ag::QueryError);
        EXPECT_THROW(plan(p, k, {0.5, 0.5}, {10.5, 10.5}, ws), ag::QueryError);  // wall
        EXPECT_THROW(plan(p, k, {10.5, 10.5}, {20.5, 3.5}, ws), ag::QueryError); // wall
    }
    try {
        plan(p, PlannerKind::kGrid, {0.5, 0.5}, {10.5, 10.5}, ws);
    } catch (const ag::QueryError &e) {
        EXPECT_NE(std::string(e.what()).find("start"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("obstacle"), std::string::npos);
    }
    const Planners inflated = makePlanners(t, 0.1);
    EXPECT_THROW(plan(inflated, PlannerKind::kGrid, {1.5, 12.5}, {10.5, 10.5}, ws), ag::QueryError);
}

/// threeRooms as a pipeline result, for the planning stage.
ag::PipelineResult asPipelineResult(const ThreeRooms &t) {
    ag::PipelineResult r;
    r.grid = t.map.grid;
    r.clean.grid = t.map.grid;
    r.areaGraph = t.areas;
    r.voronoi.graph = t.topo;
    return r;
}

TEST(Planning, BuildsTheGraphsAskedForWithItsParametersAndTimesThem) {
    const ThreeRooms t = threeRooms();
    const ag::PipelineResult r = asPipelineResult(t);
    ag::BuildContext ctx;
    ag::PlanParams params;
    params.minClearanceM = 0.15; // 3 px at 0.05 m/cell, as makePlanners builds it
    const ag::Planning pl = ag::buildPlanning(r, params, ctx, {true, true});
    ASSERT_TRUE(pl.hasAStar && pl.hasVoronoi);
    EXPECT_EQ(pl.params, params);
    EXPECT_DOUBLE_EQ(pl.voronoi.shortenedPx, 3.0);
    const Planners direct = makePlanners(t);
    EXPECT_EQ(pl.voronoi.edges, direct.voronoi.edges);
    EXPECT_EQ(pl.astar.edges, direct.astar.edges);
    std::vector<std::string> stages;
    for (const ag::StageTiming &tm : ctx.timings) {
        stages.push_back(tm.stage);
    }
    EXPECT_EQ(stages, (std::vector<std::string>{"plan_grid", "passage_graph_astar", "passage_graph_voronoi"}));
    ag::PlanWorkspace ws;
    for (const PlannerKind k : {PlannerKind::kGrid, PlannerKind::kAStar, PlannerKind::kVoronoi}) {
        const ag::PlanResult a = ag::planPath(k, pl, {5.5, 12.5}, {55.5, 5.5}, params, ws);
        const ag::PlanResult b = plan(direct, k, {5.5, 12.5}, {55.5, 5.5}, ws, params);
        ASSERT_TRUE(a.found) << ag::plannerName(k);
        EXPECT_EQ(a.path, b.path) << ag::plannerName(k);
    }
}

TEST(Planning, AQueryWithOtherParametersThanTheBuildIsAnError) {
    const ThreeRooms t = threeRooms();
    const ag::PipelineResult r = asPipelineResult(t);
    ag::BuildContext ctx;
    const ag::Planning pl = ag::buildPlanning(r, ag::PlanParams{}, ctx);
    ag::PlanWorkspace ws;
    for (const PlannerKind k : {PlannerKind::kGrid, PlannerKind::kVoronoi}) {
        ag::PlanParams other;
        other.minClearanceM = 0.3;
        EXPECT_THROW(ag::planPath(k, pl, {5.5, 12.5}, {55.5, 5.5}, other, ws), ag::InternalError);
        other = {};
        other.robotRadiusM = 0.05;
        EXPECT_THROW(ag::planPath(k, pl, {5.5, 12.5}, {55.5, 5.5}, other, ws), ag::InternalError);
        other = {};
        other.shorten = false;
        EXPECT_THROW(ag::planPath(k, pl, {5.5, 12.5}, {55.5, 5.5}, other, ws), ag::InternalError);
        // Any planning parameter counts, and the error names the keys that differ with both values.
        other = {};
        other.linkCandidates = 12;
        try {
            ag::planPath(k, pl, {5.5, 12.5}, {55.5, 5.5}, other, ws);
            ADD_FAILURE() << "no error for plan.link_candidates";
        } catch (const ag::InternalError &e) {
            const std::string what = e.what();
            EXPECT_NE(what.find("plan.link_candidates 12 (built with 8)"), std::string::npos) << what;
            EXPECT_EQ(what.find("plan.min_clearance_m"), std::string::npos) << what;
        }
        EXPECT_TRUE(ag::planPath(k, pl, {5.5, 12.5}, {55.5, 5.5}, ag::PlanParams{}, ws).found);
    }
    // A graph the stage did not build is an error too, not a silent empty graph.
    EXPECT_FALSE(pl.hasAStar);
    EXPECT_THROW(ag::planPath(PlannerKind::kAStar, pl, {5.5, 12.5}, {55.5, 5.5}, ag::PlanParams{}, ws),
                 ag::InternalError);
}

TEST(PlanBench, PairsAndStatisticsComeFromTheLibraryAndItsDocumentsAreVersioned) {
    const ThreeRooms t = threeRooms();
    const ag::PipelineResult r = asPipelineResult(t);
    ag::BuildContext ctx;
    const ag::PlanParams params;
    const ag::Planning pl = ag::buildPlanning(r, params, ctx, {true, true});
    const ag::PlanBench bench = ag::benchPlanners(pl, params, 20, 7);
    ASSERT_EQ(bench.pairs.size(), 20u);
    int found[3] = {0, 0, 0};
    for (const ag::PlanBenchPair &row : bench.pairs) {
        for (size_t k = 0; k < 3; ++k) {
            EXPECT_EQ(row.r[k].planner, ag::kBenchPlanners[k]);
            found[k] += row.r[k].found ? 1 : 0;
        }
    }
    for (size_t k = 0; k < 3; ++k) {
        EXPECT_EQ(bench.all[k].queries, 20);
        EXPECT_EQ(bench.all[k].found, found[k]);
        EXPECT_LE(bench.longest[k].queries, 20);
        EXPECT_GE(bench.all[k].lengthRatioWorst, bench.all[k].lengthRatioMedian);
    }
    EXPECT_DOUBLE_EQ(bench.all[0].lengthRatioWorst, 1.0); // grid A* against itself
    // The same seed draws the same pairs.
    const ag::PlanBench again = ag::benchPlanners(pl, params, 20, 7);
    for (size_t i = 0; i < bench.pairs.size(); ++i) {
        EXPECT_EQ(again.pairs[i].start, bench.pairs[i].start);
        EXPECT_EQ(again.pairs[i].goal, bench.pairs[i].goal);
        EXPECT_EQ(again.pairs[i].r[2].lengthM, bench.pairs[i].r[2].lengthM);
    }
    const nlohmann::json doc = ag::benchPlanJson(bench, pl, params, 20, 7);
    EXPECT_EQ(doc["format"], "bench_plan");
    EXPECT_EQ(doc["version"], ag::kBenchPlanJsonVersion);
    EXPECT_EQ(doc["rows"].size(), 20u);
    EXPECT_EQ(doc["summary"]["voronoi"]["found"], found[2]);
    const std::string csv = ag::benchPlanCsv(bench, pl.grid.meta);
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 21);
    const nlohmann::json plan = ag::planJson({bench.pairs[0].r[2]}, pl.grid.meta, true);
    EXPECT_EQ(plan["format"], "plan");
    EXPECT_EQ(plan["version"], ag::kPlanJsonVersion);
    ASSERT_EQ(plan["planners"].size(), 1u);
    EXPECT_EQ(plan["planners"][0]["name"], "voronoi");
    EXPECT_EQ(plan["planners"][0]["path"].size(), bench.pairs[0].r[2].path.size());
}

TEST(Plan, ConnectivityParityWithGridOnRandomPairs) {
    const ThreeRooms t = threeRooms();
    for (const double radius : {0.0, 0.05}) {
        const Planners p = makePlanners(t, radius);
        ag::PlanWorkspace ws;
        std::mt19937 rng(42);
        std::vector<int32_t> freeCells;
        for (int32_t i = 0; i < static_cast<int32_t>(p.grid.traversable.size()); ++i) {
            if (p.grid.traversable[i] != 0) {
                freeCells.push_back(i);
            }
        }
        int found = 0;
        for (int q = 0; q < 150; ++q) {
            const int32_t a = freeCells[rng() % freeCells.size()];
            const int32_t b = freeCells[rng() % freeCells.size()];
            const Point2 s{a % 60 + 0.5, a / 60 + 0.5};
            const Point2 g{b % 60 + 0.5, b / 60 + 0.5};
            const ag::PlanResult grid = plan(p, PlannerKind::kGrid, s, g, ws);
            found += grid.found ? 1 : 0;
            for (const PlannerKind k : {PlannerKind::kAStar, PlannerKind::kVoronoi}) {
                const ag::PlanResult r = plan(p, k, s, g, ws);
                ASSERT_EQ(r.found, grid.found) << ag::plannerName(k) << " query " << q;
                if (r.found) {
                    std::string why;
                    ASSERT_TRUE(collisionFree(p.grid, r.path, why)) << ag::plannerName(k) << " query " << q << why;
                    EXPECT_GE(r.lengthM, ag::dist(s, g) * 0.05 - 1e-9);
                }
            }
        }
        EXPECT_GT(found, 100);
    }
}

/// A 120 x 90 map with random rectangles and discs, labelled in vertical bands (four areas and unlabelled
/// gaps), for comparing the skipping walks with cell-by-cell references.
TinyMap randomBlocks(unsigned seed) {
    std::mt19937 rng(seed);
    std::vector<std::string> rows(90, std::string(120, '.'));
    for (int r = 0; r < 90; ++r) {
        for (int c = 0; c < 120; ++c) {
            if (r == 0 || c == 0 || r == 89 || c == 119) {
                rows[r][c] = '#';
            } else if (c % 30 != 0) {
                rows[r][c] = static_cast<char>('0' + c / 30);
            }
        }
    }
    for (int k = 0; k < 25; ++k) {
        const int cx = static_cast<int>(rng() % 120);
        const int cy = static_cast<int>(rng() % 90);
        const int rad = 1 + static_cast<int>(rng() % 7);
        for (int r = std::max(0, cy - rad); r <= std::min(89, cy + rad); ++r) {
            for (int c = std::max(0, cx - rad); c <= std::min(119, cx + rad); ++c) {
                if (k % 2 == 0 || (r - cy) * (r - cy) + (c - cx) * (c - cx) <= rad * rad) {
                    rows[r][c] = '#';
                }
            }
        }
    }
    return fromAscii(rows);
}

TEST(PlanInternal, OneBestFirstSearchHonoursGoalsBoundsAndBudget) {
    // A path graph 0 - 1 - 2 - 3 - 4 with unit edges, searched by the one routine the planners share.
    const int n = 5;
    std::vector<float> g(n);
    std::vector<int32_t> parent(n);
    std::vector<uint32_t> seen(n, 0);
    std::vector<uint32_t> closed(n, 0);
    std::vector<ag::PlanWorkspace::HeapItem> heap;
    uint32_t stamp = 0;
    auto run = [&](int goals, float maxKey, int64_t budget, auto &&allowed) {
        ++stamp;
        return ag::plan_detail::bestFirstSearch(
            ag::plan_detail::SearchArrays{g.data(), parent.data(), seen.data(), closed.data(), stamp}, heap,
            [](auto &&push) { push(0, 0.0f); },
            [&](int32_t v, float gv, auto &&relax) {
                for (const int32_t u : {v - 1, v + 1}) {
                    if (u >= 0 && u < n) {
                        relax(u, gv + 1.0f);
                    }
                }
            },
            allowed, [](int32_t) { return 0.0f; }, [](int32_t v) { return v >= 3; }, goals, maxKey, budget);
    };
    auto any = [](int32_t) { return true; };
    EXPECT_EQ(run(1, ag::plan_detail::kInf, 1000, any), 3);
    EXPECT_FLOAT_EQ(g[3], 3.0f);
    EXPECT_EQ(parent[3], 2);
    EXPECT_EQ(run(2, ag::plan_detail::kInf, 1000, any), 4); // two goals settled
    EXPECT_EQ(run(1, 2.5f, 1000, any), -1);                 // the goal lies beyond the key bound
    EXPECT_EQ(run(1, ag::plan_detail::kInf, 3, any), -1);   // out of budget before the goal
    EXPECT_EQ(run(1, ag::plan_detail::kInf, 1000, [](int32_t u) { return u != 2; }), -1); // cut off
}

TEST(PlanInternal, SkippingShortcutTestAgreesWithTheCellByCellTest) {
    for (const unsigned seed : {1u, 2u, 3u}) {
        const TinyMap m = randomBlocks(seed);
        const ag::PlanGrid g = ag::buildPlanGrid(m.grid, m.labels, m.areaCount, 0.0);
        std::mt19937 rng(seed + 100);
        std::uniform_real_distribution<double> ux(0.0, 119.999);
        std::uniform_real_distribution<double> uy(0.0, 89.999);
        int agreeTrue = 0;
        for (int q = 0; q < 3000; ++q) {
            const Point2 a{ux(rng), uy(rng)};
            const Point2 b{ux(rng), uy(rng)};
            const float thr = static_cast<float>(rng() % 6);
            auto clearAt = [&](Point2 p) {
                return g.clearancePx[g.index(static_cast<int>(p.x), static_cast<int>(p.y))];
            };
            const float ca = clearAt(a);
            const float cb = clearAt(b);
            const ag::plan_detail::EndRamp ends{a, b, ca, cb};
            // Reference: every cell the segment passes, with the same clearance rule.
            const bool want = ag::plan_detail::walkSegment(a, b, [&](int c, int r) {
                if (!g.meta.inside(c, r) || g.traversable[g.index(c, r)] == 0) {
                    return false;
                }
                const float have = g.clearancePx[g.index(c, r)];
                const Point2 cc{c + 0.5, r + 0.5};
                const float need = std::min({thr, ca + 0.5f * ag::plan_detail::fastDist(cc, a),
                                             cb + 0.5f * ag::plan_detail::fastDist(cc, b), ends.at(cc)});
                return have >= thr || have >= need;
            });
            const bool got = ag::plan_detail::segmentOk(g, a, b, ca, cb, thr, ends);
            const bool free = ag::plan_detail::walkSegment(
                a, b, [&](int c, int r) { return g.meta.inside(c, r) && g.traversable[g.index(c, r)] != 0; });
            ASSERT_EQ(ag::segmentTraversable(g, a, b), free) << "seed " << seed << " segment " << q;
            ASSERT_EQ(got, want) << "seed " << seed << " segment (" << a.x << ", " << a.y << ") - (" << b.x << ", "
                                 << b.y << ") thr " << thr;
            agreeTrue += got ? 1 : 0;
        }
        EXPECT_GT(agreeTrue, 100) << "too few free segments to mean anything";
    }
}

TEST(PlanInternal, BucketDistanceFieldIsExactAndItsDescentIsAShortestPath) {
    for (const unsigned seed : {1u, 2u, 3u}) {
        const TinyMap m = randomBlocks(seed);
        const ag::PlanGrid g = ag::buildPlanGrid(m.grid, m.labels, m.areaCount, 0.0);
        std::mt19937 rng(seed + 200);
        std::vector<int32_t> freeCells;
        for (int32_t i = 0; i < static_cast<int32_t>(g.traversable.size()); ++i) {
            if (g.traversable[i] != 0) {
                freeCells.push_back(i);
            }
        }
        ASSERT_FALSE(freeCells.empty());
        // A box inside the map (not all of it), with a few cells that are sinks only.
        const std::array<int, 4> box{10, 5, 100, 80};
        std::vector<uint8_t> sink(g.traversable.size(), 0);
        for (int k = 0; k < 40; ++k) {
            sink[freeCells[rng() % freeCells.size()]] = 1;
        }
        auto inBox = [&](int32_t u) {
            const int c = u % g.meta.width;
            const int r = u / g.meta.width;
            return c >= box[0] && c <= box[2] && r >= box[1] && r <= box[3];
        };
        std::array<std::vector<int32_t>, 3> buckets;
        ag::PlanWorkspace ws;
        for (int q = 0; q < 5; ++q) {
            int32_t src = freeCells[rng() % freeCells.size()];
            while (!inBox(src) || sink[src] != 0) {
                src = freeCells[rng() % freeCells.size()];
            }
            ag::DistanceField f;
            ag::plan_detail::boxDistanceField(
                g, src, box, [&](int32_t u) { return inBox(u) && sink[u] == 0; },
                [&](int32_t u) { return inBox(u) && sink[u] != 0; }, f, buckets);
            // Reference: the heap search with the same rule (sinks are entered, not searched from).
            ag::plan_detail::gridSearch(
                g, ws, &src, nullptr, 1, [&](int32_t u) { return inBox(u); }, [](int32_t) { return 0.0f; },
                [](int32_t) { return false; }, 1);
            int reached = 0;
            for (int32_t u = 0; u < static_cast<int32_t>(g.traversable.size()); ++u) {
                if (!inBox(u)) {
                    continue;
                }
                const float got = f.at(u % g.meta.width, u / g.meta.width);
                // gridSearch searches from sinks too; compare where no sink can lie on the way: the reference
                // value is a lower bound, and equal when the field's path avoids sinks.
                const bool seen = ws.seen[u] == ws.stamp && ws.closed[u] == ws.stamp;
                if (got == ag::plan_detail::kInf) {
                    continue;
                }
                ++reached;
                ASSERT_TRUE(seen);
                ASSERT_GE(got, ws.g[u] - 1e-3f) << "seed " << seed << " cell " << u;
                std::vector<int32_t> cells;
                if (q == 0 && u % 7 == 0) {
                    ASSERT_TRUE(ag::plan_detail::descendField(g, f, u, cells,
                                                              [&](int32_t c) { return inBox(c) && sink[c] == 0; }));
                    ASSERT_EQ(cells.back(), src);
                    double len = 0.0;
                    for (size_t i = 1; i < cells.size(); ++i) {
                        const int dc = std::abs(cells[i] % g.meta.width - cells[i - 1] % g.meta.width);
                        const int dr = std::abs(cells[i] / g.meta.width - cells[i - 1] / g.meta.width);
                        ASSERT_LE(std::max(dc, dr), 1);
                        len += (dc != 0 && dr != 0) ? std::sqrt(2.0) : 1.0;
                    }
                    ASSERT_NEAR(len, got, 1e-3 * (1.0 + got));
                }
            }
            EXPECT_GT(reached, 100);
        }
        // Without sinks the field equals the heap search exactly.
        const int32_t src = freeCells[rng() % freeCells.size()];
        const std::array<int, 4> whole{0, 0, g.meta.width - 1, g.meta.height - 1};
        ag::DistanceField f;
        ag::plan_detail::boxDistanceField(
            g, src, whole, [](int32_t) { return true; }, [](int32_t) { return false; }, f, buckets);
        ag::plan_detail::gridSearch(
            g, ws, &src, nullptr, 1, [](int32_t) { return true; }, [](int32_t) { return 0.0f; },
            [](int32_t) { return false; }, 1);
        for (int32_t u = 0; u < static_cast<int32_t>(g.traversable.size()); ++u) {
            const bool seen = ws.seen[u] == ws.stamp && ws.closed[u] == ws.stamp;
            const float got = f.at(u % g.meta.width, u / g.meta.width);
            ASSERT_EQ(seen, got != ag::plan_detail::kInf) << "cell " << u;
            if (seen) {
                ASSERT_NEAR(got, ws.g[u], 1e-3f) << "seed " << seed << " cell " << u;
            }
        }
    }
}

TEST(PlanGrid, LabelRunIsTheDistanceToTheNearestLabelBorderAndAreasAlongMatchesACellWalk) {
    const TinyMap m = randomBlocks(7);
    const ag::PlanGrid g = ag::buildPlanGrid(m.grid, m.labels, m.areaCount, 0.0);
    const int w = g.meta.width;
    const int h = g.meta.height;
    ASSERT_EQ(g.labelRunPx.size(), g.labels.size());
    std::vector<int32_t> border;
    for (int r = 0; r < h; ++r) {
        for (int c = 0; c < w; ++c) {
            const int32_t i = r * w + c;
            // A border between two labels of traversable cells (a blocked cell borders nothing).
            auto differs = [&](int32_t j) {
                return g.traversable[i] != 0 && g.traversable[j] != 0 && g.labels[i] != g.labels[j];
            };
            const bool b = (c + 1 < w && differs(i + 1)) || (c > 0 && differs(i - 1)) ||
                           (r + 1 < h && differs(i + w)) || (r > 0 && differs(i - w));
            if (b) {
                border.push_back(i);
            }
        }
    }
    for (int32_t i = 0; i < w * h; i += 7) {
        double best = 1e9;
        for (const int32_t b : border) {
            best = std::min(best, std::hypot(b % w - i % w, b / w - i / w));
        }
        ASSERT_NEAR(g.labelRunPx[i], std::min(255.0, std::floor(best)), 1.0) << "cell " << i;
    }
    // areasAlong is for paths, whose segments run through traversable cells only.
    std::mt19937 rng(9);
    int walked = 0;
    for (int q = 0; q < 20000 && walked < 300; ++q) {
        const Point2 a{(rng() % 11900) / 100.0, (rng() % 8900) / 100.0};
        const double len = 2.0 + (rng() % 4000) / 100.0;
        const double ang = (rng() % 6283) / 1000.0;
        const Point2 b{a.x + len * std::cos(ang), a.y + len * std::sin(ang)};
        if (!ag::segmentTraversable(g, a, b)) {
            continue;
        }
        ++walked;
        std::vector<int32_t> want;
        ag::plan_detail::walkSegment(a, b, [&](int c, int r) {
            const int32_t lab = g.labels[g.index(c, r)];
            if (lab >= 0 && std::find(want.begin(), want.end(), lab) == want.end()) {
                want.push_back(lab);
            }
            return true;
        });
        EXPECT_EQ(ag::areasAlong(g, {a, b}), want) << "segment " << q;
    }
    EXPECT_EQ(walked, 300) << "too few traversable segments to mean anything";
}

TEST(PassageGraph, GridJoinsPassagesTheTopologyGraphDoesNotReach) {
    // Room 1 has no Topology Graph at all (as when the Voronoi edges there were pruned); its two passages must
    // still be joined, by a grid path inside room 1.
    const ThreeRooms t = threeRoomsWithoutRoom1Graph();
    const Planners p = makePlanners(t);
    ASSERT_EQ(p.voronoi.edges.size(), 1u);
    const ag::PassageEdge &e = p.voronoi.edges[0];
    EXPECT_EQ(e.area, 1);
    EXPECT_EQ(p.voronoi.missingPairs, 0);
    std::string why;
    EXPECT_TRUE(collisionFree(p.grid, ag::edgePoints(p.voronoi, e), why)) << why;
    EXPECT_LT(e.lengthM, ag::dist(p.voronoi.nodes[0].p, p.voronoi.nodes[1].p) * 0.05 * 1.3);
    ag::PlanWorkspace ws;
    expectFound(p, PlannerKind::kVoronoi, {10.5, 12.5}, {50.5, 6.5}, ws);
}

TEST(PassageGraph, VoronoiGridPiecesUseThePortZonesOfTheirArea) {
    // Room 0 bulges two columns into room 1 at door 0 (as when the segmentation gives a door's cells to one side),
    // so room 1's own cells do not reach door 0's node cell, and room 1 has no Topology Graph. Room 1's grid
    // pieces (the door pair's field and descent, a query end's legs) may use the port zones of its passages
    // (plan.port_zone_steps), as astar's searches do: the pair is joined and a query from room 1 into room 0 goes
    // through door 0. Without zones the pair is missing and that query falls back to grid A*.
    ThreeRooms t = threeRooms();
    const int w = t.map.grid.meta.width;
    for (int r = 10; r <= 13; ++r) {
        for (int c = 21; c <= 22; ++c) {
            t.map.labels[static_cast<size_t>(r * w + c)] = 0;
            t.areas.labels[static_cast<size_t>(r * w + c)] = 0;
        }
    }
    // Topology only in rooms 0 and 2, away from door 0.
    t.topo.vertices = {{{5.5, 5.5}, 3.0}, {{5.5, 18.5}, 3.0}, {{44.5, 6.0}, 3.0}, {{50.5, 6.0}, 3.0}};
    t.topo.edges.clear();
    addEdge(t.topo, 0, 1);
    addEdge(t.topo, 2, 3);
    ag::PlanParams params;
    params.shortQueryCells = 0; // the map is small: plan through the Passage Graph, not by the short-pair grid A*
    Planners p;
    p.grid = ag::buildPlanGrid(t.map.grid, t.map.labels, t.map.areaCount, 0.0);
    p.voronoi = ag::buildPassageGraph(PlannerKind::kVoronoi, p.grid, t.areas, t.topo, 3.0, {}, params);
    ASSERT_EQ(p.grid.labels[static_cast<size_t>(p.voronoi.nodes.at(0).cell)], 0);
    EXPECT_EQ(p.voronoi.missingPairs, 0);
    ag::PlanWorkspace ws;
    const Point2 s{30.5, 15.5};
    const Point2 g{10.5, 12.5};
    const ag::PlanResult grid = plan(p, PlannerKind::kGrid, s, g, ws, params);
    const ag::PlanResult v = plan(p, PlannerKind::kVoronoi, s, g, ws, params);
    ASSERT_TRUE(v.found);
    EXPECT_FALSE(v.fallback) << v.note;
    EXPECT_LT(v.lengthM, 1.05 * grid.lengthM);
    std::string why;
    EXPECT_TRUE(collisionFree(p.grid, v.path, why)) << why;
    params.portZoneSteps = 0;
    p.voronoi = ag::buildPassageGraph(PlannerKind::kVoronoi, p.grid, t.areas, t.topo, 3.0, {}, params);
    EXPECT_GT(p.voronoi.missingPairs, 0);
    EXPECT_TRUE(plan(p, PlannerKind::kVoronoi, s, g, ws, params).fallback);
}

TEST(PassageGraph, NodeCellsLieInTheMainPiecesOfBothAreas) {
    // Door 0 is a wide opening in column 20 (rows 2-21) with clutter round its centre: a block (columns 20-24,
    // rows 6-18) holding a pocket of room 1 (columns 21-22, rows 11-13) open to room 0 by one cell (20, 12). The cell
    // nearest the door's centre is that one, whose port zone reaches only room 0 and the pocket, cut off from the
    // rest of room 1. Room 1 has no Topology Graph, so its two doors are joined on the grid only. The node lies on a
    // cell by the opening instead, whose zone reaches the main pieces of both rooms: the pair joins, in both
    // planners, and a query through both doors is found without a fall-back.
    std::vector<std::string> rows = walledRows(
        60, 24, [](int c, int) { return (c == 20 || c == 40) ? '#' : (c < 20 ? '0' : (c < 40 ? '1' : '2')); });
    for (int r = 2; r <= 21; ++r) {
        rows[r][20] = '0';
    }
    for (int r = 4; r <= 7; ++r) {
        rows[r][40] = '1';
    }
    for (int r = 6; r <= 18; ++r) {
        for (int c = 20; c <= 24; ++c) {
            rows[r][c] = (r >= 11 && r <= 13 && c >= 21 && c <= 22) ? '1' : '#';
        }
    }
    rows[12][20] = '0';
    const ThreeRooms t =
        scene(rows, {door(0, {20.5, 1.5}, {20.5, 22.5}, 0, 1), door(1, {40.5, 3.5}, {40.5, 8.5}, 1, 2)},
              {{10.5, 12.0}, {15.5, 5.0}, {44.5, 6.0}, {50.5, 6.0}}, {{0, 1}, {2, 3}});
    ag::PlanParams params;
    params.shortQueryCells = 0; // plan through the Passage Graph, not by the short-pair grid A*
    Planners p;
    p.grid = ag::buildPlanGrid(t.map.grid, t.map.labels, t.map.areaCount, 0.0);
    p.astar = ag::buildPassageGraph(PlannerKind::kAStar, p.grid, t.areas, t.topo, -1.0, {}, params);
    p.voronoi = ag::buildPassageGraph(PlannerKind::kVoronoi, p.grid, t.areas, t.topo, 3.0, {}, params);
    const int w = t.map.grid.meta.width;
    for (const ag::PassageGraph *pg : {&p.astar, &p.voronoi}) {
        const std::string what = ag::plannerName(pg->kind);
        const int32_t cell = pg->nodes.at(0).cell;
        EXPECT_NE(cell, 12 * w + 20) << what << ": the node on the pocket's cell";
        EXPECT_EQ(pg->missingPairs, 0) << what;
    }
    ag::PlanWorkspace ws;
    const Point2 s{10.5, 12.5};
    const Point2 g{50.5, 12.5};
    const ag::PlanResult grid = plan(p, PlannerKind::kGrid, s, g, ws, params);
    ASSERT_TRUE(grid.found);
    for (const PlannerKind k : {PlannerKind::kAStar, PlannerKind::kVoronoi}) {
        const ag::PlanResult r = plan(p, k, s, g, ws, params);
        ASSERT_TRUE(r.found) << ag::plannerName(k);
        EXPECT_FALSE(r.fallback) << ag::plannerName(k) << ": " << r.note;
        EXPECT_LT(r.lengthM, 1.10 * grid.lengthM) << ag::plannerName(k);
        std::string why;
        EXPECT_TRUE(collisionFree(p.grid, r.path, why)) << ag::plannerName(k) << ": " << why;
    }
}

TEST(PassageGraph, SightTreesLeadEveryReachedPointToItsNodeInSight) {
    const ThreeRooms t = threeRooms();
    const Planners p = makePlanners(t);
    const ag::PassageGraph &pg = p.voronoi;
    ASSERT_EQ(pg.sightNext.size(), 2 * pg.nodes.size());
    int reached = 0;
    for (size_t slot = 0; slot < pg.sightNext.size(); ++slot) {
        const auto &next = pg.sightNext[slot];
        for (size_t q = 0; q < next.size(); ++q) {
            if (next[q] == ag::PassageGraph::kSightNone) {
                continue;
            }
            ++reached;
            std::vector<Point2> chain{pg.topo.points[q]};
            int32_t v = static_cast<int32_t>(q);
            for (int guard = 0; next[v] >= 0 && guard < 1000; ++guard) {
                v = next[v];
                chain.push_back(pg.topo.points[v]);
            }
            ASSERT_EQ(next[v], ag::PassageGraph::kSightNode) << "slot " << slot << " point " << q;
            chain.push_back(pg.nodes[slot / 2].p);
            std::string why;
            EXPECT_TRUE(collisionFree(p.grid, chain, why)) << why;
            EXPECT_NEAR(pg.sightLength[slot][q], ag::polylineLengthPx(chain), 1e-3);
            EXPECT_LE(pg.sightLength[slot][q], pg.topoFields[slot][q] + pg.portLengthPx[slot] + 1e-3);
        }
    }
    EXPECT_GT(reached, 10);
}

/// Room 0 split by an inner wall (column 30) with a 2-cell gap at rows 10-11 and an opening at the bottom; room 1
/// behind a door at column 45. The Topology Graph goes round by the bottom opening only (as when the Voronoi
/// edge through the gap was pruned for clearance).
ThreeRooms neckRooms() {
    const std::vector<std::string> rows = walledRows(60, 24, [](int c, int r) {
        const bool wall = (c == 30 && r <= 19 && r != 10 && r != 11) || (c == 45 && (r < 8 || r > 14));
        return wall ? '#' : (c <= 45 ? '0' : '1');
    });
    return scene(rows, {door(0, {45.5, 7.5}, {45.5, 14.5}, 0, 1)},
                 {{15.5, 12.0}, {30.5, 21.0}, {40.5, 12.0}, {45.5, 11.0}, {52.5, 11.0}},
                 {{0, 1}, {1, 2}, {2, 3}, {3, 4}});
}

TEST(Plan, VoronoiGoesThroughANeckTheTopologyGraphMisses) {
    // A leg from a query end to a passage, and a same-area query: both would follow the Topology Graph round the
    // bottom (about twice as long); a bounded grid search inside the area finds the way through the gap.
    const ThreeRooms t = neckRooms();
    const Planners p = makePlanners(t);
    ag::PlanWorkspace ws;
    for (const Point2 goal : {Point2{52.5, 11.5}, Point2{33.5, 10.5}}) {
        expectNearGrid(p, PlannerKind::kVoronoi, {27.5, 10.5}, goal, 1.15, ws);
    }
}

/// Two rooms joined by one door, cluttered with seeded blocks, whose Topology Graph only runs round each room's
/// border: most pieces along it are far longer than the grid path, so the length guarantee has work everywhere.
ThreeRooms clutteredRingRooms(unsigned seed) {
    std::mt19937 rng(seed);
    std::vector<std::string> rows = walledRows(80, 40, [](int c, int) { return c == 40 ? '#' : (c < 40 ? '0' : '1'); });
    for (int r = 18; r <= 21; ++r) {
        rows[r][40] = '0';
    }
    for (int k = 0; k < 14; ++k) {
        const int cx = 6 + static_cast<int>(rng() % 68);
        const int cy = 6 + static_cast<int>(rng() % 28);
        const int rad = 1 + static_cast<int>(rng() % 3);
        for (int r = cy - rad; r <= cy + rad; ++r) {
            for (int c = cx - rad; c <= cx + rad; ++c) {
                if (c < 36 || c > 44) {
                    rows[r][c] = '#';
                }
            }
        }
    }
    // Ring vertices 2 px inside each room's walls; the door's vertex joins the two rings.
    std::vector<Point2> v;
    std::vector<std::pair<int32_t, int32_t>> edges;
    for (const auto &[x0, x1] : {std::pair<double, double>{2.5, 37.5}, {42.5, 77.5}}) {
        const auto first = static_cast<int32_t>(v.size());
        v.insert(v.end(), {{x0, 2.5}, {x1, 2.5}, {x1, 37.5}, {x0, 37.5}});
        for (int32_t i = 0; i < 4; ++i) {
            edges.emplace_back(first + i, first + (i + 1) % 4);
        }
    }
    v.push_back({40.5, 19.5});
    edges.emplace_back(1, 8);
    edges.emplace_back(8, 4);
    v[1] = {37.5, 19.5}; // the room-0 ring's right side passes the door
    v[4] = {42.5, 19.5};
    return scene(rows, {door(0, {40.5, 17.5}, {40.5, 22.5}, 0, 1)}, v, edges);
}

/// Both Passage Graph planners find a path from s to g with `params`, without falling back, and it is `path`.
/// Whether `path` is a grid A* path as long as `grid`'s (up to plan.grid_tie_weight: the short-pair search breaks
/// ties towards the goal, so it may take another of the shortest paths): every point a cell centre, one per cell.
bool isGridAStarPath(const std::vector<Point2> &path, const std::vector<Point2> &grid, const ag::PlanParams &params) {
    if (path.size() < 2 || path.front() != grid.front() || path.back() != grid.back()) {
        return false;
    }
    for (size_t i = 0; i < path.size(); ++i) {
        const Point2 q = path[i];
        if (q.x - std::floor(q.x) != 0.5 || q.y - std::floor(q.y) != 0.5 ||
            (i > 0 && std::max(std::abs(q.x - path[i - 1].x), std::abs(q.y - path[i - 1].y)) != 1.0)) {
            return false;
        }
    }
    const double len = ag::polylineLengthPx(path);
    const double ref = ag::polylineLengthPx(grid);
    return len >= ref - 1e-9 && len <= params.gridTieWeight * ref + 1e-9;
}

void expectGraphPlannersReturnThePath(const Planners &p, Point2 s, Point2 g, const ag::PlanParams &params,
                                      ag::PlanWorkspace &ws, const std::vector<Point2> &path) {
    for (const PlannerKind k : {PlannerKind::kAStar, PlannerKind::kVoronoi}) {
        const ag::PassageGraph *pg = k == PlannerKind::kAStar ? &p.astar : &p.voronoi;
        const ag::PlanResult r = ag::planPath(k, p.grid, pg, s, g, params, ws);
        ASSERT_TRUE(r.found) << ag::plannerName(k);
        EXPECT_TRUE(isGridAStarPath(r.path, path, params)) << ag::plannerName(k);
        EXPECT_FALSE(r.fallback) << ag::plannerName(k);
    }
}

TEST(Plan, ShortPairsAreGridAStarWithinTheirCellBudget) {
    // Ends 1 m apart across the door of rooms 0 and 1: plan.short_query_m (1.5 m) makes both Passage Graph planners
    // try grid A* within plan.short_query_cells first, so they return grid A*'s path; with 0 cells they plan
    // through the Passage Graph (and the voronoi path is shortened, so it differs).
    const ThreeRooms t = threeRooms();
    const Planners p = makePlanners(t);
    ag::PlanParams params;
    ag::PlanWorkspace ws;
    const Point2 s{18.5, 11.5};
    const Point2 g{22.5, 12.5};
    const ag::PlanResult grid = ag::planPath(PlannerKind::kGrid, p.grid, nullptr, s, g, params, ws);
    ASSERT_TRUE(grid.found);
    expectGraphPlannersReturnThePath(p, s, g, params, ws, grid.path);
    params.shortQueryCells = 0;
    const ag::PlanResult v = ag::planPath(PlannerKind::kVoronoi, p.grid, &p.voronoi, s, g, params, ws);
    ASSERT_TRUE(v.found);
    EXPECT_FALSE(isGridAStarPath(v.path, grid.path, params));
    params.shortQueryCells = 1024;
    params.shortQueryM = 0.1;
    EXPECT_FALSE(isGridAStarPath(ag::planPath(PlannerKind::kVoronoi, p.grid, &p.voronoi, s, g, params, ws).path,
                                 grid.path, params));
}

TEST(Plan, ShortPairsReachThreeMetres) {
    // Ends 1.6 m apart on either side of the wall between rooms 0 and 1 (not in sight), whose grid path through the
    // door is about 1.1 times that: within plan.short_query_m (3 m), so both Passage Graph planners return grid
    // A*'s path (issue 14: short pairs 1.5-3 m apart were slower than grid A* on hospital). With the former 1.5 m
    // voronoi plans its own (shortened) path.
    const ThreeRooms t = threeRooms();
    const Planners p = makePlanners(t);
    ag::PlanParams params;
    ag::PlanWorkspace ws;
    const Point2 s{4.5, 20.5};
    const Point2 g{36.5, 20.5};
    const ag::PlanResult grid = ag::planPath(PlannerKind::kGrid, p.grid, nullptr, s, g, params, ws);
    ASSERT_TRUE(grid.found);
    ASSERT_GT(ag::dist(s, g) * p.grid.meta.resolutionM, 1.5);
    ASSERT_LE(ag::dist(s, g) * p.grid.meta.resolutionM, params.shortQueryM);
    expectGraphPlannersReturnThePath(p, s, g, params, ws, grid.path);
    params.shortQueryM = 1.5;
    EXPECT_FALSE(isGridAStarPath(ag::planPath(PlannerKind::kVoronoi, p.grid, &p.voronoi, s, g, params, ws).path,
                                 grid.path, params));
}

/// Two rooms open to each other along one wide door (rows 1-22 of column 30) with a pillar in it (rows 5-9); the
/// door's node is at row 12.
ThreeRooms pillarDoorScene() {
    std::vector<std::string> rows = walledRows(60, 24, [](int c, int) { return c < 30 ? '0' : '1'; });
    for (int r = 5; r <= 9; ++r) {
        rows[static_cast<size_t>(r)][30] = '#';
    }
    return scene(rows, {door(0, {30.5, 1.0}, {30.5, 23.0}, 0, 1)}, {{10.5, 12.0}, {30.5, 12.0}, {50.5, 12.0}},
                 {{0, 1}, {1, 2}});
}

TEST(Plan, VoronoiCrossingRepairFindsTheCrossingAwayFromTheNode) {
    // Two rooms open to each other along one wide door (rows 1-22 of column 30) with a pillar in it (rows 5-9):
    // from just left of the door's top to just right of it the route crosses at the door's node (row 12), below
    // the pillar, while grid A* passes above it. plan.voronoi_cross_replan_m re-plans the crossing on the grid.
    const ThreeRooms t = pillarDoorScene();
    ag::PlanParams params;        // the crossing repair is on by default (plan.voronoi_cross_replan_m = 1.5)
    params.shortQueryCells = 0;   // not the short-pair grid A*: the Passage Graph's route
    params.straightPairs = false; // the ends see each other
    Planners p;
    p.grid = ag::buildPlanGrid(t.map.grid, t.map.labels, t.map.areaCount, 0.0);
    p.voronoi = ag::buildPassageGraph(PlannerKind::kVoronoi, p.grid, t.areas, t.topo, 3.0, {}, params);
    ag::PlanWorkspace ws;
    const Point2 s{27.5, 3.5};
    const Point2 g{33.5, 3.5};
    const ag::PlanResult grid = ag::planPath(PlannerKind::kGrid, p.grid, nullptr, s, g, params, ws);
    ASSERT_TRUE(grid.found);
    const ag::PlanResult repaired = ag::planPath(PlannerKind::kVoronoi, p.grid, &p.voronoi, s, g, params, ws);
    params.voronoiCrossReplanM = 0.0;
    const ag::PlanResult atNode = ag::planPath(PlannerKind::kVoronoi, p.grid, &p.voronoi, s, g, params, ws);
    ASSERT_TRUE(repaired.found && atNode.found);
    std::string why;
    EXPECT_TRUE(collisionFree(p.grid, repaired.path, why)) << why;
    EXPECT_GT(atNode.lengthM, 1.5 * grid.lengthM) << "without the repair the path crosses below the pillar";
    EXPECT_LE(repaired.lengthM, params.maxDetour * grid.lengthM) << "the repaired crossing passes above the pillar";
}

TEST(Plan, PairInSightIsTheStraightSegment) {
    // Two rooms open to each other along one wide door (column 30): ends that see each other through it get the
    // straight segment from both planners (plan.straight_pairs), not the route through the door's node.
    const ThreeRooms t = pillarDoorScene();
    ag::PlanParams params;
    params.shortQueryCells = 0;
    Planners p;
    p.grid = ag::buildPlanGrid(t.map.grid, t.map.labels, t.map.areaCount, 0.0);
    p.voronoi = ag::buildPassageGraph(PlannerKind::kVoronoi, p.grid, t.areas, t.topo, 3.0, {}, params);
    p.astar = ag::buildPassageGraph(PlannerKind::kAStar, p.grid, t.areas, t.topo, 3.0, {}, params);
    ag::PlanWorkspace ws;
    const Point2 s{26.5, 14.5};
    const Point2 g{40.5, 16.5};
    const ag::PlanResult grid = ag::planPath(PlannerKind::kGrid, p.grid, nullptr, s, g, params, ws);
    ASSERT_TRUE(grid.found);
    for (const PlannerKind k : {PlannerKind::kAStar, PlannerKind::kVoronoi}) {
        const ag::PassageGraph *pg = k == PlannerKind::kAStar ? &p.astar : &p.voronoi;
        const ag::PlanResult r = ag::planPath(k, p.grid, pg, s, g, params, ws);
        ASSERT_TRUE(r.found) << ag::plannerName(k);
        EXPECT_EQ(r.path, (std::vector<Point2>{s, g})) << ag::plannerName(k);
        EXPECT_LE(r.lengthM, grid.lengthM) << ag::plannerName(k);
        std::string why;
        EXPECT_TRUE(collisionFree(p.grid, r.path, why)) << why;
        EXPECT_EQ(r.areas, (std::vector<int32_t>{0, 1})) << ag::plannerName(k);
    }
    params.straightPairs = false;
    const ag::PlanResult viaNode = ag::planPath(PlannerKind::kAStar, p.grid, &p.astar, s, g, params, ws);
    ASSERT_TRUE(viaNode.found);
    EXPECT_GT(viaNode.path.size(), 2U) << "without the rule astar plans a grid path";
    // Ends behind the pillar do not see each other: the rule does not apply.
    params.straightPairs = true;
    const Point2 hidden{29.5, 7.5};
    const Point2 behind{31.5, 7.5};
    const ag::PlanResult r = ag::planPath(PlannerKind::kAStar, p.grid, &p.astar, hidden, behind, params, ws);
    ASSERT_TRUE(r.found);
    EXPECT_GT(r.path.size(), 2U);
}

TEST(Plan, VoronoiPiecesKeepTheLengthGuaranteeOnRandomPairs) {
    // The guarantee (PlanParams::maxDetour): every Passage Graph edge, and every piece of a path inside one area
    // (a same-area path, a leg from a query end to the door), is at most maxDetour x the grid distance between its
    // ends inside that area. With one door every route crosses it, so a cross-area path is at most maxDetour x
    // (grid distance start -> door inside area 0 + door -> goal inside area 1).
    for (const unsigned seed : {3u, 4u}) {
        const ThreeRooms t = clutteredRingRooms(seed);
        for (const double maxDetour : {1.0, 1.05, 1.3}) {
            ag::PlanParams params;
            params.maxDetour = maxDetour;
            params.refineCells = 1 << 20;
            Planners p;
            p.grid = ag::buildPlanGrid(t.map.grid, t.map.labels, t.map.areaCount, 0.0);
            p.voronoi = ag::buildPassageGraph(PlannerKind::kVoronoi, p.grid, t.areas, t.topo, 3.0, {}, params);
            ag::PlanWorkspace ws;
            const double res = p.grid.meta.resolutionM;
            // Grid distance [px] inside `area` (the target cell may lie outside it, as a door's cell may).
            auto inside = [&](int32_t from, int32_t to, int32_t area) {
                std::vector<int32_t> cells;
                const bool ok = ag::plan_detail::gridPath(
                    p.grid, from, to, ws, [&](int32_t u) { return p.grid.labels[u] == area; }, cells);
                return ok ? static_cast<double>(ws.g[to]) : std::numeric_limits<double>::infinity();
            };
            const ag::PassageNode &door = p.voronoi.nodes.at(0);
            ASSERT_GE(door.cell, 0);
            std::mt19937 rng(seed * 100 + static_cast<unsigned>(maxDetour * 100));
            std::vector<int32_t> cells;
            for (int32_t i = 0; i < static_cast<int32_t>(p.grid.traversable.size()); ++i) {
                if (p.grid.traversable[i] != 0 && p.grid.labels[i] >= 0) {
                    cells.push_back(i);
                }
            }
            int checked = 0;
            int bent = 0;
            for (int q = 0; q < 150; ++q) {
                const int32_t a = cells[rng() % cells.size()];
                const int32_t b = cells[rng() % cells.size()];
                const int32_t la = p.grid.labels[a];
                const int32_t lb = p.grid.labels[b];
                const double bound =
                    la == lb ? inside(a, b, la)
                             : inside(a, door.cell, la) + inside(b, door.cell, lb); // from the goal to the door
                if (!std::isfinite(bound)) {
                    continue; // a pocket the clutter closed off inside its room
                }
                const Point2 s = ag::plan_detail::cellCentre(p.grid, a);
                const Point2 g = ag::plan_detail::cellCentre(p.grid, b);
                const ag::PlanResult r = ag::planPath(PlannerKind::kVoronoi, p.grid, &p.voronoi, s, g, params, ws);
                ASSERT_TRUE(r.found) << "pair " << q;
                std::string why;
                ASSERT_TRUE(collisionFree(p.grid, r.path, why)) << "pair " << q << ": " << why;
                EXPECT_LE(r.lengthM / res, maxDetour * bound + 1e-3)
                    << "seed " << seed << " max_detour " << maxDetour << " pair " << q << " (" << s.x << "," << s.y
                    << ") -> (" << g.x << "," << g.y << ")";
                ++checked;
                bent += ag::dist(s, g) * 1.05 < bound ? 1 : 0;
            }
            EXPECT_GT(checked, 100);
            EXPECT_GT(bent, 20) << "the clutter should bend many grid paths";
            for (const ag::PassageEdge &e : p.voronoi.edges) {
                EXPECT_LE(e.lengthM / res,
                          maxDetour * inside(p.voronoi.nodes[e.a].cell, p.voronoi.nodes[e.b].cell, e.area) + 1e-3);
            }
        }
    }
}

/// Room 1 in the top of `rows` (room 0): columns c0..c1 from row 1 down to its bottom wall at row `bottom`, its
/// side walls at c0 and c1 open in rows 8..11, so room 0 is a U round it.
void carveRoomInAU(std::vector<std::string> &rows, int c0, int c1, int bottom) {
    for (int r = 1; r <= bottom; ++r) {
        for (int c = c0; c <= c1; ++c) {
            const bool wall = (c == c0 || c == c1) && !(r >= 8 && r <= 11);
            rows[r][c] = wall ? '#' : '1';
        }
    }
    for (int c = c0; c <= c1; ++c) {
        rows[bottom][c] = '#';
    }
}

TEST(Plan, SameAreaQueryTakesARouteOutAndBackWhenShorter) {
    // Room 0 is a U round a block whose middle is room 1 with a door on each side: from one arm of the U to the
    // other, crossing room 1 is far shorter than staying in room 0.
    std::vector<std::string> rows = walledRows(40, 30, [](int, int) { return '0'; });
    carveRoomInAU(rows, 10, 29, 20);
    const ThreeRooms t =
        scene(rows, {door(0, {10.5, 7.5}, {10.5, 12.5}, 0, 1), door(1, {29.5, 7.5}, {29.5, 12.5}, 0, 1)},
              {{5.5, 10.0}, {10.5, 10.0}, {20.0, 10.0}, {29.5, 10.0}, {34.5, 10.0}, {5.5, 24.5}, {34.5, 24.5}},
              {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {0, 5}, {5, 6}, {6, 4}});
    const Planners p = makePlanners(t);
    ag::PlanWorkspace ws;
    const Point2 s{4.5, 9.5};
    const Point2 g{35.5, 9.5};
    ASSERT_EQ(p.grid.labels[p.grid.index(4, 9)], 0);
    ASSERT_EQ(p.grid.labels[p.grid.index(35, 9)], 0);
    for (const PlannerKind k : {PlannerKind::kAStar, PlannerKind::kVoronoi}) {
        const ag::PlanResult r = expectNearGrid(p, k, s, g, 1.1, ws);
        EXPECT_NE(std::find(r.areas.begin(), r.areas.end(), 1), r.areas.end()) << ag::plannerName(k);
    }
}

TEST(Plan, SameAreaSearchStopsAtTheRouteOutAndBack) {
    // The U of SameAreaQueryTakesARouteOutAndBackWhenShorter, longer (its way round inside room 0 is about 3 times
    // the way through room 1). With plan.same_area_route_bound the route through room 1 is found first and the
    // search inside room 0 stops at its length: the same paths, fewer grid cells settled, for both planners.
    std::vector<std::string> rows = walledRows(60, 60, [](int, int) { return '0'; });
    carveRoomInAU(rows, 10, 49, 50);
    const ThreeRooms t =
        scene(rows, {door(0, {10.5, 7.5}, {10.5, 12.5}, 0, 1), door(1, {49.5, 7.5}, {49.5, 12.5}, 0, 1)},
              {{5.5, 10.0}, {10.5, 10.0}, {30.0, 10.0}, {49.5, 10.0}, {54.5, 10.0}, {5.5, 55.5}, {54.5, 55.5}},
              {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {0, 5}, {5, 6}, {6, 4}});
    const Planners p = makePlanners(t);
    const Point2 s{4.5, 5.5};
    const Point2 g{55.5, 5.5};
    ASSERT_EQ(p.grid.labels[p.grid.index(4, 5)], 0);
    ASSERT_EQ(p.grid.labels[p.grid.index(55, 5)], 0);
    ag::PlanParams on;
    on.shortQueryCells = 0;
    ag::PlanParams off = on;
    off.sameAreaRouteBound = false;
    for (const PlannerKind k : {PlannerKind::kAStar, PlannerKind::kVoronoi}) {
        ag::PlanWorkspace wsOn;
        ag::PlanWorkspace wsOff;
        const ag::PlanResult a = plan(p, k, s, g, wsOn, on);
        const ag::PlanResult b = plan(p, k, s, g, wsOff, off);
        ASSERT_TRUE(a.found && b.found) << ag::plannerName(k);
        EXPECT_FALSE(a.fallback) << ag::plannerName(k) << ": " << a.note;
        EXPECT_NEAR(a.lengthM, b.lengthM, 1e-9) << ag::plannerName(k);
        EXPECT_NE(std::find(a.areas.begin(), a.areas.end(), 1), a.areas.end()) << ag::plannerName(k);
        EXPECT_LT(wsOn.gridSettled, wsOff.gridSettled) << ag::plannerName(k);
        std::string why;
        EXPECT_TRUE(collisionFree(p.grid, a.path, why)) << ag::plannerName(k) << ": " << why;
    }
}

TEST(Plan, SameAreaPairIsHeldToTheGridDistanceOnTheWholeMap) {
    // Room 0 is a U round room 1, which it touches through two gaps without any passage (a crack the Area Graph
    // did not make a passage of). From one arm of the U to the other (4 m apart, beyond plan.short_query_m), grid
    // A* goes through room 1; a path inside room 0 goes round it, about 1.6 times as long. The same-area check is
    // against the grid distance on the whole map (plan.max_detour), so both Passage Graph planners take the way
    // through room 1.
    std::vector<std::string> rows = walledRows(100, 50, [](int, int) { return '0'; });
    carveRoomInAU(rows, 20, 79, 30);
    ThreeRooms t = scene(rows, {}, {{10.5, 10.0}, {10.5, 40.5}, {89.5, 40.5}, {89.5, 10.0}}, {{0, 1}, {1, 2}, {2, 3}});
    t.areas.passages.clear(); // no contact passages either: the gaps are cracks
    const Planners p = makePlanners(t);
    ag::PlanWorkspace ws;
    const Point2 s{10.5, 9.5};
    const Point2 g{89.5, 9.5};
    for (const PlannerKind k : {PlannerKind::kAStar, PlannerKind::kVoronoi}) {
        const ag::PlanResult r = expectNearGrid(p, k, s, g, ag::PlanParams{}.maxDetour, ws);
        EXPECT_NE(std::find(r.areas.begin(), r.areas.end(), 1), r.areas.end()) << ag::plannerName(k);
    }
}

TEST(PassageGraph, AnAreaLeaksWhereItTouchesAnotherAwayFromItsPassages) {
    // threeRooms: room 0 touches the free pocket without area in its corner (a way out that is no passage); rooms
    // 1 and 2 touch the others only at their doors. The U round room 1 without passages (the gaps are cracks):
    // both leak. plan.leak_cover_px < 0: every area leaks.
    const Planners p = makePlanners(threeRooms());
    for (const ag::PassageGraph *pg : {&p.astar, &p.voronoi}) {
        ASSERT_EQ(pg->areaLeaks.size(), 3U);
        EXPECT_TRUE(ag::areaLeaks(*pg, 0));
        EXPECT_FALSE(ag::areaLeaks(*pg, 1));
        EXPECT_FALSE(ag::areaLeaks(*pg, 2));
    }
    std::vector<std::string> rows = walledRows(100, 50, [](int, int) { return '0'; });
    carveRoomInAU(rows, 20, 79, 30);
    ThreeRooms u = scene(rows, {}, {{10.5, 10.0}, {10.5, 40.5}, {89.5, 40.5}, {89.5, 10.0}}, {{0, 1}, {1, 2}, {2, 3}});
    u.areas.passages.clear();
    const Planners q = makePlanners(u);
    EXPECT_TRUE(ag::areaLeaks(q.voronoi, 0));
    EXPECT_TRUE(ag::areaLeaks(q.voronoi, 1));
    ag::PlanParams all;
    all.leakCoverPx = -1.0;
    const ThreeRooms t = threeRooms();
    const ag::PassageGraph pg = ag::buildPassageGraph(PlannerKind::kVoronoi, p.grid, t.areas, t.topo, 3.0, {}, all);
    EXPECT_TRUE(ag::areaLeaks(pg, 1));
    EXPECT_TRUE(ag::areaLeaks(pg, 2));
}

TEST(Plan, CrossingWindowsSpanAtMostTheirLimit) {
    // A straight path along which a route crosses a passage every 4 px; with a reach of 3 px every window overlaps
    // the next. Without a limit they are one window over the whole path; with plan.cross_window_max_m (here 10
    // px) they are several, each at most 10 px long, meeting halfway between two crossings, covering the path.
    ag::PassageGraph pg;
    std::vector<Point2> mid;
    std::vector<double> pos;
    std::vector<ag::plan_detail::RouteStep> route;
    for (int i = 0; i <= 40; ++i) {
        mid.push_back({static_cast<double>(i), 0.0});
        pos.push_back(static_cast<double>(i));
    }
    for (int k = 1; k <= 9; ++k) {
        ag::PassageNode n;
        n.areaA = k - 1;
        n.areaB = k;
        n.p = {4.0 * k, 0.0};
        route.push_back({static_cast<int32_t>(pg.nodes.size()), -1});
        pg.nodes.push_back(n);
    }
    const auto one = ag::plan_detail::crossingWindows(pg, route, mid, pos, 3.0, 0.0);
    ASSERT_EQ(one.size(), 1U);
    EXPECT_DOUBLE_EQ(one[0].a, 1.0);
    EXPECT_DOUBLE_EQ(one[0].b, 39.0);
    EXPECT_EQ(one[0].areas.size(), 10U);
    const auto capped = ag::plan_detail::crossingWindows(pg, route, mid, pos, 3.0, 10.0);
    ASSERT_GT(capped.size(), 2U);
    EXPECT_DOUBLE_EQ(capped.front().a, 1.0);
    EXPECT_DOUBLE_EQ(capped.back().b, 39.0);
    for (size_t i = 0; i < capped.size(); ++i) {
        EXPECT_LE(capped[i].b - capped[i].a, 10.0 + 1e-9) << i;
        if (i > 0) {
            EXPECT_DOUBLE_EQ(capped[i].a, capped[i - 1].b) << i;
            EXPECT_EQ(std::fmod(capped[i].a, 4.0), 2.0) << i; // halfway between two crossings
        }
    }
}

TEST(Plan, ShortPairsGiveUpBeyondTheirDetour) {
    // ShortPairsReachThreeMetres' pair, whose grid path through the door is about 1.1 times the ends' distance:
    // within plan.short_query_detour (4) both Passage Graph planners return grid A*'s path; with a detour of 1.05
    // the short-pair grid A* stops before it reaches the goal, and voronoi plans its own (shortened) path.
    const ThreeRooms t = threeRooms();
    const Planners p = makePlanners(t);
    ag::PlanParams params;
    ag::PlanWorkspace ws;
    const Point2 s{4.5, 20.5};
    const Point2 g{36.5, 20.5};
    const ag::PlanResult grid = ag::planPath(PlannerKind::kGrid, p.grid, nullptr, s, g, params, ws);
    ASSERT_TRUE(grid.found);
    expectGraphPlannersReturnThePath(p, s, g, params, ws, grid.path);
    params.shortQueryDetour = 1.05;
    const ag::PlanResult v = ag::planPath(PlannerKind::kVoronoi, p.grid, &p.voronoi, s, g, params, ws);
    ASSERT_TRUE(v.found);
    EXPECT_FALSE(isGridAStarPath(v.path, grid.path, params));
}

TEST(Plan, ShortPairSearchBreaksTiesTowardsTheGoal) {
    // An open room with a pillar between the ends (not in sight, 1.9 m apart): the short-pair grid A* with
    // plan.grid_tie_weight follows one shortest path and settles a few cells per cell of it; plain A* (weight 1,
    // as the grid planner) settles the parallelogram of shortest paths round the pillar.
    std::vector<std::string> rows = walledRows(60, 40, [](int, int) { return '0'; });
    for (int r = 17; r <= 22; ++r) {
        rows[static_cast<size_t>(r)][30] = '#';
    }
    const ThreeRooms t = scene(rows, {}, {{10.5, 5.0}, {50.5, 5.0}}, {{0, 1}});
    const Planners p = makePlanners(t);
    ag::PlanWorkspace ws;
    ag::PlanParams params;
    const Point2 s{12.5, 28.5};
    const Point2 g{47.5, 12.5};
    auto settled = [&] {
        size_t n = 0;
        for (const uint32_t c : ws.closed) {
            n += c == ws.stamp ? 1 : 0;
        }
        return n;
    };
    const ag::PlanResult tied = ag::planPath(PlannerKind::kVoronoi, p.grid, &p.voronoi, s, g, params, ws);
    ASSERT_TRUE(tied.found);
    ASSERT_FALSE(ag::segmentTraversable(p.grid, s, g));
    const size_t withTies = settled();
    params.gridTieWeight = 1.0;
    ASSERT_TRUE(ag::planPath(PlannerKind::kVoronoi, p.grid, &p.voronoi, s, g, params, ws).found);
    const size_t plain = settled();
    EXPECT_LT(withTies, 4 * static_cast<size_t>(tied.lengthM / p.grid.meta.resolutionM));
    EXPECT_GT(plain, 3 * withTies);
}

TEST(ShortenPath, PullsAroundACornerAndKeepsClearance) {
    // L-shaped corridor 9 cells wide; the raw path follows its centre line.
    const std::vector<std::string> rows =
        walledRows(40, 40, [](int c, int r) { return (c <= 9 || r >= 29) ? '.' : '#'; });
    const TinyMap m = fromAscii(rows);
    const ag::PlanGrid g = ag::buildPlanGrid(m.grid, m.labels, 0, 0.0);
    std::vector<Point2> raw = line({5.5, 1.5}, {5.5, 33.5});
    const auto leg = line({5.5, 33.5}, {37.5, 33.5});
    raw.insert(raw.end(), leg.begin() + 1, leg.end());
    const double minClear = 3.0;
    const auto s = ag::shortenPath(g, raw, minClear);
    EXPECT_EQ(s.front(), raw.front());
    EXPECT_EQ(s.back(), raw.back());
    EXPECT_LT(s.size(), 8u);
    // The taut path around the inner corner at clearance 3 is about 58.5 px; the raw centre line is 64 px.
    EXPECT_LT(ag::polylineLengthPx(s), 62.5);
    std::string why;
    EXPECT_TRUE(collisionFree(g, s, why)) << why;
    // Sampled points keep the clearance asked for, except next to the two ends, which touch a wall (clearance 1)
    // and may leave it on a ramp of 0.5 px clearance per px.
    for (size_t i = 0; i + 1 < s.size(); ++i) {
        for (int k = 0; k <= 100; ++k) {
            const double f = k / 100.0;
            const Point2 q{s[i].x + f * (s[i + 1].x - s[i].x), s[i].y + f * (s[i + 1].y - s[i].y)};
            if (ag::dist(q, raw.front()) < 5.0 || ag::dist(q, raw.back()) < 5.0) {
                continue;
            }
            const int32_t idx = g.index(static_cast<int>(q.x), static_cast<int>(q.y));
            EXPECT_GE(g.clearancePx[idx], minClear - 1e-6) << q.x << "," << q.y;
        }
    }
    // Without a clearance demand the path may go closer to the inner corner: it is shorter still.
    const auto tight = ag::shortenPath(g, raw, 0.0);
    EXPECT_LE(ag::polylineLengthPx(tight), ag::polylineLengthPx(s) + 1e-9);
}

TEST(PlannerKind, NamesRoundTripAndUnknownIsAUsageError) {
    for (const PlannerKind k : {PlannerKind::kGrid, PlannerKind::kAStar, PlannerKind::kVoronoi}) {
        EXPECT_EQ(ag::parsePlannerKind(ag::plannerName(k)), k);
    }
    EXPECT_THROW(ag::parsePlannerKind("dijkstra"), ag::UsageError);
}

} // namespace
