#include "ag/errors.hpp"
#include "ag/eval.hpp"
#include "ag/map_io.hpp"

#include <filesystem>
#include <gtest/gtest.h>

namespace ag {
namespace {

/// Two rooms side by side separated by a one-pixel black column: left W1 x H, right W2 x H.
struct TwoRooms {
    int w1;
    int w2;
    int h;
    int width() const { return w1 + 1 + w2; }
    std::vector<uint8_t> gt() const {
        std::vector<uint8_t> v(static_cast<size_t>(width() * h), 255);
        for (int r = 0; r < h; ++r) {
            v[static_cast<size_t>(r * width() + w1)] = 0;
        }
        return v;
    }
    /// Label image where columns [0, split) get label a and the rest label b (the wall column too).
    std::vector<uint16_t> split(int at, uint16_t a, uint16_t b) const {
        std::vector<uint16_t> v(static_cast<size_t>(width() * h));
        for (int r = 0; r < h; ++r) {
            for (int c = 0; c < width(); ++c) {
                v[static_cast<size_t>(r * width() + c)] = c < at ? a : b;
            }
        }
        return v;
    }
};

TEST(Eval, PerfectSegmentationScoresOne) {
    const TwoRooms t{20, 30, 10};
    std::vector<uint16_t> labels = t.split(20, 1, 2);
    for (int r = 0; r < t.h; ++r) {
        labels[static_cast<size_t>(r * t.width() + 20)] = 0; // the wall is unlabelled
    }
    const SegmentationScore s = scoreSegmentation(t.gt(), labels, t.width(), t.h);
    EXPECT_EQ(s.gtRooms, 2);
    EXPECT_EQ(s.segments, 2);
    EXPECT_DOUBLE_EQ(s.recallPerRoom, 1.0);
    EXPECT_DOUBLE_EQ(s.precisionPerRoom, 1.0);
    EXPECT_DOUBLE_EQ(s.recallPixel, 1.0);
    EXPECT_DOUBLE_EQ(s.precisionPixel, 1.0);
}

TEST(Eval, UnderSegmentationLowersPrecision) {
    const TwoRooms t{20, 30, 10};
    // One segment over everything (510 px incl. the 10 wall pixels).
    const SegmentationScore s = scoreSegmentation(t.gt(), t.split(0, 1, 1), t.width(), t.h);
    EXPECT_EQ(s.segments, 1);
    EXPECT_DOUBLE_EQ(s.recallPerRoom, 1.0);
    EXPECT_DOUBLE_EQ(s.recallPixel, 1.0);
    EXPECT_DOUBLE_EQ(s.precisionPerRoom, 300.0 / 510.0); // best room is the larger one; wall pixels count
    EXPECT_DOUBLE_EQ(s.precisionPixel, 300.0 / 510.0);
}

TEST(Eval, OverSegmentationLowersRecallPerRoomAndPixelWeighted) {
    const TwoRooms t{20, 30, 10};
    // Left room whole (label 1); right room cut at column 31: labels 2 (cols 21..30, 100 px + wall 10 px) and 3.
    std::vector<uint16_t> labels = t.split(31, 2, 3);
    for (int r = 0; r < t.h; ++r) {
        for (int c = 0; c < 20; ++c) {
            labels[static_cast<size_t>(r * t.width() + c)] = 1;
        }
    }
    const SegmentationScore s = scoreSegmentation(t.gt(), labels, t.width(), t.h);
    // Segment 2 has 110 px (10 wall + 100 room), segment 3 200 px; both kept (> 100).
    EXPECT_EQ(s.segments, 3);
    EXPECT_DOUBLE_EQ(s.recallPerRoom, (1.0 + 200.0 / 300.0) / 2.0);
    EXPECT_DOUBLE_EQ(s.recallPixel, (200.0 + 200.0) / 500.0);
    EXPECT_DOUBLE_EQ(s.precisionPerRoom, (1.0 + 100.0 / 110.0 + 1.0) / 3.0);
    EXPECT_DOUBLE_EQ(s.precisionPixel, (200.0 + 100.0 + 200.0) / (200.0 + 110.0 + 200.0));
}

TEST(Eval, SmallRoomsAndSegmentsAreDropped) {
    // Room A 10x10 = 100 px (dropped: not > 100), room B 10x11 = 110 px.
    const int w = 21;
    const int h = 11;
    std::vector<uint8_t> gt(static_cast<size_t>(w * h), 255);
    for (int r = 0; r < h; ++r) {
        gt[static_cast<size_t>(r * w + 10)] = 0;
    }
    for (int c = 0; c < 10; ++c) {
        gt[static_cast<size_t>(10 * w + c)] = 0; // shrink A to 10x10
    }
    std::vector<uint16_t> labels(gt.size(), 0);
    for (int r = 0; r < h; ++r) {
        for (int c = 11; c < w; ++c) {
            labels[static_cast<size_t>(r * w + c)] = c < 13 ? 9 : 4; // segment 9: 22 px (dropped)
        }
    }
    const SegmentationScore s = scoreSegmentation(gt, labels, w, h);
    EXPECT_EQ(s.gtRooms, 1);
    EXPECT_EQ(s.segments, 0); // segment 4 has 88 px
    EXPECT_DOUBLE_EQ(s.recallPerRoom, 0.0);
    EXPECT_DOUBLE_EQ(s.precisionPerRoom, 0.0);
    const SegmentationScore loose = scoreSegmentation(gt, labels, w, h, 10);
    EXPECT_EQ(loose.gtRooms, 2);
    EXPECT_EQ(loose.segments, 2);
    EXPECT_DOUBLE_EQ(loose.recallPerRoom, (0.0 + 88.0 / 110.0) / 2.0);
    EXPECT_DOUBLE_EQ(loose.precisionPerRoom, 1.0);
}

TEST(Eval, ThresholdAt250AndDiagonalConnectivity) {
    // Two 11x11 squares touching only at a corner are one room (8-connected); grey 250 is not room space.
    const int w = 22;
    const int h = 22;
    std::vector<uint8_t> gt(static_cast<size_t>(w * h), 0);
    std::vector<uint16_t> labels(gt.size(), 0);
    for (int r = 0; r < h; ++r) {
        for (int c = 0; c < w; ++c) {
            const bool a = r < 11 && c < 11;
            const bool b = r >= 11 && c >= 11;
            const size_t i = static_cast<size_t>(r * w + c);
            if (a || b) {
                gt[i] = 252;
                labels[i] = a ? 1 : 2;
            } else {
                gt[i] = 250;
            }
        }
    }
    const SegmentationScore s = scoreSegmentation(gt, labels, w, h);
    EXPECT_EQ(s.gtRooms, 1);
    EXPECT_EQ(s.segments, 2);
    EXPECT_DOUBLE_EQ(s.recallPerRoom, 0.5);
    EXPECT_DOUBLE_EQ(s.precisionPerRoom, 1.0);
}

TEST(Eval, SizeMismatchIsInputError) {
    EXPECT_THROW(scoreSegmentation(std::vector<uint8_t>(10, 255), std::vector<uint16_t>(12, 1), 5, 2), InputError);
    EXPECT_THROW(scoreSegmentation(std::vector<uint8_t>(12, 255), std::vector<uint16_t>(12, 1), 5, 2), InputError);
    const SegmentationScore empty = scoreSegmentation({}, {}, 0, 0);
    EXPECT_EQ(empty.gtRooms, 0);
}

TEST(Eval, ProjectGroundTruthScoresItselfPerfectly) {
    // Label every GT room by its own region: recall and precision must be 1 on the project's own maps.
    for (const auto &[name, rooms] : std::vector<std::pair<std::string, int>>{{"office", 11}, {"cluttered", 8}}) {
        int w = 0;
        int h = 0;
        const std::vector<uint8_t> gt = loadGreyImage(AG_SOURCE_DIR "/maps/" + name + "_gt.png", w, h);
        std::vector<uint16_t> labels(gt.size(), 0);
        uint16_t next = 0;
        std::vector<size_t> stack;
        for (size_t seed = 0; seed < gt.size(); ++seed) {
            if (gt[seed] <= 250 || labels[seed] != 0) {
                continue;
            }
            ++next;
            labels[seed] = next;
            stack.push_back(seed);
            while (!stack.empty()) {
                const size_t i = stack.back();
                stack.pop_back();
                const int r = static_cast<int>(i) / w;
                const int c = static_cast<int>(i) % w;
                for (int dr = -1; dr <= 1; ++dr) {
                    for (int dc = -1; dc <= 1; ++dc) {
                        const int rr = r + dr;
                        const int cc = c + dc;
                        const size_t j = static_cast<size_t>(rr * w + cc);
                        if (rr >= 0 && cc >= 0 && rr < h && cc < w && gt[j] > 250 && labels[j] == 0) {
                            labels[j] = next;
                            stack.push_back(j);
                        }
                    }
                }
            }
        }
        const SegmentationScore s = scoreSegmentation(gt, labels, w, h);
        EXPECT_EQ(s.gtRooms, rooms) << name;
        EXPECT_EQ(s.gtRooms, s.segments) << name;
        EXPECT_DOUBLE_EQ(s.recallPerRoom, 1.0) << name;
        EXPECT_DOUBLE_EQ(s.precisionPixel, 1.0) << name;
    }
}

TEST(Eval, BormannGroundTruthAgainstItself) {
    const std::string gtPath = AG_SOURCE_DIR "/../shared/maps/bormann/lab_a_scan_gt.png";
    if (!std::filesystem::exists(gtPath)) {
        GTEST_SKIP() << "shared Bormann maps not found at " << gtPath;
    }
    int w = 0;
    int h = 0;
    const std::vector<uint8_t> gt = loadGreyImage(gtPath, w, h);
    // A single segment over all room space: recall 1, precision = largest room share.
    std::vector<uint16_t> labels(gt.size(), 0);
    for (size_t i = 0; i < gt.size(); ++i) {
        labels[i] = gt[i] > 250 ? 1 : 0;
    }
    const SegmentationScore s = scoreSegmentation(gt, labels, w, h);
    EXPECT_GT(s.gtRooms, 5);
    EXPECT_DOUBLE_EQ(s.recallPixel, 1.0);
    EXPECT_LT(s.precisionPixel, 0.5);
}

} // namespace
} // namespace ag
