#include "ag/preprocess.hpp"
#include "ag/voronoi.hpp"
#include "floorplan.hpp"

#include <gtest/gtest.h>

namespace ag {
namespace {

VoronoiResult topo(const OccupancyGrid &g, VoronoiParams p = {}) {
    return buildTopology(preprocess(g, PreprocessParams{}, true), p);
}

TEST(Voronoi, AllOccupiedGivesEmptyGraph) {
    test::FloorPlan p(2.0, 2.0);
    p.wall(0, 0, 2.0, 2.0);
    const VoronoiResult v = topo(p.g);
    EXPECT_TRUE(v.graph.edges.empty());
    EXPECT_TRUE(v.graph.vertices.empty());
}

TEST(Voronoi, SingleCellMapDoesNotCrash) {
    OccupancyGrid g;
    g.meta.width = g.meta.height = 1;
    g.cells = {Cell::kFree};
    g.grey = {254};
    const VoronoiResult v = topo(g);
    EXPECT_TRUE(v.graph.edges.empty());
}

TEST(Voronoi, CorridorSkeletonRunsAlongTheMiddleWithHalfWidthClearance) {
    test::FloorPlan p(10.0, 2.0); // 2 m wide: clearance 1 m = 20 px in the middle
    const VoronoiResult v = topo(p.g);
    ASSERT_FALSE(v.graph.edges.empty());
    const double midY = p.g.meta.height / 2.0;
    int checked = 0;
    for (const TopoEdge &e : v.graph.edges) {
        for (size_t k = 0; k < e.polyline.size(); ++k) {
            const Point2 q = e.polyline[k];
            if (q.x > 40 && q.x < p.g.meta.width - 40) { // away from the end caps
                EXPECT_NEAR(q.y, midY, 1.5);
                EXPECT_NEAR(e.clearancePx[k], 19.0, 1.5);
                ++checked;
            }
        }
    }
    EXPECT_GT(checked, 10);
}

TEST(Voronoi, EveryKeptEdgeHasTheRequiredClearance) {
    VoronoiParams vp;
    vp.clearanceM = 0.3;                                   // 6 px
    const VoronoiResult v = topo(test::twoRooms(0.5), vp); // door half width 5 px < 6 px
    for (const TopoEdge &e : v.graph.edges) {
        for (size_t k = 1; k + 1 < e.polyline.size(); ++k) {
            EXPECT_GE(e.clearancePx[k], 6.0 - 1e-6);
        }
    }
    // The door is too narrow: no edge crosses the wall at x = 4 m (80..82 px).
    for (const TopoEdge &e : v.graph.edges) {
        bool left = false;
        bool right = false;
        for (const Point2 &q : e.polyline) {
            left = left || q.x < 80;
            right = right || q.x > 82;
        }
        EXPECT_FALSE(left && right);
    }
}

TEST(Voronoi, ShortDeadEndsAreRemovedAndDegreeTwoVerticesJoined) {
    VoronoiParams keep;
    keep.deadEndRounds = 0;
    const VoronoiResult raw = topo(test::twoRooms(), keep);
    VoronoiParams prune;
    prune.deadEndMaxLengthM = 5.0; // the corner branches of a 4 m room are ~2.5 m long
    const VoronoiResult pruned = topo(test::twoRooms(), prune);
    EXPECT_GT(pruned.stats.deadEndsRemoved, 0);
    EXPECT_LT(pruned.graph.edges.size(), raw.graph.edges.size());
    // No vertex of degree 2 remains (they are joined into their edges), except on pure cycles.
    std::vector<int> deg(pruned.graph.vertices.size(), 0);
    for (const TopoEdge &e : pruned.graph.edges) {
        ++deg[e.a];
        ++deg[e.b];
    }
    for (size_t i = 0; i < deg.size(); ++i) {
        EXPECT_NE(deg[i], 2) << "vertex " << i;
    }
}

TEST(Voronoi, BoundaryOutlinesTheMappedRegion) {
    const VoronoiResult v = topo(test::twoRooms());
    ASSERT_FALSE(v.boundary.empty());
    double minX = 1e9;
    double maxX = -1e9;
    for (const Point2 &q : v.boundary.front()) {
        minX = std::min(minX, q.x);
        maxX = std::max(maxX, q.x);
    }
    EXPECT_LT(minX, 3.0);
    EXPECT_GT(maxX, 158.0);
}

} // namespace
} // namespace ag
