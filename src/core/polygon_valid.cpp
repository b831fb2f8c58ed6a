// An area's outlines as a valid simple feature. cv::findContours traces 8-connected outlines through cell centres
// and approxPolyDP shortens them, so an outline can touch itself where two cells meet at a corner, and a shortened
// edge can cross another ring. GIS clients (GEOS, GDAL, QGIS, PostGIS) reject such polygons, so GEOS repairs them
// here, once, where the polygons are made; every writer then reads valid polygons.
#include "polygon_valid.hpp"

#include "ag/errors.hpp"
#include "mesh_util.hpp"

#include <algorithm>
#include <cmath>
#include <geos_c.h>
#include <memory>
#include <string>
#include <utility>

namespace ag {

namespace {

/// A GEOS context for this thread's calls (the reentrant API; notices and errors go nowhere).
class Geos {
  public:
    Geos() : ctx_(GEOS_init_r()) {}
    ~Geos() { GEOS_finish_r(ctx_); }
    Geos(const Geos &) = delete;
    Geos &operator=(const Geos &) = delete;
    [[nodiscard]] GEOSContextHandle_t get() const { return ctx_; }

  private:
    GEOSContextHandle_t ctx_;
};

struct GeomDeleter {
    GEOSContextHandle_t ctx;
    void operator()(GEOSGeometry *g) const { GEOSGeom_destroy_r(ctx, g); }
};
using GeomPtr = std::unique_ptr<GEOSGeometry, GeomDeleter>;

GEOSGeometry *makeRing(GEOSContextHandle_t ctx, const Ring &r) {
    GEOSCoordSequence *seq = GEOSCoordSeq_create_r(ctx, static_cast<unsigned>(r.size() + 1), 2);
    for (size_t i = 0; i <= r.size(); ++i) {
        const Point2 &p = r[i % r.size()];
        GEOSCoordSeq_setXY_r(ctx, seq, static_cast<unsigned>(i), p.x, p.y);
    }
    return GEOSGeom_createLinearRing_r(ctx, seq);
}

GeomPtr makeMultiPolygon(GEOSContextHandle_t ctx, const std::vector<Polygon> &polys) {
    std::vector<GEOSGeometry *> parts;
    for (const Polygon &poly : polys) {
        std::vector<GEOSGeometry *> holes;
        for (const Ring &h : poly.holes) {
            if (h.size() >= 3) {
                holes.push_back(makeRing(ctx, h));
            }
        }
        parts.push_back(GEOSGeom_createPolygon_r(ctx, makeRing(ctx, poly.outer), holes.data(),
                                                 static_cast<unsigned>(holes.size())));
    }
    return GeomPtr(
        GEOSGeom_createCollection_r(ctx, GEOS_MULTIPOLYGON, parts.data(), static_cast<unsigned>(parts.size())),
        GeomDeleter{ctx});
}

/// A GEOS ring as an open ring oriented counter-clockwise (`ccw`) or clockwise.
Ring readRing(GEOSContextHandle_t ctx, const GEOSGeometry *ring, bool ccw) {
    const GEOSCoordSequence *seq = GEOSGeom_getCoordSeq_r(ctx, ring);
    unsigned n = 0;
    GEOSCoordSeq_getSize_r(ctx, seq, &n);
    Ring out;
    for (unsigned i = 0; i + 1 < n; ++i) { // the last point repeats the first
        double x = 0.0;
        double y = 0.0;
        GEOSCoordSeq_getXY_r(ctx, seq, i, &x, &y);
        out.push_back({x, y});
    }
    if ((mesh::ringArea2(out) > 0.0) != ccw) {
        std::reverse(out.begin(), out.end());
    }
    return out;
}

void readPolygons(GEOSContextHandle_t ctx, const GEOSGeometry *g, bool outerCcw, std::vector<Polygon> &out) {
    const int type = GEOSGeomTypeId_r(ctx, g);
    if (type == GEOS_POLYGON) {
        if (GEOSisEmpty_r(ctx, g) == 1) {
            return;
        }
        Polygon poly;
        poly.outer = readRing(ctx, GEOSGetExteriorRing_r(ctx, g), outerCcw);
        const int nh = GEOSGetNumInteriorRings_r(ctx, g);
        for (int i = 0; i < nh; ++i) {
            poly.holes.push_back(readRing(ctx, GEOSGetInteriorRingN_r(ctx, g, i), !outerCcw));
        }
        if (poly.outer.size() >= 3) {
            out.push_back(std::move(poly));
        }
    } else if (type == GEOS_MULTIPOLYGON || type == GEOS_GEOMETRYCOLLECTION) {
        const int n = GEOSGetNumGeometries_r(ctx, g);
        for (int i = 0; i < n; ++i) {
            readPolygons(ctx, GEOSGetGeometryN_r(ctx, g, i), outerCcw, out);
        }
    } // points and lines left by collapsed parts carry no area
}

/// Where a vertex of one ring lies inside an edge of another (or of its own ring elsewhere), the edge gets that
/// vertex too. The touch is valid as it is, but only exactly: the writers scale and shift the coordinates into
/// the map frame, and a point in the middle of an edge then lands a rounding error off it, on either side. Two
/// rings that share a vertex still share it after any such transform. Coordinates lie on a 1/16 px grid, so
/// the collinearity test is exact.
void shareTouchingVertices(std::vector<Polygon> &polys) {
    std::vector<Ring *> rings;
    for (Polygon &p : polys) {
        rings.push_back(&p.outer);
        for (Ring &h : p.holes) {
            rings.push_back(&h);
        }
    }
    struct Insert {
        size_t edge;
        double t;
        Point2 v;
    };
    // Every vertex, by x: an edge looks only at those within its x range.
    std::vector<Point2> byX;
    for (const Ring *r : rings) {
        byX.insert(byX.end(), r->begin(), r->end());
    }
    std::sort(byX.begin(), byX.end(), [](const Point2 &p, const Point2 &q) { return p.x < q.x; });
    std::vector<std::vector<Insert>> inserts(rings.size());
    bool any = false;
    for (size_t i = 0; i < rings.size(); ++i) {
        const Ring &ri = *rings[i];
        for (size_t e = 0; e < ri.size(); ++e) {
            const Point2 a = ri[e];
            const Point2 b = ri[(e + 1) % ri.size()];
            const double minX = std::min(a.x, b.x);
            const double maxX = std::max(a.x, b.x);
            const double minY = std::min(a.y, b.y);
            const double maxY = std::max(a.y, b.y);
            const double dx = b.x - a.x;
            const double dy = b.y - a.y;
            const double len2 = dx * dx + dy * dy;
            auto it = std::lower_bound(byX.begin(), byX.end(), minX, [](const Point2 &p, double x) { return p.x < x; });
            for (; it != byX.end() && it->x <= maxX; ++it) {
                const Point2 &v = *it;
                if (v.y < minY || v.y > maxY || v == a || v == b) {
                    continue;
                }
                const double cross = dx * (v.y - a.y) - dy * (v.x - a.x);
                const double dot = dx * (v.x - a.x) + dy * (v.y - a.y);
                if (cross == 0.0 && dot > 0.0 && dot < len2) {
                    inserts[i].push_back({e, dot / len2, v});
                    any = true;
                }
            }
        }
    }
    if (!any) {
        return;
    }
    for (size_t i = 0; i < rings.size(); ++i) {
        auto &ins = inserts[i];
        if (ins.empty()) {
            continue;
        }
        std::sort(ins.begin(), ins.end(),
                  [](const Insert &x, const Insert &y) { return x.edge != y.edge ? x.edge < y.edge : x.t < y.t; });
        const Ring &old = *rings[i];
        Ring ring;
        ring.reserve(old.size() + ins.size());
        size_t k = 0;
        for (size_t e = 0; e < old.size(); ++e) {
            ring.push_back(old[e]);
            for (; k < ins.size() && ins[k].edge == e; ++k) {
                if (!(ins[k].v == ring.back())) {
                    ring.push_back(ins[k].v);
                }
            }
        }
        *rings[i] = std::move(ring);
    }
}

/// The repair: validPolygons before touching vertices are shared.
std::vector<Polygon> validPolygonsExact(std::vector<Polygon> polys) {
    std::vector<Polygon> kept;
    double orientation = 0.0;
    for (Polygon &p : polys) {
        if (p.outer.size() >= 3) {
            orientation += mesh::ringArea2(p.outer);
            kept.push_back(std::move(p));
        }
    }
    if (kept.empty()) {
        return kept;
    }
    const Geos geos;
    GEOSContextHandle_t ctx = geos.get();
    const GeomPtr in = makeMultiPolygon(ctx, kept);
    if (!in) {
        throw InternalError("area_graph: GEOS cannot build an area's outline");
    }
    if (GEOSisValid_r(ctx, in.get()) == 1) {
        return kept;
    }
    // The structure method keeps the area the rings enclose (a self-crossing ring loses no lobe) and drops what
    // collapses to lines; snap rounding on a fine grid then makes the result robust to the writers' rounding.
    GEOSMakeValidParams *params = GEOSMakeValidParams_create_r(ctx);
    GEOSMakeValidParams_setMethod_r(ctx, params, GEOS_MAKE_VALID_STRUCTURE);
    GEOSMakeValidParams_setKeepCollapsed_r(ctx, params, 0);
    const GeomPtr repaired(GEOSMakeValidWithParams_r(ctx, in.get(), params), GeomDeleter{ctx});
    GEOSMakeValidParams_destroy_r(ctx, params);
    if (!repaired) {
        throw InternalError("area_graph: GEOS could not repair an area's outline");
    }
    constexpr double kGridPx = 1.0 / 16.0;
    const GeomPtr snapped(GEOSGeom_setPrecision_r(ctx, repaired.get(), kGridPx, 0), GeomDeleter{ctx});
    std::vector<Polygon> out;
    readPolygons(ctx, snapped ? snapped.get() : repaired.get(), orientation > 0.0, out);
    return out;
}

} // namespace

std::vector<Polygon> validPolygons(std::vector<Polygon> polys) {
    std::vector<Polygon> out = validPolygonsExact(std::move(polys));
    shareTouchingVertices(out);
    return out;
}

} // namespace ag
