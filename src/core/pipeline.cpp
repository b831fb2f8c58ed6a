// The Area Graph pipeline (Hou, Yuan, Schwertfeger: Area Graph, ICAR 2019), steps 1-5.
#include "ag/pipeline.hpp"

namespace ag {

PipelineResult runPipeline(const OccupancyGrid &grid, const Params &params, BuildContext &ctx) {
    PipelineResult res;
    res.params = params;
    res.grid = grid;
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
        // 4. Rooms: alpha shapes with alpha = R^2.
        ScopedTimer t(ctx, "rooms");
        res.rooms = findRooms(res.clean, res.voronoi, params.voronoi, params.rooms);
    }
    {
        // 5. Areas and passages: the Area Graph.
        ScopedTimer t(ctx, "areas");
        res.areaGraph = buildAreaGraph(res.clean, res.voronoi, res.rooms, params.areas);
    }
    if (res.voronoi.graph.edges.empty()) {
        ctx.info("warning: no Voronoi edges with enough clearance (all free, all occupied or tiny map): empty "
                 "Topology Graph");
    }
    res.timings = ctx.timings;
    return res;
}

} // namespace ag
