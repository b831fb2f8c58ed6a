#include "ag/errors.hpp"
#include "ag/eval.hpp"
#include "ag/map_io.hpp"

#include <cmath>
#include <filesystem>
#include <functional>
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
    EXPECT_EQ(s.matchedRooms, 2);
    EXPECT_DOUBLE_EQ(s.roomF1, 1.0);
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
    // The larger part of the split room still matches it: IoU 200 / 300 > 0.5.
    EXPECT_EQ(s.matchedRooms, 2);
    EXPECT_DOUBLE_EQ(s.roomF1, 2.0 * 2 / (2 + 3));
}

/// N rooms of W x H in a row, separated by one-pixel black columns.
struct RoomRow {
    int n;
    int w;
    int h;
    int width() const { return n * w + (n - 1); }
    int roomAt(int c) const { return c % (w + 1) == w ? -1 : c / (w + 1); }
    std::vector<uint8_t> gt() const {
        std::vector<uint8_t> v(static_cast<size_t>(width() * h), 255);
        for (int r = 0; r < h; ++r) {
            for (int c = 0; c < width(); ++c) {
                if (roomAt(c) < 0) {
                    v[static_cast<size_t>(r * width() + c)] = 0;
                }
            }
        }
        return v;
    }
    /// Labels from a per-column function (the same for every row).
    std::vector<uint16_t> labels(const std::function<uint16_t(int)> &ofColumn) const {
        std::vector<uint16_t> v(static_cast<size_t>(width() * h));
        for (int r = 0; r < h; ++r) {
            for (int c = 0; c < width(); ++c) {
                v[static_cast<size_t>(r * width() + c)] = ofColumn(c);
            }
        }
        return v;
    }
};

TEST(EvalRoomF1, OneSegmentSwallowingThreeRoomsLowersF1NotPerRoomPrecision) {
    // Ten rooms of 20 x 10; rooms 0..6 each their own segment, rooms 7, 8 and 9 one segment (with the two walls
    // between them: 620 px).
    const RoomRow row{10, 20, 10};
    const std::vector<uint16_t> labels = row.labels([&](int c) -> uint16_t {
        const int room = row.roomAt(c);
        if (c >= 7 * 21) {
            return 8;
        }
        return room < 0 ? 0 : static_cast<uint16_t>(room + 1);
    });
    const SegmentationScore s = scoreSegmentation(row.gt(), labels, row.width(), row.h);
    EXPECT_EQ(s.gtRooms, 10);
    EXPECT_EQ(s.segments, 8);
    EXPECT_DOUBLE_EQ(s.recallPerRoom, 1.0);
    // The merged segment counts once among eight: the per-room mean hardly moves ...
    EXPECT_DOUBLE_EQ(s.precisionPerRoom, (7.0 + 200.0 / 620.0) / 8.0);
    EXPECT_GT(s.precisionPerRoom, 0.9);
    // ... while pixel precision and room F1 see two thirds of the merged segment in the wrong room.
    EXPECT_DOUBLE_EQ(s.precisionPixel, (7.0 * 200.0 + 200.0) / (7.0 * 200.0 + 620.0));
    EXPECT_EQ(s.matchedRooms, 7);
    EXPECT_DOUBLE_EQ(s.roomF1, 2.0 * 7 / (10 + 8));
    EXPECT_LT(s.roomF1, 0.8);
}

TEST(EvalRoomF1, RoomSplitIntoThreeIsNotMatched) {
    // Two rooms of 30 x 10: the left one whole, the right one cut into three segments of 100 (+ 10 wall px), 110
    // and 90 px, all kept with a minimum of 50 px: the largest has IoU 110 / 300, no match.
    const RoomRow row{2, 30, 10};
    const std::vector<uint16_t> labels =
        row.labels([](int c) -> uint16_t { return c < 30 ? 1 : static_cast<uint16_t>(2 + (c - 30) / 11); });
    const SegmentationScore s = scoreSegmentation(row.gt(), labels, row.width(), row.h, 50);
    EXPECT_EQ(s.gtRooms, 2);
    EXPECT_EQ(s.segments, 4);
    EXPECT_EQ(s.matchedRooms, 1);
    EXPECT_DOUBLE_EQ(s.roomF1, 2.0 * 1 / (2 + 4));
}

