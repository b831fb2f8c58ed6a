#pragma once
/// @file eval.hpp
/// Scoring a segmentation against a ground truth (Bormann et al. benchmark, see README).
#include <cstdint>
#include <vector>

namespace ag {

struct SegmentationScore {
    double recallPerRoom = 0.0;    ///< mean over GT rooms ("micro" in the benchmark code)
    double precisionPerRoom = 0.0; ///< mean over segments
    double recallPixel = 0.0;      ///< pixel-weighted ("macro")
    double precisionPixel = 0.0;
    int gtRooms = 0;
    int segments = 0;
};

/// gt: grey image (thresholded at 250, white = room space); labels: 0 = none, else segment id.
/// Rooms/segments of <= minPixels pixels are dropped. @throws InputError if sizes differ.
SegmentationScore scoreSegmentation(const std::vector<uint8_t> &gt, const std::vector<uint16_t> &labels, int width,
                                    int height, int minPixels = 100);

} // namespace ag
