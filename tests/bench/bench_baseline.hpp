#pragma once
// The in-run baseline of the pipeline benchmarks: one OpenCV distance transform of a map's free cells, the
// machine's speed at the moment the benchmark runs.
#include "ag/types.hpp"

#include <benchmark/benchmark.h>
#include <opencv2/imgproc.hpp>

namespace ag::bench {

inline void distanceTransformBaseline(benchmark::State &state, const OccupancyGrid &g) {
    cv::Mat mask(g.meta.height, g.meta.width, CV_8U);
    for (size_t i = 0; i < g.cells.size(); ++i) {
        mask.data[i] = g.cells[i] == Cell::kFree ? 255 : 0;
    }
    for (auto _ : state) {
        cv::Mat dt;
        cv::distanceTransform(mask, dt, cv::DIST_L2, cv::DIST_MASK_PRECISE);
        benchmark::DoNotOptimize(dt.data);
    }
    state.counters["megapixels"] = static_cast<double>(g.cells.size()) / 1e6;
}

} // namespace ag::bench