TEST(EvalRoomF1, IoUOfExactlyOneHalfIsNotAMatch) {
    // Right room (30 x 10 = 300 px) cut into 150 + 150: IoU exactly 0.5 -> not matched; cut 160 + 140: matched.
    const TwoRooms t{20, 30, 10};
    auto labelsCutAt = [&](int at) {
        std::vector<uint16_t> labels = t.split(at, 2, 3);
        for (int r = 0; r < t.h; ++r) {
            for (int c = 0; c <= 20; ++c) {
                labels[static_cast<size_t>(r * t.width() + c)] = c < 20 ? 1 : 0;
            }
        }
        return labels;
    };
    const SegmentationScore half = scoreSegmentation(t.gt(), labelsCutAt(36), t.width(), t.h);
    EXPECT_EQ(half.segments, 3);
    EXPECT_EQ(half.matchedRooms, 1);
    EXPECT_DOUBLE_EQ(half.roomF1, 2.0 * 1 / (2 + 3));
    const SegmentationScore more = scoreSegmentation(t.gt(), labelsCutAt(37), t.width(), t.h);
    EXPECT_EQ(more.matchedRooms, 2);
    EXPECT_DOUBLE_EQ(more.roomF1, 2.0 * 2 / (2 + 3));
    // The room's upper half as one segment (150 px): IoU exactly 0.5 again, no match.
    std::vector<uint16_t> shifted(t.gt().size(), 0);
    for (int r = 0; r < t.h; ++r) {
        for (int c = 0; c < t.width(); ++c) {
            shifted[static_cast<size_t>(r * t.width() + c)] = c < 20 ? 1 : (r < 5 && c >= 21 ? 2 : 0);
        }
    }
    EXPECT_EQ(scoreSegmentation(t.gt(), shifted, t.width(), t.h).matchedRooms, 1);
}

TEST(EvalRoomF1, EmptyScoresZero) {
    const SegmentationScore s = scoreSegmentation(std::vector<uint8_t>(100, 0), std::vector<uint16_t>(100, 0), 10, 10);
    EXPECT_EQ(s.gtRooms + s.segments, 0);
    EXPECT_DOUBLE_EQ(s.roomF1, 0.0);
}

TEST(EvalRoomF1, MatchesAreReportedPerRoom) {
    const TwoRooms t{20, 30, 10};
    const GroundTruthRooms gt = groundTruthFromGrey(t.gt(), t.width(), t.h);
    ASSERT_EQ(gt.count, 3);
    // Segment 7 over columns 0..25 (both rooms' edges: 260 px), 9 over the rest of the right room (250 px).
    const SegmentationDetail d = scoreRooms(gt, t.split(26, 7, 9), 100);
    // The same with the left room relabelled 5: segment 7 keeps 60 px and is dropped.
    std::vector<uint16_t> labels = t.split(26, 7, 9);
    for (int r = 0; r < t.h; ++r) {
        for (int c = 0; c < 20; ++c) {
            labels[static_cast<size_t>(r * t.width() + c)] = 5;
        }
    }
    const SegmentationDetail e = scoreRooms(gt, labels, 100);
    const int left = gt.roomOf[0];
    const int right = gt.roomOf[static_cast<size_t>(t.width() - 1)];
    EXPECT_EQ(e.rooms[static_cast<size_t>(left)].matched, 5);
    EXPECT_EQ(e.rooms[static_cast<size_t>(right)].matched, 9);
    EXPECT_EQ(e.rooms[static_cast<size_t>(right)].best, 9);
    EXPECT_EQ(e.score.matchedRooms, 2);
    EXPECT_EQ(d.rooms[static_cast<size_t>(left)].best, 7);
    EXPECT_EQ(d.rooms[static_cast<size_t>(left)].matched, 7); // IoU 200 / 260
    EXPECT_EQ(d.rooms[static_cast<size_t>(right)].best, 9);
}

