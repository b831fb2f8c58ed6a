#pragma once
/// @file layers.hpp
/// One free function per figure layer. Each takes const stage data and a Style and draws into a Canvas; none
/// computes geometry (label placement and colour choice only).
#include "ag/area_graph.hpp"
#include "ag/area_neighbours.hpp"
#include "ag/cell_classes.hpp"
#include "ag/eval.hpp"
#include "ag/render/canvas.hpp"
#include "ag/render/style.hpp"
#include "ag/rooms.hpp"
#include "ag/types.hpp"
#include "ag/voronoi.hpp"

#include <string>
#include <vector>

namespace ag {
struct PipelineResult;
}

namespace ag::render {

/// Data of the layers that are not in a PipelineResult: `paths` and `passage-graph` (filled by the planner) and
/// `errors` (filled from a ground truth by eval's classifyErrors). Empty -> those layers are empty.
struct PlanOverlay {
    std::vector<std::vector<Point2>> paths; ///< planned paths [map px]
    std::vector<std::string> names;         ///< one legend text per path, may be shorter than paths
    bool hasEnds = false;                   ///< start / goal below are the query's (one marker each)
    Point2 start;                           ///< [map px]
    Point2 goal;                            ///< [map px]
    std::vector<Point2> passageVertices;    ///< Passage Graph vertices [map px]
    std::vector<Segment> passageEdges;      ///< Passage Graph edges as straight segments [map px]
    SegmentationErrors errors;              ///< the `errors` layer; empty = no ground truth
    /// Area numbers the `labels` layer leaves out in this figure's frame (too crowded even at 6 pt); the legend
    /// says how many. Set by the figure functions (figure.hpp) from labelsOmitted.
    size_t labelsOmitted = 0;
};

/// Greedy colouring of the Area Graph: colour index per area such that areas that are neighbours (by
/// Area::neighbours or a passage between them) never share an index. Among the allowed palette colours each area
/// takes the one farthest from its neighbours' colours (worstDeltaE: normal and colour-blind vision), counting
/// areas that face it across a thin wall in the label grid, so neighbouring areas never look alike. `palette` is
/// compared as given: pass the colours as they are shown (shownFills). Colour choice only: no geometry.
/// `neighbours` are the pipeline's (PipelineResult::areaNeighbours); without them (sizes that do not match the
/// graph) they are found here.
/// @return one index per area; indices past the palette (when neighbours use it up) map to paletteColor shades.
std::vector<int> colourAreas(const AreaGraph &graph, const AreaNeighbours &neighbours,
                             const std::vector<Color> &palette);
/// As above, finding the neighbours first.
std::vector<int> colourAreas(const AreaGraph &graph, const std::vector<Color> &palette);

/// The style's area palette as it is shown: each colour at the area fill opacity over the map's free colour.
std::vector<Color> shownFills(const Style &s);

/// The map as a raster, one style colour per cell class of `classes` (free, occupied, unknown, outside; computed by
/// the pipeline, PipelineResult::cells). A style whose `map.outside` is fully transparent shows the map's own
/// classes (free / occupied / unknown) everywhere instead.
void drawMap(Canvas &c, const OccupancyGrid &grid, const CellClasses &classes, const Style &s);
/// The colour a cell class is drawn in (a translucent `map.outside` laid over `map.unknown`).
Color mapClassColor(const Style &s, CellClass k);
void drawVoronoi(Canvas &c, const VoronoiResult &vor, const Style &s);
void drawTopology(Canvas &c, const TopologyGraph &graph, const Style &s);
void drawBoundary(Canvas &c, const std::vector<Ring> &boundary, const Style &s);
/// The area layers colour areas with colourAreas; `neighbours` as there (default: found from the graph).
void drawAlphaRooms(Canvas &c, const RoomSet &rooms, const AreaGraph &graph, const Style &s,
                    const AreaNeighbours &neighbours = {});
void drawAreasUnmerged(Canvas &c, const AreaGraph &graph, const TopologyGraph &topo, const Style &s,
                       const AreaNeighbours &neighbours = {});
void drawAreas(Canvas &c, const AreaGraph &graph, const Style &s, const AreaNeighbours &neighbours = {});
/// Error classes as a raster (merged, split, outside in their style colours) and the GT room outlines.
void drawErrors(Canvas &c, const SegmentationErrors &errors, const Style &s);
void drawPassages(Canvas &c, const AreaGraph &graph, const Style &s);
void drawPassageGraph(Canvas &c, const PlanOverlay &plan, const Style &s);
void drawPaths(Canvas &c, const PlanOverlay &plan, const Style &s);
/// Area numbers; where they crowd, set at 6 pt or left out. @return how many were left out.
size_t drawLabels(Canvas &c, const AreaGraph &graph, const Style &s);
/// How many area numbers drawLabels leaves out in the frame `v` (placement only, nothing drawn).
size_t labelsOmitted(const View &v, const AreaGraph &graph, const Style &s);
/// Debug ids (v = Topology Graph vertex, e = edge, R = alpha room, p = passage, n = Passage Graph vertex) of the
/// `shown` layers, in a layer of their own above the geometry, placed so that none overlaps another.
void drawIds(Canvas &c, const PipelineResult &r, const PlanOverlay &plan, const std::vector<std::string> &shown,
             const Style &s);
/// Legend for the `shown` layers that have content in `r` / `plan`.
void drawLegend(Canvas &c, const PipelineResult &r, const PlanOverlay &plan, const std::vector<std::string> &shown,
                const Style &s);
/// Scale bar in metres (a 1-2-5 length near style.scalebarFraction of the figure width).
void drawScalebar(Canvas &c, const MapMeta &meta, const PipelineResult &r, const PlanOverlay &plan,
                  const std::vector<std::string> &shown, const Style &s);

/// Height of the strip under the map that holds a legend / scalebar placed "below" [figure units]; 0 if none.
double belowStripHeight(const PipelineResult &r, const PlanOverlay &plan, const std::vector<std::string> &shown,
                        const Style &s, double figureWidth);

/// The narrowest figure whose legend and scalebar are not cut: the widest legend entry [figure units].
double legendMinWidth(const PipelineResult &r, const PlanOverlay &plan, const std::vector<std::string> &shown,
                      const Style &s);

/// Width of one row holding the legend entries of `layer` alone [figure units]; 0 entries -> the padding only.
double legendRowWidth(const PipelineResult &r, const PlanOverlay &plan, const std::string &layer, const Style &s);

/// True if layer `name` draws anything for this data (legend: if any other shown layer has content).
bool layerHasContent(const std::string &name, const PipelineResult &r, const PlanOverlay &plan);

/// Draws layer `name` (one of layerNames()) wrapped in beginLayer/endLayer. `shown` feeds the legend.
/// @throws UsageError on an unknown layer name.
void drawLayer(Canvas &c, const std::string &name, const PipelineResult &r, const PlanOverlay &plan,
               const std::vector<std::string> &shown, const Style &s);

} // namespace ag::render
