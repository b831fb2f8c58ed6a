#include "ag/grid_ops.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

namespace ag {

std::vector<float> distanceToBlocked(const std::vector<uint8_t> &blocked, int w, int h) {
    const size_t n = static_cast<size_t>(w) * static_cast<size_t>(h);
    std::vector<float> out(n, 1e10f);
    if (n == 0 || std::none_of(blocked.begin(), blocked.end(), [](uint8_t b) { return b != 0; })) {
        return out;
    }
    // OpenCV measures to the nearest zero pixel; DIST_MASK_PRECISE is the exact transform (Felzenszwalb).
    cv::Mat src(h, w, CV_8U);
    for (size_t i = 0; i < n; ++i) {
        src.data[i] = blocked[i] != 0 ? 0 : 255;
    }
    cv::Mat dist(h, w, CV_32F, out.data());
    cv::distanceTransform(src, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    return out;
}

Components components4(const std::vector<uint8_t> &mask, int w, int h) {
    const size_t n = static_cast<size_t>(w) * static_cast<size_t>(h);
    Components res;
    res.id.assign(n, -1);
    std::vector<int32_t> &out = res.id;
    int32_t &count = res.count;
    if (n == 0) {
        return res;
    }
    cv::Mat src(h, w, CV_8U, const_cast<uint8_t *>(mask.data()));
    cv::Mat labels(h, w, CV_32S, out.data());
    const int labelsFound = cv::connectedComponents(src, labels, 4, CV_32S);
    // OpenCV's label 0 is the background; its components come in raster order of their first pixel, but that is
    // not documented, so they are renumbered here in that order.
    std::vector<int32_t> renumber(static_cast<size_t>(labelsFound), -1);
    for (size_t i = 0; i < n; ++i) {
        const int32_t l = out[i];
        if (l == 0) {
            out[i] = -1;
            continue;
        }
        if (renumber[static_cast<size_t>(l)] < 0) {
            renumber[static_cast<size_t>(l)] = count++;
        }
        out[i] = renumber[static_cast<size_t>(l)];
    }
    return res;
}

} // namespace ag
