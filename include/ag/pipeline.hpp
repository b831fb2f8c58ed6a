#pragma once
/// @file pipeline.hpp
/// The whole Area Graph pipeline (steps 1-5) returning every intermediate.
#include "ag/area_graph.hpp"
#include "ag/area_neighbours.hpp"
#include "ag/cell_classes.hpp"
#include "ag/params.hpp"
#include "ag/preprocess.hpp"
#include "ag/rooms.hpp"
#include "ag/types.hpp"
#include "ag/voronoi.hpp"

#include <chrono>
#include <functional>
#include <string>
#include <vector>

namespace ag {

struct StageTiming {
    std::string stage;
    double ms = 0.0;
};

/// Log sink and stage timers. Default: silent.
struct BuildContext {
    std::function<void(const std::string &)> log; ///< info messages (may be empty)
    std::vector<StageTiming> timings;
    void info(const std::string &msg) const {
        if (log) {
            log(msg);
        }
    }
};

/// RAII timer appending to ctx.timings.
class ScopedTimer {
  public:
    ScopedTimer(BuildContext &ctx, std::string stage)
        : ctx_(ctx), stage_(std::move(stage)), start_(std::chrono::steady_clock::now()) {}
    ~ScopedTimer() {
        const auto end = std::chrono::steady_clock::now();
        ctx_.timings.push_back({stage_, std::chrono::duration<double, std::milli>(end - start_).count()});
    }
    ScopedTimer(const ScopedTimer &) = delete;
    ScopedTimer &operator=(const ScopedTimer &) = delete;

  private:
    BuildContext &ctx_;
    std::string stage_;
    std::chrono::steady_clock::time_point start_;
};

struct PipelineResult {
    Params params;                 ///< effective parameters
    OccupancyGrid grid;            ///< as loaded
    CleanGrid clean;               ///< step 1
    VoronoiResult voronoi;         ///< steps 2-3
    RoomSet rooms;                 ///< step 4
    AreaGraph areaGraph;           ///< step 5
    CellClasses cells;             ///< what each map cell shows in a figure (after step 3: needs the mapped region)
    AreaNeighbours areaNeighbours; ///< which areas touch (after step 5), for the figures' area colouring
    std::vector<StageTiming> timings;
};

/// Runs steps 1-5. Degenerate maps (no free space, no Voronoi edges) give an empty Area Graph and a log line.
PipelineResult runPipeline(const OccupancyGrid &grid, const Params &params, BuildContext &ctx);

} // namespace ag
