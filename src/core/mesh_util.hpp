#pragma once
// Private helpers over the plain DelaunayMesh shared by the Voronoi, room and area stages.
#include "ag/voronoi.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>

namespace ag::mesh {

/// Union-find over dense ids; the smaller id becomes the root, so results do not depend on merge order.
struct UnionFind {
    std::vector<int32_t> parent;
    explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
    int32_t find(int32_t x) {
        while (parent[x] != x) {
            parent[x] = parent[parent[x]];
            x = parent[x];
        }
        return x;
    }
    void unite(int32_t a, int32_t b) {
        a = find(a);
        b = find(b);
        if (a != b) {
            parent[std::max(a, b)] = std::min(a, b);
        }
    }
};

/// Paints every face with a label >= 0 into a width x height int32 raster (-1 elsewhere), row-major.
/// Sites sit on cell centres, so a triangle covers exactly the cells whose centres it contains.
std::vector<int32_t> rasterizeFaces(const DelaunayMesh &m, const std::vector<int32_t> &faceLabel, int width,
                                    int height);

/// Index (0..2) of neighbour `g` in face `f`'s neighbour list, or -1.
inline int slotOf(const DelaunayMesh::Face &f, int32_t g) {
    for (int i = 0; i < 3; ++i) {
        if (f.nb[i] == g) {
            return i;
        }
    }
    return -1;
}

/// Clearance of the Voronoi edge dual to the Delaunay edge opposite vertex `i` of face `fi`: the smallest
/// distance from a point of the Voronoi segment to the edge's two sites. This is sqrt of the alpha value at
/// which the Delaunay edge enters the alpha complex (half its length when it is Gabriel, else the smaller
/// circumradius of its two faces). For hull edges the infinite side counts as an infinitely large face.
double edgeClearance(const DelaunayMesh &m, int32_t fi, int i);

/// Length of the Delaunay edge opposite vertex `i` of face `fi` [px].
inline double edgeLength(const DelaunayMesh &m, int32_t fi, int i) {
    const auto &f = m.faces[fi];
    return dist(m.sites[f.v[(i + 1) % 3]], m.sites[f.v[(i + 2) % 3]]);
}

/// Traces the boundary rings of a face set: directed Delaunay edges with an `inside(face)` face on the left
/// and a not-inside (or infinite) face on the right, chained into closed rings of site positions.
std::vector<Ring> traceRings(const DelaunayMesh &m, const std::function<bool(int32_t)> &inside);

/// Traces the boundary rings of every label in one pass: for label L (0..nLabels-1) the directed Delaunay
/// edges with an L face on the left and a face of another label (or none) on the right. Result [L] = rings.
std::vector<std::vector<Ring>> traceLabelRings(const DelaunayMesh &m, const std::vector<int32_t> &faceLabel,
                                               int32_t nLabels);

/// Area of a face's triangle [px^2].
inline double faceArea(const DelaunayMesh &m, int32_t fi) {
    const auto &f = m.faces[fi];
    const Point2 a = m.sites[f.v[0]];
    const Point2 b = m.sites[f.v[1]];
    const Point2 c = m.sites[f.v[2]];
    return 0.5 * std::abs((b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y));
}

/// Twice the signed area of a ring (shoelace).
double ringArea2(const Ring &r);

} // namespace ag::mesh
