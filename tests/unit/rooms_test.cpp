#include "ag/preprocess.hpp"
#include "ag/rooms.hpp"
#include "floorplan.hpp"

#include <gtest/gtest.h>

namespace ag {
namespace {

RoomSet rooms(const OccupancyGrid &g, RoomParams rp = {}) {
    const CleanGrid clean = preprocess(g, PreprocessParams{}, true);
    const VoronoiResult v = buildTopology(clean, VoronoiParams{});
    return findRooms(clean, v, VoronoiParams{}, rp);
}

TEST(Rooms, AutoAlphaClosesTheDoorBetweenTwoRooms) {
    const RoomSet rs = rooms(test::twoRooms(0.9));
    EXPECT_EQ(rs.alphaSource, "auto");
    EXPECT_TRUE(rs.perNeck);
    EXPECT_EQ(rs.rooms.size(), 2u);
    // R must exceed the door half width (9 px) and stay far below the room half width (40 px).
    EXPECT_GT(rs.radiusPx, 9.0);
    EXPECT_LT(rs.radiusPx, 20.0);
    EXPECT_FALSE(rs.neckClearancesPx.empty());
    EXPECT_NE(rs.alphaReason.find("neck"), std::string::npos);
}

TEST(Rooms, WidthsFollowThePaperFormula) {
    RoomParams rp;
    rp.doorWidthM = 0.9;
    rp.corridorWidthM = 2.0;
    const RoomSet rs = rooms(test::twoRooms(0.9), rp);
    EXPECT_EQ(rs.alphaSource, "widths");
    EXPECT_NEAR(rs.radiusPx, (0.9 + 0.1) / 2 / 0.05, 1e-9); // 10 px
    EXPECT_NEAR(rs.alphaPx2, 100.0, 1e-9);
    EXPECT_EQ(rs.rooms.size(), 2u);
}

TEST(Rooms, DoorWiderThanTheDiskJoinsTheRooms) {
    RoomParams rp;
    rp.alphaRadiusM = 0.3; // disk 0.6 m passes a 0.9 m door
    const RoomSet rs = rooms(test::twoRooms(0.9), rp);
    EXPECT_EQ(rs.alphaSource, "explicit");
    EXPECT_EQ(rs.rooms.size(), 1u);
}

TEST(Rooms, FurnitureDoesNotSplitARoom) {
    test::FloorPlan p(6.0, 4.0);
    p.wall(1.0, 1.7, 5.0, 2.3); // a 4 x 0.6 m table leaves 1.7 m on each side...
    p.wall(1.0, 0.0, 1.6, 1.0); // ...and a cupboard leaves a 0.7 m gap to it
    RoomParams rp;
    rp.alphaRadiusM = 0.5;
    rp.clutterMaxAreaM2 = 0.0; // furniture counted as walls: the gap splits the room
    const auto withWalls = rooms(p.g, rp).rooms.size();
    rp.clutterMaxAreaM2 = 3.0;
    rp.wallMinElongation = 10.0;
    const auto withoutClutter = rooms(p.g, rp).rooms.size();
    EXPECT_EQ(withoutClutter, 1u);
    EXPECT_GE(withWalls, withoutClutter);
}

TEST(Rooms, EveryRoomFaceLiesInFreeSpaceAndRoomsHaveOutlines) {
    const RoomSet rs = rooms(test::corridorWithRooms());
    EXPECT_EQ(rs.rooms.size(), 4u); // three rooms and the corridor
    for (const AlphaRoom &r : rs.rooms) {
        EXPECT_FALSE(r.outlines.empty());
        EXPECT_GT(r.areaPx, 0.0);
    }
}

/// Four 4 x 2.5 m rooms above a 1.2 m corridor (y 2.6..3.8), each open onto it through 1.7 m between wall
/// stubs: openings wider than the corridor and 0.68 x the room's widest circle, so no ratio of widths makes
/// them doors.
OccupancyGrid cubicles() {
    test::FloorPlan p(16.1, 3.8);
    p.wall(0, 2.5, 16.1, 2.6);
    for (double x : {4.0, 8.0, 12.0}) {
        p.wall(x, 0, x + 0.1, 2.5);
    }
    for (double x : {1.2, 5.2, 9.2, 13.2}) {
        p.open(x, 2.5, x + 1.7, 2.6);
    }
    return p.g;
}

TEST(Rooms, OpeningsBetweenWallStubsAreDoorsHoweverWide) {
    const RoomSet rs = rooms(cubicles());
    EXPECT_EQ(rs.rooms.size(), 5u); // four cubicles and the corridor
    RoomParams off;
    off.wallGapReachM = 0; // widths alone: the cubicles open onto the corridor too widely
    EXPECT_LT(rooms(cubicles(), off).rooms.size(), 5u);
}

TEST(Rooms, ACorridorBetweenAlignedWallsIsNotCutAcross) {
    // Rooms above and below a 2 m corridor (y 4..6) with their partitions in line across it (x = 4, 8) and 0.9 m
    // doors mid-room: a line across the corridor from partition to partition has walls running on along it
    // beyond both ends, but the corridor runs on past both ends on each side: one corridor, three rooms a side.
    test::FloorPlan p(12.2, 10.0);
    p.wall(0, 4.0, 12.2, 4.1).wall(0, 5.9, 12.2, 6.0);
    for (double x : {4.0, 8.1}) {
        p.wall(x, 0, x + 0.1, 4.0).wall(x, 6.0, x + 0.1, 10.0);
    }
    for (double x : {1.5, 5.5, 9.5}) {
        p.open(x, 4.0, x + 0.9, 4.1).open(x, 5.9, x + 0.9, 6.0);
    }
    const RoomSet rs = rooms(p.g);
    EXPECT_EQ(rs.rooms.size(), 7u);
}

} // namespace
} // namespace ag