TEST(EvalCap, GroundTruthRestrictedToFreeCells) {
    // Three rooms of 20 x 10: the first with a 5 x 5 block of furniture, the second free, the third with a shelf
    // that leaves 90 px free (> 100 px in the GT, <= 100 free: its cap recall is 0).
    const RoomRow row{3, 20, 10};
    const GroundTruthRooms gt = groundTruthFromGrey(row.gt(), row.width(), row.h);
    std::vector<uint8_t> freeMask(gt.roomOf.size(), 1);
    for (int r = 0; r < row.h; ++r) {
        for (int c = 0; c < row.width(); ++c) {
            const bool furniture = r < 5 && c >= 5 && c < 10;
            const bool shelf = row.roomAt(c) == 2 && c >= 42 + 9;
            if (furniture || shelf) {
                freeMask[static_cast<size_t>(r * row.width() + c)] = 0;
            }
        }
    }
    const SegmentationScore cap = recallCap(gt, freeMask, 100);
    EXPECT_EQ(cap.gtRooms, 3);
    EXPECT_EQ(cap.segments, 2);
    EXPECT_DOUBLE_EQ(cap.recallPixel, (175.0 + 200.0 + 0.0) / 600.0);
    EXPECT_DOUBLE_EQ(cap.recallPerRoom, (175.0 / 200.0 + 1.0 + 0.0) / 3.0);
    EXPECT_DOUBLE_EQ(cap.precisionPixel, 1.0);
    // All free: the cap is 1.
    EXPECT_DOUBLE_EQ(recallCap(gt, std::vector<uint8_t>(gt.roomOf.size(), 1)).recallPixel, 1.0);
    EXPECT_THROW(recallCap(gt, std::vector<uint8_t>(3, 1)), InputError);
}

TEST(EvalColour, EachRegionOfOneColourIsARoom) {
    // 12 x 4: red | black | blue | white | red (the second red region is a room of its own); diagonal neighbours
    // of one colour join.
    const int w = 12;
    const int h = 4;
    std::vector<uint32_t> rgb(static_cast<size_t>(w * h), 0xFFFFFFU);
    for (int r = 0; r < h; ++r) {
        for (int c = 0; c < w; ++c) {
            uint32_t v = 0xFFFFFFU;
            if (c < 3) {
                v = 0xFF0000U;
            } else if (c == 3) {
                v = 0;
            } else if (c < 7) {
                v = 0x0000FFU;
            } else if (c == 7) {
                v = 0xFFFFFFU;
            } else {
                v = 0xFF0000U;
            }
            rgb[static_cast<size_t>(r * w + c)] = v;
        }
    }
    const GroundTruthRooms gt = groundTruthFromColour(rgb, w, h);
    EXPECT_EQ(gt.count, 4);
    EXPECT_NE(gt.roomOf[0], gt.roomOf[static_cast<size_t>(w - 1)]);
    EXPECT_EQ(gt.roomOf[3], 0);
    EXPECT_EQ(gt.roomOf[7], 0);
    EXPECT_GT(gt.roomOf[5], 0);
    // Diagonal: two pixels of one colour touching at a corner are one region.
    std::vector<uint32_t> diag(16, 0xFFFFFFU);
    diag[0] = 0x123456U;
    diag[5] = 0x123456U;
    EXPECT_EQ(groundTruthFromColour(diag, 4, 4).count, 2);
    EXPECT_THROW(groundTruthFromColour(diag, 5, 4), InputError);
}

TEST(EvalColour, LoadsColourImages) {
    // The Bormann-style fixture is grey: white regions are white, i.e. no room in the colour reading.
    int w = 0;
    int h = 0;
    const std::vector<uint32_t> rgb = loadColourImage(AG_SOURCE_DIR "/tests/data/good/genset/floor_a_gt.png", w, h);
    EXPECT_EQ(w, 160);
    EXPECT_EQ(h, 100);
    EXPECT_EQ(rgb[static_cast<size_t>(30 * w + 27)], 0xFFFFFFU);
    EXPECT_EQ(rgb[0], 0U);
    EXPECT_EQ(groundTruthFromColour(rgb, w, h).count, 1);
    EXPECT_THROW(loadColourImage(AG_SOURCE_DIR "/tests/data/bad/text.png", w, h), InputError);
    EXPECT_THROW(loadColourImage(AG_SOURCE_DIR "/tests/data/good/no_such.png", w, h), InputError);
}

