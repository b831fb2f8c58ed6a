#include "ag/eval.hpp"

#include "ag/errors.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <unordered_map>

namespace ag {

SegmentationScore scoreSegmentation(const std::vector<uint8_t> &gt, const std::vector<uint16_t> &labels, int width,
                                    int height, int minPixels) {
    const size_t n = static_cast<size_t>(std::max(width, 0)) * static_cast<size_t>(std::max(height, 0));
    if (gt.size() != n || labels.size() != n) {
        throw InputError("eval: ground truth (" + std::to_string(gt.size()) + " pixels) and labels (" +
                         std::to_string(labels.size()) + " pixels) do not both match " + std::to_string(width) + " x " +
                         std::to_string(height));
    }
    SegmentationScore score;
    if (n == 0) {
        return score;
    }
    // Ground-truth rooms: white regions after thresholding at 250 (cv::threshold THRESH_BINARY keeps v > 250),
    // each 8-connected region one room, as in the benchmark's evaluation code.
    cv::Mat white(height, width, CV_8UC1);
    auto *wp = white.ptr<uint8_t>();
    for (size_t i = 0; i < n; ++i) {
        wp[i] = gt[i] > 250 ? 255 : 0;
    }
    cv::Mat roomOf;
    cv::Mat stats;
    cv::Mat centroids;
    const int roomCount = cv::connectedComponentsWithStats(white, roomOf, stats, centroids, 8, CV_32S);
    std::vector<long> roomSize(static_cast<size_t>(roomCount), 0);
    std::vector<char> roomKept(static_cast<size_t>(roomCount), 0);
    for (int r = 1; r < roomCount; ++r) {
        roomSize[static_cast<size_t>(r)] = stats.at<int>(r, cv::CC_STAT_AREA);
        roomKept[static_cast<size_t>(r)] = roomSize[static_cast<size_t>(r)] > minPixels ? 1 : 0;
    }
    // Segment sizes count every labelled pixel, also those in no room.
    std::vector<long> segSize(65536, 0);
    for (size_t i = 0; i < n; ++i) {
        ++segSize[labels[i]];
    }
    // Overlap counts per (room, segment) pair, only for pairs that occur: O(pixels).
    std::unordered_map<uint64_t, long> overlap;
    const auto *rp = roomOf.ptr<int32_t>();
    for (size_t i = 0; i < n; ++i) {
        const int32_t r = rp[i];
        const uint16_t s = labels[i];
        if (r > 0 && s != 0 && roomKept[static_cast<size_t>(r)] != 0 && segSize[s] > minPixels) {
            ++overlap[(static_cast<uint64_t>(r) << 16) | s];
        }
    }
    std::vector<long> bestForRoom(static_cast<size_t>(roomCount), 0);
    std::vector<long> bestForSeg(65536, 0);
    for (const auto &[key, count] : overlap) {
        const auto r = static_cast<size_t>(key >> 16);
        const auto s = static_cast<size_t>(key & 0xFFFFU);
        bestForRoom[r] = std::max(bestForRoom[r], count);
        bestForSeg[s] = std::max(bestForSeg[s], count);
    }
    double recallSum = 0;
    long recallHit = 0;
    long roomPixels = 0;
    for (int r = 1; r < roomCount; ++r) {
        const auto ri = static_cast<size_t>(r);
        if (roomKept[ri] == 0) {
            continue;
        }
        ++score.gtRooms;
        recallSum += static_cast<double>(bestForRoom[ri]) / static_cast<double>(roomSize[ri]);
        recallHit += bestForRoom[ri];
        roomPixels += roomSize[ri];
    }
    double precisionSum = 0;
    long precisionHit = 0;
    long segPixels = 0;
    for (size_t s = 1; s < segSize.size(); ++s) {
        if (segSize[s] <= minPixels) {
            continue;
        }
        ++score.segments;
        precisionSum += static_cast<double>(bestForSeg[s]) / static_cast<double>(segSize[s]);
        precisionHit += bestForSeg[s];
        segPixels += segSize[s];
    }
    if (score.gtRooms > 0) {
        score.recallPerRoom = recallSum / score.gtRooms;
        score.recallPixel = static_cast<double>(recallHit) / static_cast<double>(roomPixels);
    }
    if (score.segments > 0) {
        score.precisionPerRoom = precisionSum / score.segments;
        score.precisionPixel = static_cast<double>(precisionHit) / static_cast<double>(segPixels);
    }
    return score;
}

} // namespace ag
