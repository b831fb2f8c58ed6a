#pragma once
/// @file export.hpp
/// Issue 7: the exports `areagraph run --export LIST` writes next to areagraph.json.
///
///   geojson  areagraph.geojson                  FeatureCollection in the map's world frame [m]   (geojson.hpp)
///   osmag    areagraph.osm                      osmAG (OpenStreetMap XML 0.6) for JOSM and osmAG tools (osmag.hpp)
///   graphml  area_graph.graphml, passage_graph.graphml   GraphML for NetworkX / Gephi   (graph_export.hpp)
///   dot      area_graph.dot, passage_graph.dot           Graphviz                       (graph_export.hpp)
///   rosmap   labels.pgm + labels.yaml           label image as a ROS map_server map          (rosmap.hpp)
/// Every file is written atomically (ag::writeFileAtomic).
#include "ag/export/osmag.hpp"
#include "ag/passage_graph.hpp"
#include "ag/pipeline.hpp"

#include <string>
#include <vector>

namespace ag {

enum class ExportFormat { kGeoJson, kOsmAg, kGraphMl, kDot, kRosMap };

/// Options of `writeExports`.
struct ExportOptions {
    std::vector<ExportFormat> formats;          ///< what to write, in this order (no duplicates)
    OsmAgOptions osm;                           ///< geodetic reference of areagraph.osm
    const PassageGraph *passageGraph = nullptr; ///< Passage Graph to export (the planning stage's `voronoi` graph,
                                                ///< planning.hpp); null = build one (see writeExports)
    bool planPassageGraph = true;               ///< null passageGraph: build the `voronoi` Passage Graph (else the
                                                ///< Euclidean fallback of graph_export.hpp)
};

/// Every format, in the documented order (the default of `--export`).
std::vector<ExportFormat> allExportFormats();

/// The name used on the command line ("geojson", "osmag", "graphml", "dot", "rosmap").
std::string exportFormatName(ExportFormat f);

/// The file names a format writes, e.g. {"labels.pgm", "labels.yaml"}.
std::vector<std::string> exportFileNames(ExportFormat f);

/// Parses the value of `--export`: a comma-separated list of format names, "all" or "none".
/// Names are case-insensitive, blanks around names are ignored, duplicates collapse.
/// @throws UsageError naming the unknown entry and listing the known names.
std::vector<ExportFormat> parseExportFormats(const std::string &list);

/// The `voronoi` Passage Graph of `r` from the planning stage (buildPlanning with r.params.plan), i.e. exactly as
/// `areagraph plan` builds it. @return false (and leaves `out` alone) if `r` has no grid or no passages.
bool planExportPassageGraph(const PipelineResult &r, PassageGraph &out);

/// Writes the selected exports of `r` into `dir` (which must exist).
/// passage_graph.* come from opt.passageGraph, else from planExportPassageGraph (opt.planPassageGraph), else from
/// the Euclidean fallback.
/// @param[in] r    the pipeline result (uses r.areaGraph, r.grid.meta as fallback for an empty graph)
/// @param[in] dir  output folder
/// @param[in] opt  formats and options
/// @return the file names written, in order
/// @throws OutputError naming the path if a file cannot be written
std::vector<std::string> writeExports(const PipelineResult &r, const std::string &dir, const ExportOptions &opt);

} // namespace ag
