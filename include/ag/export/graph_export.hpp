#pragma once
/// @file graph_export.hpp
/// Area Graph and Passage Graph as attributed, weighted graphs in GraphML (NetworkX, Gephi) and Graphviz dot.
///
/// area_graph:    vertex per area, key "a<id>": id, kind (room|corridor), area_m2, cells, x, y (area centroid,
///                world frame [m]); edge per passage: passage (its id), weight = |centroid(a) - passage centre|
///                + |passage centre - centroid(b)| [m], width_m.
/// passage_graph: the Passage Graph of issue 4 (PassageGraph, `voronoi` variant, as `areagraph plan` builds it):
///                vertex per passage, key "p<id>": id, kind (passage), area_a, area_b, width_m, x, y (where paths
///                cross the passage, world frame [m]), placed (1, or 0 if the planner could not place it);
///                edge per passage pair joined inside an area: area (its id), weight = length of the path inside
///                the area [m], euclid_m = straight distance between the two vertices [m]. Vertices the planner
///                adds where two areas touch without a passage have key "c<vertex index>", kind contact, id = that
///                index and no width_m.
///                Graph attributes: planner ("voronoi"/"astar"), missing_pairs (pairs of one area not joined).
///                Without a PassageGraph (hand-built results, no grid) the fallback joins every passage pair of an
///                area and weighs it by the Euclidean distance between the passage centres (planner "euclidean").
/// Both graphs are undirected; the area graph may hold parallel edges (two passages between the same areas).
#include "ag/area_graph.hpp"
#include "ag/passage_graph.hpp"

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace ag {

/// One attribute value; the type becomes the GraphML key type (int -> long, double -> double, string).
using GraphValue = std::variant<int64_t, double, std::string>;

struct GraphAttr {
    std::string name;
    GraphValue value;
    bool operator==(const GraphAttr &) const = default;
};

struct ExportVertex {
    std::string key;              ///< unique vertex key in the file, e.g. "a3"
    std::vector<GraphAttr> attrs; ///< written in this order
    bool operator==(const ExportVertex &) const = default;
};

struct ExportEdge {
    std::string source; ///< vertex key
    std::string target; ///< vertex key
    std::vector<GraphAttr> attrs;
    bool operator==(const ExportEdge &) const = default;
};

/// A graph ready to be written: vertices and edges with typed attributes.
struct ExportGraph {
    std::string name;             ///< graph id, e.g. "area_graph"
    std::vector<GraphAttr> attrs; ///< graph-level attributes
    std::vector<ExportVertex> vertices;
    std::vector<ExportEdge> edges;
    bool operator==(const ExportGraph &) const = default;
};

/// Area centroid (area-weighted over all outlines, holes subtracted) in the pixel frame; the label point if
/// the outlines have no area.
Point2 areaCentroidPx(const Area &a);

/// The Area Graph as an ExportGraph (see file comment).
ExportGraph areaGraphExport(const AreaGraph &g);

/// The Euclidean fallback Passage Graph as an ExportGraph (see file comment): passages as vertices, the passages of
/// one area pairwise joined.
ExportGraph passageGraphExport(const AreaGraph &g);

/// A planner's Passage Graph as an ExportGraph (see file comment).
/// @param[in] g   the Area Graph it was built from (passage widths, world frame)
/// @param[in] pg  the Passage Graph (nodes in passage order)
/// @throws InternalError if pg does not belong to g (fewer vertices than passages, or passage ids differ)
ExportGraph passageGraphExport(const AreaGraph &g, const PassageGraph &pg);

/// GraphML text: keys declared for every attribute (for="node"|"edge", attr.name, attr.type), undirected.
/// @throws InternalError if one attribute name has values of different types.
std::string graphMlText(const ExportGraph &g);

/// Graphviz text: `graph <name> { ... }`, every attribute as a quoted dot attribute, plus label and
/// pos="x,y!" in points with 1 m = 72 pt (neato -n keeps the map layout).
std::string dotText(const ExportGraph &g);

} // namespace ag