TEST(EvalKinds, LoadsTheFixtures) {
    const std::vector<GtKindRoom> rooms = loadGtKinds(AG_SOURCE_DIR "/tests/data/good/genset/floor_a_gt.json");
    ASSERT_EQ(rooms.size(), 4U);
    EXPECT_FALSE(rooms[0].corridor);
    EXPECT_TRUE(rooms[3].corridor);
    EXPECT_EQ(rooms[3].x, 80);
    EXPECT_EQ(rooms[3].y, 80);
    const std::vector<int8_t> kinds = loadAreaKinds(AG_SOURCE_DIR "/tests/data/good/kinds_areagraph.json");
    EXPECT_EQ(kinds[1], 0);
    EXPECT_EQ(kinds[2], 1);
    EXPECT_EQ(kinds[3], -1);
    EXPECT_EQ(kinds[4], 0);
    EXPECT_EQ(kinds[0], -1);
    // Each is the other's wrong file.
    EXPECT_THROW(loadGtKinds(AG_SOURCE_DIR "/tests/data/good/kinds_areagraph.json"), InputError);
    EXPECT_THROW(loadAreaKinds(AG_SOURCE_DIR "/tests/data/good/genset/floor_a_gt.json"), InputError);
    EXPECT_THROW(loadAreaKinds(AG_SOURCE_DIR "/tests/data/good/no_such.json"), InputError);
}

