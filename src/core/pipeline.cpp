// The Area Graph pipeline (Hou, Yuan, Schwertfeger: Area Graph, ICAR 2019), steps 1-5.
#include "ag/pipeline.hpp"

#include <string>

namespace ag {

PipelineResult runPipeline(const OccupancyGrid &grid, const Params &params, BuildContext &ctx) {
    PipelineResult res;
    res.params = params;
    res.grid = grid;
    {
        // map_server makes the unknown grey (205) free when free_thresh > 0.196; say so, since such cells then
        // count as free space (areas made mostly of them get kind "unknown", see classifyAreas).
        long n[3] = {0, 0, 0};
        long unknownGreyFree = 0;
        for (size_t i = 0; i < grid.cells.size(); ++i) {
            ++n[static_cast<int>(grid.cells[i])];
            unknownGreyFree += grid.cells[i] == Cell::kFree && i < grid.grey.size() && grid.grey[i] == kMapUnknownGrey;
        }
        const std::string counts = std::to_string(n[static_cast<int>(Cell::kFree)]) + " free, " +
                                   std::to_string(n[static_cast<int>(Cell::kUnknown)]) + " unknown, " +
                                   std::to_string(n[static_cast<int>(Cell::kOccupied)]) + " occupied";
        if (unknownGreyFree > 0) {
            ctx.info("map: its thresholds make the unknown grey (205) free, as map_server does for free_thresh > "
                     "0.196: " +
                     std::to_string(unknownGreyFree) + " unknown-grey cells count as free; cells: " + counts);
        } else {
            ctx.info("map: cells: " + counts);
        }
    }
    {
        // 1. Denoise: remove small obstacle specks; unknown space becomes obstacle.
        ScopedTimer t(ctx, "preprocess");
        res.clean = preprocess(grid, params.preprocess, params.map.unknownIsObstacle);
    }
    {
        // 2.+3. Voronoi diagram of obstacle pixels, pruned to the Topology Graph; boundary alpha shape.
        ScopedTimer t(ctx, "voronoi");
        res.voronoi = buildTopology(res.clean, params.voronoi);
    }
    {
        // The figure classes of the map's cells (walls, outside), from the mapped region of step 3; drawn, never
        // used by a later stage.
        ScopedTimer t(ctx, "cell_classes");
        res.cells = classifyCells(grid, res.voronoi.boundary, params.map);
    }
    {
        // 4. Rooms: alpha shapes with alpha = R^2.
        ScopedTimer t(ctx, "rooms");
        res.rooms = findRooms(res.clean, res.voronoi, params.voronoi, params.rooms);
    }
    {
        // 5. Areas and passages: the Area Graph.
        ScopedTimer t(ctx, "areas");
        res.areaGraph = buildAreaGraph(res.clean, res.voronoi, res.rooms, params.areas);
    }
    {
        // Which areas are neighbours, for the area colouring of every figure and layer (drawn, never used by a
        // later stage): computed once here instead of by each renderer.
        ScopedTimer t(ctx, "area_neighbours");
        res.areaNeighbours = findAreaNeighbours(res.areaGraph);
    }
    if (res.voronoi.graph.edges.empty()) {
        ctx.info("warning: no Voronoi edges with enough clearance (all free, all occupied or tiny map): empty "
                 "Topology Graph");
    }
    res.timings = ctx.timings;
    return res;
}

} // namespace ag
