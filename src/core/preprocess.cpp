#include "ag/preprocess.hpp"

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace ag {

namespace {

/// Grey value of a free cell in `OccupancyGrid::grey` (map_server writes 254 for free).
constexpr uint8_t kFreeGrey = 254;

} // namespace

CleanGrid preprocess(const OccupancyGrid &grid, const PreprocessParams &p, bool unknownIsObstacle) {
    CleanGrid out;
    out.grid = grid;
    const int w = grid.meta.width;
    const int h = grid.meta.height;
    const size_t n = grid.cells.size();
    std::vector<Cell> &cells = out.grid.cells;
    const double res = grid.meta.resolutionM;
    // Specks are laser noise and dust: tiny obstacle blobs inside free space. Only occupied cells form them; the
    // unknown outside of a map is never a speck, and blobs touching no free cell (noise out in unknown space) stay.
    const double maxArea = res > 0 ? p.speckMaxAreaM2 / (res * res) + 1e-9 : 0.0;
    if (w > 0 && h > 0 && n == static_cast<size_t>(w) * static_cast<size_t>(h) && maxArea >= 1.0) {
        cv::Mat occ(h, w, CV_8UC1);
        cv::Mat freeMask(h, w, CV_8UC1);
        auto *op = occ.ptr<uint8_t>();
        auto *fp = freeMask.ptr<uint8_t>();
        for (size_t i = 0; i < n; ++i) {
            op[i] = grid.cells[i] == Cell::kOccupied ? 255 : 0;
            fp[i] = grid.cells[i] == Cell::kFree ? 255 : 0;
        }
        cv::Mat labels;
        cv::Mat stats;
        cv::Mat centroids;
        const int count = cv::connectedComponentsWithStats(occ, labels, stats, centroids, 8, CV_32S);
        // A component touches free space if one of its cells has a free 8-neighbour.
        cv::Mat nearFree;
        cv::dilate(freeMask, nearFree, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
        std::vector<uint8_t> remove(static_cast<size_t>(count), 0);
        const auto *lp = labels.ptr<int32_t>();
        const auto *np = nearFree.ptr<uint8_t>();
        for (size_t i = 0; i < n; ++i) {
            const int32_t l = lp[i];
            if (l > 0 && np[i] != 0 && stats.at<int>(l, cv::CC_STAT_AREA) <= maxArea) {
                remove[static_cast<size_t>(l)] = 1;
            }
        }
        for (int l = 1; l < count; ++l) {
            out.specksRemoved += remove[static_cast<size_t>(l)];
        }
        if (out.specksRemoved > 0) {
            const bool hasGrey = out.grid.grey.size() == n;
            for (size_t i = 0; i < n; ++i) {
                if (remove[static_cast<size_t>(lp[i])] != 0) {
                    cells[i] = Cell::kFree;
                    ++out.cellsCleared;
                    if (hasGrey) {
                        out.grid.grey[i] = kFreeGrey;
                    }
                }
            }
        }
    }
    for (Cell &c : cells) {
        if (c == Cell::kUnknown && unknownIsObstacle) {
            c = Cell::kOccupied;
        }
        out.freeCells += c == Cell::kFree ? 1 : 0;
        out.obstacleCells += c == Cell::kOccupied ? 1 : 0;
    }
    return out;
}

} // namespace ag
