// validPolygons (src/core/polygon_valid.cpp, issue 16): pinched and self-crossing outlines become valid
// MultiPolygons of the same area; valid ones pass unchanged. Checked with GEOS's own validity test.
#include "core/polygon_valid.hpp"

#include <algorithm>
#include <cmath>
#include <geos_c.h>
#include <gtest/gtest.h>
#include <string>
#include <vector>

namespace ag {
namespace {

double ringArea(const Ring &r) {
    double s = 0.0;
    for (size_t i = 0; i < r.size(); ++i) {
        const Point2 &p = r[i];
        const Point2 &q = r[(i + 1) % r.size()];
        s += p.x * q.y - q.x * p.y;
    }
    return 0.5 * s;
}

double totalArea(const std::vector<Polygon> &polys) {
    double a = 0.0;
    for (const Polygon &p : polys) {
        a += std::abs(ringArea(p.outer));
        for (const Ring &h : p.holes) {
            a -= std::abs(ringArea(h));
        }
    }
    return a;
}

/// GEOS's verdict on the polygons as one MultiPolygon: "" when valid, else its reason.
std::string geosInvalidReason(const std::vector<Polygon> &polys) {
    GEOSContextHandle_t ctx = GEOS_init_r();
    auto ring = [&](const Ring &r) {
        GEOSCoordSequence *seq = GEOSCoordSeq_create_r(ctx, static_cast<unsigned>(r.size() + 1), 2);
        for (size_t i = 0; i <= r.size(); ++i) {
            GEOSCoordSeq_setXY_r(ctx, seq, static_cast<unsigned>(i), r[i % r.size()].x, r[i % r.size()].y);
        }
        return GEOSGeom_createLinearRing_r(ctx, seq);
    };
    std::vector<GEOSGeometry *> parts;
    for (const Polygon &p : polys) {
        std::vector<GEOSGeometry *> holes;
        for (const Ring &h : p.holes) {
            holes.push_back(ring(h));
        }
        parts.push_back(
            GEOSGeom_createPolygon_r(ctx, ring(p.outer), holes.data(), static_cast<unsigned>(holes.size())));
    }
    GEOSGeometry *g =
        GEOSGeom_createCollection_r(ctx, GEOS_MULTIPOLYGON, parts.data(), static_cast<unsigned>(parts.size()));
    std::string reason;
    if (GEOSisValid_r(ctx, g) != 1) {
        char *r = GEOSisValidReason_r(ctx, g);
        reason = r;
        GEOSFree_r(ctx, r);
    }
    GEOSGeom_destroy_r(ctx, g);
    GEOS_finish_r(ctx);
    return reason;
}

TEST(PolygonValid, ValidOutlinesPassUnchanged) {
    Polygon square{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}, {{{2, 2}, {2, 4}, {4, 4}, {4, 2}}}};
    Polygon other{{{20, 0}, {30, 0}, {30, 10}, {20, 10}}, {}};
    const std::vector<Polygon> in{square, other};
    EXPECT_EQ(geosInvalidReason(in), "");
    EXPECT_EQ(validPolygons(in), in);
}

TEST(PolygonValid, AVertexTouchingAnotherRingsEdgeBecomesAVertexOfBoth) {
    // freiburg_building52: a hole's vertex (226.5, 55.5) lies in the middle of another hole's edge. Valid as it
    // is, but scaled into the map frame (x 0.05 m, shifted) the vertex lands a rounding error off the edge and
    // the holes cross. Shared as a vertex of both, the touch survives the transform.
    const Polygon area{{{150.5, 30.5}, {260.5, 30.5}, {260.5, 80.5}, {150.5, 80.5}},
                       {{{225.5, 54.5}, {224.5, 56.5}, {226.5, 59.5}, {227.5, 56.5}},
                        {{225.5, 48.5}, {223.5, 50.5}, {226.5, 55.5}, {229.5, 52.5}, {229.5, 50.5}, {227.5, 48.5}}}};
    const std::vector<Polygon> in{area};
    ASSERT_EQ(geosInvalidReason(in), "");
    const std::vector<Polygon> out = validPolygons(in);
    ASSERT_EQ(out.size(), 1u);
    const Ring &first = out[0].holes.at(0);
    EXPECT_EQ(first.size(), 5u);
    EXPECT_NE(std::find(first.begin(), first.end(), Point2{226.5, 55.5}), first.end());
    EXPECT_NEAR(totalArea(out), totalArea(in), 1e-9);
    for (const double res : {0.05, 0.025, 0.1, 0.03}) {
        std::vector<Polygon> world = out;
        for (Polygon &p : world) {
            for (Ring *r : {&p.outer, &p.holes[0], &p.holes[1]}) {
                for (Point2 &q : *r) {
                    q = {q.x * res - 12.3456789, (100.0 - q.y) * res + 7.654321};
                }
            }
        }
        EXPECT_EQ(geosInvalidReason(world), "") << res;
    }
}

TEST(PolygonValid, APinchBecomesTwoPolygons) {
    // Two squares that touch at (2, 2), traced as one ring through that corner twice (a figure eight).
    const std::vector<Polygon> in{{{{0, 0}, {2, 0}, {2, 2}, {4, 2}, {4, 4}, {2, 4}, {2, 2}, {0, 2}}, {}}};
    ASSERT_NE(geosInvalidReason(in), "");
    const std::vector<Polygon> out = validPolygons(in);
    EXPECT_EQ(geosInvalidReason(out), "");
    EXPECT_EQ(out.size(), 2U);
    EXPECT_DOUBLE_EQ(totalArea(out), 8.0);
    for (const Polygon &p : out) {
        EXPECT_GT(ringArea(p.outer), 0.0) << "outer rings keep the input's orientation";
    }
}

TEST(PolygonValid, ARingTouchingItselfBecomesAShellWithAHoleTouchingAtOnePoint) {
    // A 6 x 6 square whose ring dips in at (3, 6) round a triangle and comes back to (3, 6): it touches itself.
    const std::vector<Polygon> in{{{{0, 0}, {6, 0}, {6, 6}, {3, 6}, {4, 4}, {2, 4}, {3, 6}, {0, 6}}, {}}};
    ASSERT_NE(geosInvalidReason(in), "");
    const std::vector<Polygon> out = validPolygons(in);
    EXPECT_EQ(geosInvalidReason(out), "");
    EXPECT_NEAR(totalArea(out), 36.0 - 2.0, 1e-9);
    ASSERT_EQ(out.size(), 1U);
    EXPECT_EQ(out[0].holes.size(), 1U);
}

TEST(PolygonValid, ASelfCrossingRingKeepsBothLobes) {
    // A bow tie (an edge shortened across another), crossing at (1, 1).
    const std::vector<Polygon> in{{{{0, 0}, {2, 2}, {2, 0}, {0, 2}}, {}}};
    ASSERT_NE(geosInvalidReason(in), "");
    const std::vector<Polygon> out = validPolygons(in);
    EXPECT_EQ(geosInvalidReason(out), "");
    EXPECT_EQ(out.size(), 2U);
    EXPECT_NEAR(totalArea(out), 2.0, 1e-9);
}

TEST(PolygonValid, AHoleOutsideItsShellGivesAValidResult) {
    const std::vector<Polygon> in{{{{0, 0}, {4, 0}, {4, 4}, {0, 4}}, {{{6, 6}, {6, 7}, {7, 7}, {7, 6}}}}};
    const std::vector<Polygon> out = validPolygons(in);
    EXPECT_EQ(geosInvalidReason(out), "");
    EXPECT_GE(totalArea(out), 16.0 - 1e-9) << "the shell's area is kept";
}

TEST(PolygonValid, NothingInNothingOut) {
    EXPECT_TRUE(validPolygons({}).empty());
    EXPECT_TRUE(validPolygons({{{{0, 0}, {1, 0}}, {}}}).empty());
}

} // namespace
} // namespace ag