TEST(EvalKinds, CorridorsByTheirBestSegment) {
    // Four rooms of 30 x 10 in a row: GT kinds room, corridor, corridor, room.
    const RoomRow row{4, 30, 10};
    const GroundTruthRooms gt = groundTruthFromGrey(row.gt(), row.width(), row.h);
    const std::vector<GtKindRoom> rooms = {{0, false, 5, 5}, {1, true, 35, 5}, {2, true, 65, 5}, {3, false, 100, 5}};
    // Segments: 1 = room 0 (a corridor area: a room taken for a corridor), 2 = rooms 1 and 2 together (corridor;
    // IoU 300 / 620 < 0.5: no match, but it is their best segment), 3 = room 3 (room).
    const std::vector<uint16_t> labels = row.labels([&](int c) -> uint16_t {
        const int r = c / 31;
        return r == 0 ? 1 : (r == 3 ? 3 : 2);
    });
    const SegmentationDetail d = scoreRooms(gt, labels, 100);
    std::vector<int8_t> kind(65536, -1);
    kind[1] = 1;
    kind[2] = 1;
    kind[3] = 0;
    const KindScore k = scoreKinds(gt, d, rooms, kind, "gt.json", "areagraph.json");
    EXPECT_EQ(k.gtCorridors, 2);
    EXPECT_EQ(k.corridorsRight, 2);
    EXPECT_DOUBLE_EQ(k.corridorAccuracy, 1.0);
    EXPECT_EQ(k.gtKindRooms, 2);
    EXPECT_EQ(k.roomsAsCorridor, 1);
    // The merged segment a room: both corridors wrong.
    kind[2] = 0;
    EXPECT_EQ(scoreKinds(gt, d, rooms, kind, "gt.json", "areagraph.json").corridorsRight, 0);
    // No kind for a label that occurs: the areagraph.json does not belong to the labels.
    kind[2] = -1;
    EXPECT_THROW(scoreKinds(gt, d, rooms, kind, "gt.json", "areagraph.json"), InputError);
    kind[2] = 1;
    // A point on a wall, or outside the image.
    EXPECT_THROW(scoreKinds(gt, d, {{7, true, 30, 5}}, kind, "gt.json", "a.json"), InputError);
    EXPECT_THROW(scoreKinds(gt, d, {{7, true, 30, 50}}, kind, "gt.json", "a.json"), InputError);
    // No corridors: accuracy undefined.
    EXPECT_TRUE(std::isnan(scoreKinds(gt, d, {rooms[0]}, kind, "gt.json", "a.json").corridorAccuracy));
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

namespace ag {
namespace {

// Three rooms in a row, 20 x 10 each, separated by one-pixel walls (columns 20 and 41): rooms 1 and 2 are one
// segment (a merge), room 3 is cut into two segments (a split), and the second of them also covers the wall
// column before room 3 (segment cells outside every room).
TEST(EvalErrors, MergedSplitAndOutsideAreClassified) {
    const int w = 62;
    const int h = 10;
    std::vector<uint8_t> gt(static_cast<size_t>(w * h), 255);
    std::vector<uint16_t> labels(static_cast<size_t>(w * h), 0);
    for (int r = 0; r < h; ++r) {
        for (int c = 0; c < w; ++c) {
            const size_t i = static_cast<size_t>(r * w + c);
            if (c == 20 || c == 41) {
                gt[i] = 0;
            }
            if (c < 41 && c != 20) {
                labels[i] = 1;
            } else if (c >= 41) {
                labels[i] = c < 52 ? 3 : 2; // wall column 41 and room 3's first ten columns: segment 3
            }
        }
    }
    const GroundTruthRooms rooms = groundTruthFromGrey(gt, w, h);
    ASSERT_EQ(rooms.count, 4);
    const SegmentationErrors e = classifyErrors(rooms, labels, 50);
    ASSERT_EQ(e.rooms.size(), 3U);
    EXPECT_EQ(e.mergedRooms, 2);
    EXPECT_EQ(e.splitRooms, 1);
    EXPECT_EQ(e.outsidePixels, 10); // the wall column under segment 3
    EXPECT_EQ(e.rooms[0].mergedWith, std::vector<int>{2});
    EXPECT_EQ(e.rooms[1].mergedWith, std::vector<int>{1});
    EXPECT_TRUE(e.rooms[0].splitInto.empty());
    EXPECT_EQ(e.rooms[2].splitInto, (std::vector<uint16_t>{2, 3}));
    EXPECT_TRUE(e.rooms[2].mergedWith.empty());
    EXPECT_DOUBLE_EQ(e.rooms[0].recall, 1.0);
    EXPECT_DOUBLE_EQ(e.rooms[0].precision, 0.5);
    EXPECT_DOUBLE_EQ(e.rooms[0].iou, 0.5);
    // Room 3's best segment: 10 of its columns each; the lower label wins the tie.
    EXPECT_EQ(e.rooms[2].best, 2);
    auto at = [&](int c, int r) { return static_cast<SegmentationError>(e.pixels[static_cast<size_t>(r * w + c)]); };
    EXPECT_EQ(at(5, 3), SegmentationError::kMerged);
    EXPECT_EQ(at(30, 3), SegmentationError::kMerged);
    EXPECT_EQ(at(20, 3), SegmentationError::kNone); // wall, unlabelled
    EXPECT_EQ(at(41, 3), SegmentationError::kOutside);
    EXPECT_EQ(at(45, 3), SegmentationError::kSplit);
    EXPECT_EQ(at(55, 3), SegmentationError::kSplit);
    // One outline per room, around its pixels; label points inside their rooms.
    ASSERT_EQ(e.outlines.size(), 3U);
    for (size_t k = 0; k < 3; ++k) {
        ASSERT_EQ(e.outlines[k].size(), 1U);
        const Point2 p = e.rooms[k].labelPoint;
        EXPECT_EQ(rooms.roomOf[static_cast<size_t>(p.y) * w + static_cast<size_t>(p.x)], e.rooms[k].room);
        for (const Point2 &q : e.outlines[k][0]) {
            EXPECT_EQ(rooms.roomOf[static_cast<size_t>(q.y) * w + static_cast<size_t>(q.x)], e.rooms[k].room);
        }
    }
}

TEST(EvalErrors, PerfectSegmentationHasNoErrors) {
    const TwoRooms t{20, 30, 10};
    std::vector<uint16_t> labels = t.split(20, 1, 2);
    for (int r = 0; r < t.h; ++r) {
        labels[static_cast<size_t>(r * t.width() + 20)] = 0;
    }
    const SegmentationErrors e = classifyErrors(groundTruthFromGrey(t.gt(), t.width(), t.h), labels);
    EXPECT_EQ(e.mergedRooms, 0);
    EXPECT_EQ(e.splitRooms, 0);
    EXPECT_EQ(e.outsidePixels, 0);
    for (size_t i = 0; i < e.pixels.size(); ++i) {
        EXPECT_EQ(e.pixels[i],
                  static_cast<uint8_t>(labels[i] != 0 ? SegmentationError::kCorrect : SegmentationError::kNone));
    }
    EXPECT_THROW(classifyErrors(groundTruthFromGrey(t.gt(), t.width(), t.h), std::vector<uint16_t>(3, 0)), InputError);
}

} // namespace
} // namespace ag
