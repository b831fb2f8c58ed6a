#pragma once
/// @file voronoi.hpp
/// Step 2 (+3): Delaunay triangulation / alpha shape of obstacle pixels (CGAL), its Voronoi dual and
/// the pruning to the Topology Graph.
#include "ag/params.hpp"
#include "ag/preprocess.hpp"
#include "ag/types.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace ag {

/// The Delaunay triangulation of the obstacle sites as plain arrays (from CGAL), with its alpha filtration.
struct DelaunayMesh {
    struct Face {
        std::array<int32_t, 3> v{};           ///< site indices, counter-clockwise (y down: clockwise on screen)
        std::array<int32_t, 3> nb{};          ///< neighbour face opposite v[i]; -1 = infinite face
        Point2 circumcenter;                  ///< the Voronoi vertex dual to this face [px]
        double radiusPx = 0.0;                ///< circumradius = clearance of the Voronoi vertex [px]
        double alpha = 0.0;                   ///< CGAL alpha value of the face (squared radius) [px^2]
        std::array<double, 3> edgeAlphaMin{}; ///< alpha at which edge opposite v[i] becomes singular; -1 if attached
        bool inFree = false;                  ///< circumcenter lies in a free cell inside the mapped region
    };
    std::vector<Point2> sites; ///< obstacle pixel centres used as sites [px]
    std::vector<Face> faces;   ///< finite faces
};

/// A Topology Graph vertex (junction or dead end).
struct TopoVertex {
    Point2 p;                 ///< [px]
    double clearancePx = 0.0; ///< distance to the nearest obstacle site [px]
    bool operator==(const TopoVertex &) const = default;
};

/// A Topology Graph edge: a chain of Voronoi vertices between two Topology Graph vertices.
struct TopoEdge {
    int32_t a = -1;
    int32_t b = -1;
    std::vector<Point2> polyline;    ///< from a to b [px]
    std::vector<double> clearancePx; ///< clearance at each polyline point [px]
    std::vector<int32_t> faces;      ///< DelaunayMesh face of each polyline point (-1 for merged points)
    double lengthPx = 0.0;
    bool deadEnd = false; ///< one end has degree 1
    bool operator==(const TopoEdge &) const = default;
};

struct TopologyGraph {
    MapMeta meta;
    std::vector<TopoVertex> vertices;
    std::vector<TopoEdge> edges;
    bool operator==(const TopologyGraph &) const = default;
};

struct VoronoiStats {
    long sites = 0;
    long rawVertices = 0;  ///< Voronoi vertices (finite Delaunay faces)
    long rawEdges = 0;     ///< finite Voronoi edges
    long keptVertices = 0; ///< after clearance / boundary / component pruning
    long keptEdges = 0;
    long deadEndsRemoved = 0;
    long verticesMerged = 0;
};

struct VoronoiResult {
    DelaunayMesh mesh;
    std::vector<Segment> rawEdges; ///< Voronoi edges with both ends in free space, before pruning [px]
    std::vector<Ring> boundary;    ///< outline(s) of the mapped region (the largest alpha shape) [px]
    TopologyGraph graph;           ///< the pruned Topology Graph
    std::vector<int32_t> faceEdge; ///< per mesh face: Topology Graph edge it belongs to, -1 if none
    VoronoiStats stats;
};

/// Delaunay triangulation of the obstacle cells of `grid` that touch free space (plus virtual sites just outside
/// the image next to free border cells). Faces outside the mapped region (the exterior of the alpha complex at
/// `boundaryRadiusPx` reachable from the convex hull) get inFree = false; their outline goes to `boundary`.
DelaunayMesh buildDelaunay(const OccupancyGrid &grid, double boundaryRadiusPx, std::vector<Ring> *boundary = nullptr);

/// Builds the Delaunay triangulation / Voronoi diagram of the obstacle boundary pixels and prunes it.
VoronoiResult buildTopology(const CleanGrid &clean, const VoronoiParams &p);

} // namespace ag
