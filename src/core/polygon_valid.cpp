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

} // namespace

std::vector<Polygon> validPolygons(std::vector<Polygon> polys) {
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

} // namespace ag
