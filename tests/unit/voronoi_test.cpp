#include "ag/preprocess.hpp"
#include "ag/voronoi.hpp"
#include "floorplan.hpp"

#include <CGAL/Alpha_shape_2.h>
#include <CGAL/Alpha_shape_face_base_2.h>
#include <CGAL/Alpha_shape_vertex_base_2.h>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <algorithm>
#include <array>
#include <gtest/gtest.h>
#include <map>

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

// The mesh reads its alpha filtration off the Delaunay triangulation directly; CGAL::Alpha_shape_2 (GENERAL mode)
// is the reference: every face enters the alpha complex at the same value, and every Gabriel edge at the same
// value (attached edges have none).
TEST(Voronoi, MeshAlphaFiltrationEqualsCgalAlphaShape) {
    test::FloorPlan p(6.0, 4.0);
    p.wall(3.0, 0, 3.1, 4.0).open(3.0, 1.0, 3.1, 1.9).wall(1.0, 1.0, 1.35, 1.2).wall(4.2, 2.5, 4.3, 3.3);
    p.wall(0.4, 3.0, 0.45, 3.05).wall(5.0, 0.7, 5.6, 0.75); // a speck and a thin slanted-free bar
    const DelaunayMesh m = buildDelaunay(p.g, 1e9);
    ASSERT_GT(m.faces.size(), 100U);

    using K = CGAL::Exact_predicates_inexact_constructions_kernel;
    using Vb = CGAL::Alpha_shape_vertex_base_2<K, CGAL::Triangulation_vertex_base_with_info_2<int32_t, K>>;
    using Fb = CGAL::Alpha_shape_face_base_2<K, CGAL::Triangulation_face_base_with_info_2<int32_t, K>>;
    using Dt = CGAL::Delaunay_triangulation_2<K, CGAL::Triangulation_data_structure_2<Vb, Fb>>;
    using Alpha = CGAL::Alpha_shape_2<Dt>;
    std::vector<std::pair<K::Point_2, int32_t>> pts;
    for (size_t i = 0; i < m.sites.size(); ++i) {
        pts.emplace_back(K::Point_2(m.sites[i].x, m.sites[i].y), static_cast<int32_t>(i));
    }
    Dt dt;
    dt.insert(pts.begin(), pts.end());
    const Alpha as(dt, 0, Alpha::GENERAL);
    using Key = std::array<int32_t, 3>;
    auto key = [](int32_t a, int32_t b, int32_t c) {
        Key k{a, b, c};
        std::sort(k.begin(), k.end());
        return k;
    };
    std::map<Key, double> faceAlpha;
    std::map<std::pair<int32_t, int32_t>, double> gabrielAlpha;
    for (auto f = as.finite_faces_begin(); f != as.finite_faces_end(); ++f) {
        faceAlpha[key(f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info())] = f->get_alpha();
        for (int i = 0; i < 3; ++i) {
            const auto ranges = f->get_ranges(i);
            const int32_t a = f->vertex((i + 1) % 3)->info();
            const int32_t b = f->vertex((i + 2) % 3)->info();
            gabrielAlpha[{std::min(a, b), std::max(a, b)}] = ranges.first;
        }
    }
    ASSERT_EQ(faceAlpha.size(), m.faces.size());
    int gabriel = 0;
    for (const auto &f : m.faces) {
        const auto it = faceAlpha.find(key(f.v[0], f.v[1], f.v[2]));
        ASSERT_NE(it, faceAlpha.end());
        EXPECT_DOUBLE_EQ(f.alpha, it->second);
        for (int i = 0; i < 3; ++i) {
            const int32_t a = f.v[(i + 1) % 3];
            const int32_t b = f.v[(i + 2) % 3];
            const double ref = gabrielAlpha.at({std::min(a, b), std::max(a, b)});
            if (f.edgeAlphaMin[i] >= 0) {
                ++gabriel;
                EXPECT_NEAR(f.edgeAlphaMin[i], ref, 1e-9 * std::max(1.0, ref));
            } else {
                EXPECT_LT(ref, 0) << "CGAL has a Gabriel edge the mesh calls attached";
            }
        }
    }
    EXPECT_GT(gabriel, 100);
}

} // namespace
} // namespace ag
