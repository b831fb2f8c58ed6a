#include "ag/pipeline.hpp"
#include "floorplan.hpp"

#include <algorithm>
#include <gtest/gtest.h>

namespace ag {
namespace {

PipelineResult run(const OccupancyGrid &g, Params p = {}) {
    BuildContext ctx;
    return runPipeline(g, p, ctx);
}

TEST(AreaGraph, TwoRoomsAndADoorGiveTwoAreasAndOnePassageAtTheDoor) {
    const PipelineResult r = run(test::twoRooms(0.9));
    const AreaGraph &ag = r.areaGraph;
    ASSERT_EQ(ag.areas.size(), 2u);
    ASSERT_EQ(ag.passages.size(), 1u);
    const Passage &ps = ag.passages[0];
    // The passage line runs across the door in the wall x = 80..82 px, jamb to jamb (y = 30..48 px).
    EXPECT_NEAR(ps.center.x, 81.0, 2.0);
    EXPECT_NEAR(ps.widthM, 0.9, 0.15);
    EXPECT_NE(ps.areaA, ps.areaB);
    EXPECT_EQ(ag.areas[0].neighbours, std::vector<int32_t>{1});
    EXPECT_EQ(ag.areas[1].neighbours, std::vector<int32_t>{0});
    EXPECT_NEAR(ag.areas[0].areaM2 + ag.areas[1].areaM2, 2 * 3.9 * 3.85, 1.0);
}

TEST(AreaGraph, EveryFreeCellBelongsToAnArea) {
    const OccupancyGrid g = test::corridorWithRooms();
    const PipelineResult r = run(g);
    long freeCells = 0;
    long labelled = 0;
    for (size_t i = 0; i < g.cells.size(); ++i) {
        freeCells += g.cells[i] == Cell::kFree;
        labelled += r.areaGraph.labels[i] >= 0;
        if (g.cells[i] != Cell::kFree) {
            EXPECT_EQ(r.areaGraph.labels[i], -1);
        }
    }
    EXPECT_EQ(labelled, freeCells);
}

TEST(AreaGraph, CorridorWithThreeRoomsIsAStar) {
    const PipelineResult r = run(test::corridorWithRooms());
    const AreaGraph &ag = r.areaGraph;
    ASSERT_EQ(ag.areas.size(), 4u);
    EXPECT_EQ(ag.passages.size(), 3u);
    int hubs = 0;
    for (const Area &a : ag.areas) {
        hubs += a.neighbours.size() == 3;
        EXPECT_FALSE(a.polygons.empty());
    }
    EXPECT_EQ(hubs, 1);
}

/// Number of distinct labels on the centre line of the corridor of narrowCorridorWideDoors (y = 3.7 m) between
/// x0 and x1 [m].
size_t corridorPieces(const PipelineResult &r, double x0, double x1) {
    const AreaGraph &ag = r.areaGraph;
    const double res = ag.meta.resolutionM;
    const int row = static_cast<int>(3.7 / res);
    std::vector<int32_t> seen;
    for (int c = static_cast<int>(x0 / res); c < static_cast<int>(x1 / res); ++c) {
        const int32_t l = ag.labels[static_cast<size_t>(row) * ag.meta.width + c];
        if (l >= 0 && std::find(seen.begin(), seen.end(), l) == seen.end()) {
            seen.push_back(l);
        }
    }
    return seen.size();
}

TEST(AreaGraph, CorridorJunctionsAtWideDoorsStayPartOfTheCorridor) {
    const OccupancyGrid g = test::narrowCorridorWideDoors();
    const PipelineResult r = run(g);
    // The doors are as wide as the corridor; still the whole corridor is one area.
    EXPECT_EQ(corridorPieces(r, 0.1, 16.0), 1u);
    // Every room keeps its own area: the eight rooms are eight different areas, none of them the corridor's.
    const AreaGraph &ag = r.areaGraph;
    const int corridor = ag.labels[static_cast<size_t>(3.7 / 0.05) * ag.meta.width + static_cast<int>(8.0 / 0.05)];
    std::vector<int32_t> roomLabels;
    for (const double x : {2.0, 6.0, 10.0, 14.0}) {
        for (const double y : {1.5, 6.0}) {
            const int32_t l = ag.labels[static_cast<size_t>(y / 0.05) * ag.meta.width + static_cast<int>(x / 0.05)];
            EXPECT_NE(l, corridor) << x << ", " << y;
            EXPECT_EQ(std::find(roomLabels.begin(), roomLabels.end(), l), roomLabels.end()) << x << ", " << y;
            roomLabels.push_back(l);
        }
    }
    // Per-neck alpha needs no junction rule: the doors are as wide as the corridor, but each is a neck between
    // a room much wider than it and the corridor, which widens beyond it where the doors meet it. The corridor is
    // one region of the filtration, the rooms eight more.
    Params off;
    off.areas.junctionMaxDisks = 0.0;
    const PipelineResult r2 = run(g, off);
    EXPECT_EQ(corridorPieces(r2, 0.1, 16.0), 1u);
    EXPECT_EQ(r2.rooms.rooms.size(), 9u);
    EXPECT_TRUE(r2.rooms.perNeck);
}

/// The area under point (x, y) [m].
const Area &areaAt(const PipelineResult &r, double x, double y) {
    const AreaGraph &ag = r.areaGraph;
    const double res = ag.meta.resolutionM;
    const int32_t l = ag.labels[static_cast<size_t>(y / res) * ag.meta.width + static_cast<int>(x / res)];
    return ag.areas.at(static_cast<size_t>(l));
}

/// The three 3 m cubicles of the cubicle-row scenes (x 0..3, 3..6, 6..9, probed at their middles at height
/// `cubicleY`) are each apart from the corridor (probed at (4.5, corridorY)) and from their neighbours.
void expectCubiclesApartFromTheCorridorAndEachOther(const PipelineResult &r, double corridorY, double cubicleY) {
    const int32_t corridor = areaAt(r, 4.5, corridorY).id;
    std::vector<int32_t> cubicles;
    for (const double x : {1.5, 4.5, 7.5}) {
        cubicles.push_back(areaAt(r, x, cubicleY).id);
        EXPECT_NE(cubicles.back(), corridor) << x;
    }
    EXPECT_NE(cubicles[0], cubicles[1]);
    EXPECT_NE(cubicles[1], cubicles[2]);
}

TEST(AreaGraph, AFurnishedRoomBetweenTwoRoomsIsARoomAndTheCorridorACorridor) {
    // Three 4 x 4 m rooms in a row with 0.9 m doors between them; the middle one joins the other two and is
    // full of furniture (0.4 m boxes, 0.6 m apart). Measured with the furniture, its typical width (4 x mean
    // distance to an obstacle) and widest circle are those of the gaps between boxes, and it reads as a long
    // strip; measured on the structure it is the square it is.
    test::FloorPlan p(12.2, 4.0);
    for (double x : {4.0, 8.1}) {
        p.wall(x, 0, x + 0.1, 4.0).open(x, 1.5, x + 0.1, 2.4);
    }
    for (double x = 4.9; x < 7.6; x += 1.0) {
        for (double y = 0.5; y < 3.6; y += 1.0) {
            p.wall(x, y, x + 0.4, y + 0.4);
        }
    }
    const PipelineResult r = run(p.g);
    const Area &mid = areaAt(r, 4.6, 2.0);
    EXPECT_EQ(mid.neighbours.size(), 2u);
    EXPECT_EQ(mid.kind, AreaKind::kRoom);
    EXPECT_EQ(areaAt(r, 2.0, 2.0).kind, AreaKind::kRoom);
    // A 2 m wide, 12 m long corridor that joins three rooms is a corridor.
    const PipelineResult c = run(test::corridorWithRooms());
    EXPECT_EQ(areaAt(c, 6.0, 5.0).kind, AreaKind::kCorridor);
    EXPECT_EQ(areaAt(c, 2.0, 2.0).kind, AreaKind::kRoom);
}

TEST(AreaGraph, AWardWithFreeStandingBedsBetweenTwoRoomsIsARoom) {
    // A 6 x 6 m ward between two 5 x 6 m rooms, with 0.9 m doors to both. Six 0.9 x 2 m beds (1.8 m^2, more than
    // clutter) stand free in two rows, 0.6 m from the walls. Measured to every structure obstacle the ward's
    // typical width is that of the 0.8 m aisles between the beds, and its widest circle as narrow: it read as a
    // corridor 40 times as long as wide. Its width is measured to what bounds it, the walls; the beds, each an
    // obstacle with only the ward around it, do not. So it is the square it is, and a room.
    test::FloorPlan p(16.2, 6.0);
    p.wall(5.0, 0, 5.1, 6.0).open(5.0, 2.55, 5.1, 3.45);
    p.wall(11.1, 0, 11.2, 6.0).open(11.1, 2.55, 11.2, 3.45);
    for (const double x : {6.0, 7.7, 9.4}) {
        p.wall(x, 0.6, x + 0.9, 2.6).wall(x, 3.4, x + 0.9, 5.4);
    }
    const PipelineResult r = run(p.g);
    const Area &ward = areaAt(r, 5.5, 3.0);
    for (const double x : {5.5, 7.3, 9.0, 10.7}) {
        for (const double y : {0.3, 3.0, 5.7}) {
            EXPECT_EQ(areaAt(r, x, y).id, ward.id) << x << ", " << y;
        }
    }
    ASSERT_EQ(ward.neighbours.size(), 2u);
    EXPECT_EQ(ward.kind, AreaKind::kRoom);
    EXPECT_EQ(areaAt(r, 2.5, 3.0).kind, AreaKind::kRoom);
    EXPECT_EQ(areaAt(r, 13.7, 3.0).kind, AreaKind::kRoom);
}

TEST(AreaGraph, ACorridorBetweenTwoHallsIsItsOwnArea) {
    // Two 8 x 8 m halls joined by a 1.2 m wide, 6 m long corridor. Its narrowest cross-section is a door neck
    // (much narrower than either hall); cut there alone, each half of the corridor would join a hall.
    test::FloorPlan p(22.2, 8.0);
    p.wall(8.0, 0, 14.2, 3.4).wall(8.0, 4.6, 14.2, 8.0);
    const PipelineResult r = run(p.g);
    const Area &corridor = areaAt(r, 11.1, 4.0);
    EXPECT_NE(corridor.id, areaAt(r, 4.0, 4.0).id);
    EXPECT_NE(corridor.id, areaAt(r, 18.0, 4.0).id);
    EXPECT_NE(areaAt(r, 4.0, 4.0).id, areaAt(r, 18.0, 4.0).id);
    for (const double x : {8.3, 9.5, 12.7, 13.9}) {
        EXPECT_EQ(areaAt(r, x, 4.0).id, corridor.id) << x;
    }
    EXPECT_NEAR(corridor.areaM2, 1.2 * 6.2, 1.5);
    EXPECT_EQ(corridor.kind, AreaKind::kCorridor);
    // Without the rule the corridor is halved between the halls.
    Params off;
    off.rooms.tubeRatio = 0.0;
    const PipelineResult r2 = run(p.g, off);
    EXPECT_EQ(r2.areaGraph.areas.size(), 2u);
}

TEST(AreaGraph, ALineFromAPartitionsTipToADoorJambIsNoWallGap) {
    // Two rooms above a corridor (y 4.15..6). The 0.25 m partition between them stops 0.7 m short of the
    // corridor wall, and the left room's 0.9 m door ends 0.2 m left of it. A line from the partition's tip to
    // the door's far jamb crosses the end of the partition at a slant: it runs through occupied cells there,
    // as a wall gap's line does, but the partition's faces do not run along it. Taken for a wall gap it would
    // leave the left room no door to the corridor.
    test::FloorPlan p(8.15, 6.0);
    p.wall(0, 4.0, 8.15, 4.15).wall(4.0, 0, 4.25, 3.3);
    p.open(2.9, 4.0, 3.8, 4.15).open(6.0, 4.0, 6.9, 4.15);
    const PipelineResult r = run(p.g);
    const Area &left = areaAt(r, 2.0, 2.0);
    const Area &right = areaAt(r, 6.0, 2.0);
    const Area &corridor = areaAt(r, 4.0, 5.2);
    ASSERT_EQ(r.areaGraph.areas.size(), 3u);
    EXPECT_EQ(left.neighbours, (std::vector<int32_t>{right.id, corridor.id}));
    EXPECT_EQ(areaAt(r, 3.35, 3.8).id, left.id); // in front of its door
    EXPECT_EQ(corridor.kind, AreaKind::kCorridor);
    auto doorsBetween = [](const PipelineResult &res, int32_t a, int32_t b) {
        return std::count_if(res.areaGraph.passages.begin(), res.areaGraph.passages.end(), [&](const Passage &ps) {
            return ps.kind == PassageKind::kDoor &&
                   ((ps.areaA == a && ps.areaB == b) || (ps.areaA == b && ps.areaB == a));
        });
    };
    EXPECT_EQ(doorsBetween(r, left.id, corridor.id), 1);
    // Either test alone refuses the slanted line: the wall's faces do not run along it, and it leaves the
    // partition through a face. Without both it is a wall gap, and the left room has no door to the corridor
    // (only a contact along the doorway's edge).
    auto leftDoors = [&](double maxSlant, bool leavesThroughEnd) {
        Params q;
        q.rooms.wallGapMaxSlant = maxSlant;
        q.rooms.wallGapLeavesThroughEnd = leavesThroughEnd;
        const PipelineResult r2 = run(p.g, q);
        return doorsBetween(r2, areaAt(r2, 2.0, 2.0).id, areaAt(r2, 4.0, 5.2).id);
    };
    EXPECT_EQ(leftDoors(0.6, false), 1);
    EXPECT_EQ(leftDoors(0.0, true), 1);
    EXPECT_EQ(leftDoors(0.0, false), 0);
}

TEST(AreaGraph, RoomsOpenWiderThanTheCorridorDoNotCutIt) {
    // A 1.3 m corridor (y 3.1..4.4) with four 4 m rooms above it, each open onto it through 2.6 m between wall
    // stubs, and four below with 0.9 m doors. The empty circles that fill a wide opening are wider than the
    // corridor; counted as the corridor's width they make every plain stretch of it a neck between two wide
    // spaces. They span the wall gap's line, and count only with their part on one side of it.
    test::FloorPlan p(16.1, 7.5);
    p.wall(0, 3.0, 16.1, 3.1).wall(0, 4.4, 16.1, 4.5);
    for (const double x : {4.0, 8.0, 12.0}) {
        p.wall(x, 0, x + 0.1, 3.0).wall(x, 4.5, x + 0.1, 7.5);
    }
    for (const double x : {0.0, 4.0, 8.0, 12.0}) {
        p.open(x + 0.75, 3.0, x + 3.35, 3.1).open(x + 2.6, 4.4, x + 3.5, 4.5);
    }
    const PipelineResult r = run(p.g);
    const Area &corridor = areaAt(r, 8.0, 3.75);
    for (double x = 0.5; x < 15.6; x += 0.5) {
        EXPECT_EQ(areaAt(r, x, 3.75).id, corridor.id) << x;
    }
    EXPECT_EQ(corridor.kind, AreaKind::kCorridor);
    EXPECT_EQ(corridor.neighbours.size(), 8u);
    EXPECT_EQ(r.areaGraph.areas.size(), 9u);
}

TEST(AreaGraph, AnOpeningFromAWallStubToAPartitionsEndIsAWallGap) {
    // Two 3 m wide cubicles below a 2 m corridor (y 0..2). Their front wall is only a 0.8 m stub at each outer
    // corner; the partition between them (x 3.05..3.15) ends on the front line. Each cubicle's opening runs
    // from a stub's tip, where the wall runs on along the opening's line, to the partition's end, where the
    // wall runs away from it: a gap in the front wall all the same, and each cubicle its own area.
    test::FloorPlan p(6.2, 5.0);
    p.wall(0, 2.0, 0.8, 2.1).wall(5.4, 2.0, 6.2, 2.1).wall(3.05, 2.0, 3.15, 5.0);
    const PipelineResult r = run(p.g);
    const int32_t corridor = areaAt(r, 3.1, 1.0).id;
    const int32_t left = areaAt(r, 1.5, 3.5).id;
    const int32_t right = areaAt(r, 4.6, 3.5).id;
    EXPECT_NE(left, corridor);
    EXPECT_NE(right, corridor);
    EXPECT_NE(left, right);
    EXPECT_EQ(r.areaGraph.areas.size(), 3u);
}

TEST(AreaGraph, ACubicleOpenFromAStubToItsSideWallIsItsOwnArea) {
    // Three 3 m deep cubicles below a 1.3 m corridor (y 0..1.3), each open onto it over 1.5-2.2 m, wider than the
    // corridor. The front wall (y 1.3..1.4) is a stub at each outer corner and a 0.5 m stub right of each 0.3 m
    // partition. So the left two cubicles' openings end at their side wall's partition, where the front wall
    // runs on along the opening's line while the partition leaves it: a T jamb. Without T jambs the middle
    // cubicle's opening is no wall gap (the partition blocks one face of the wall for the whole reach beyond the
    // jamb), and it joins the corridor: the corridor is narrower than the opening, so there is no neck either.
    test::FloorPlan p(9.0, 4.4);
    p.wall(0, 1.3, 0.8, 1.4).wall(8.2, 1.3, 9.0, 1.4);
    for (const double x : {3.0, 6.0}) {
        p.wall(x, 1.3, x + 0.3, 4.4).wall(x + 0.3, 1.3, x + 0.8, 1.4);
    }
    const PipelineResult r = run(p.g);
    expectCubiclesApartFromTheCorridorAndEachOther(r, 0.65, 2.9);
    const int32_t corridor = areaAt(r, 4.5, 0.65).id;
    EXPECT_EQ(areaAt(r, 0.5, 0.65).id, corridor);
    EXPECT_EQ(areaAt(r, 8.5, 0.65).id, corridor);
    EXPECT_EQ(r.areaGraph.areas.size(), 4u);
    Params off;
    off.rooms.wallGapTeeStemM = 0.0;
    const PipelineResult r2 = run(p.g, off);
    const int32_t corridor2 = areaAt(r2, 4.5, 0.65).id;
    EXPECT_EQ(areaAt(r2, 4.5, 2.9).id, corridor2);
}

TEST(AreaGraph, ATJambMayStickOutALittleBeyondThePartition) {
    // The cubicles of ACubicleOpenFromAStubToItsSideWallIsItsOwnArea, but each front stub also sticks out 0.15 m
    // on the opening's side of its partition (0.1 m partitions): the partition leaves the wall three cells beyond
    // the jamb, within the jamb test's reach. Before, a T had to start within a cell of the jamb; the partition
    // blocked one face for most of the reach, and the middle cubicle joined the corridor.
    test::FloorPlan p(9.0, 4.4);
    p.wall(0, 1.3, 0.8, 1.4).wall(8.2, 1.3, 9.0, 1.4);
    for (const double x : {3.0, 6.0}) {
        p.wall(x, 1.3, x + 0.1, 4.4).wall(x - 0.15, 1.3, x + 0.6, 1.4);
    }
    const PipelineResult r = run(p.g);
    expectCubiclesApartFromTheCorridorAndEachOther(r, 0.65, 2.9);
    EXPECT_EQ(r.areaGraph.areas.size(), 4u);
}

TEST(AreaGraph, AFreeStandingTOfPartitionsIsWallNotClutter) {
    // Three 3 m cubicles below a 1.5 m corridor (y 0..1.5), their back wall the map's edge at y 4.5. Each
    // partition between two cubicles (x 3.0..3.1 and 6.0..6.1) carries a 1.1 m stub of the front wall
    // (y 1.5..1.6) and has a 0.9 m door to its neighbour near the back wall (y 3.4..4.3). So partition and stub are
    // a free-standing T, 0.3 m^2, whose principal axes are alike (ratio under rooms.wall_min_elongation): as a
    // compact blob it would be furniture, and without it the cubicles' openings (1.8-2.4 m, wider than the
    // corridor) have no jambs and the cubicles join the corridor.
    test::FloorPlan p(9.1, 4.5);
    p.wall(0, 1.5, 0.8, 1.6).wall(8.3, 1.5, 9.1, 1.6);
    for (const double x : {3.0, 6.0}) {
        p.wall(x, 1.5, x + 0.1, 4.5).wall(x - 0.5, 1.5, x + 0.6, 1.6).open(x, 3.4, x + 0.1, 4.3);
    }
    const PipelineResult r = run(p.g);
    expectCubiclesApartFromTheCorridorAndEachOther(r, 0.75, 2.5);
    EXPECT_EQ(r.areaGraph.areas.size(), 4u);
    Params off;
    off.rooms.wallPieceMinLengthM = 0.0;
    const PipelineResult r2 = run(p.g, off);
    EXPECT_EQ(areaAt(r2, 4.5, 2.5).id, areaAt(r2, 4.5, 0.75).id);
}

TEST(AreaGraph, PinholesInAFreeStandingTOfPartitionsLeaveItAWall) {
    // The scene of AFreeStandingTOfPartitionsIsWallNotClutter at 0.025 m/cell, so its 0.1 m walls are four cells
    // thick, and each T has single free cells inside its partition and its stub, as laser scans leave them in
    // ragged walls. A hole makes a blob the outline of an object, but these are pinholes: no wider than the wall
    // less a cell on either side, in a T that covers a small part of its bounding box.
    // (The outer walls are 0.1 m thick too: a one-cell outline of the whole map would be a blob of under
    // rooms.clutter_max_area_m2 at this resolution.)
    test::FloorPlan p(9.1, 4.5, 0.025);
    p.wall(0, 0, 9.1, 0.1).wall(0, 4.4, 9.1, 4.5).wall(0, 0, 0.1, 4.5).wall(9.0, 0, 9.1, 4.5);
    p.wall(0, 1.5, 0.8, 1.6).wall(8.3, 1.5, 9.1, 1.6);
    for (const double x : {3.0, 6.0}) {
        p.wall(x, 1.5, x + 0.1, 4.5).wall(x - 0.5, 1.5, x + 0.6, 1.6).open(x, 3.4, x + 0.1, 4.3);
        for (const double y : {1.9, 2.4, 2.9}) {
            p.open(x + 0.025, y, x + 0.05, y + 0.025);
        }
        p.open(x - 0.3, 1.525, x - 0.275, 1.55).open(x + 0.4, 1.55, x + 0.425, 1.575);
    }
    const PipelineResult r = run(p.g);
    expectCubiclesApartFromTheCorridorAndEachOther(r, 0.75, 2.5);
    EXPECT_EQ(r.areaGraph.areas.size(), 4u);
    for (double y = 0.25; y < 4.5; y += 0.25) {
        std::string row;
        for (double x = 0.1; x < 9.1; x += 0.2) {
            const int32_t l =
                r.areaGraph
                    .labels[static_cast<size_t>(y / 0.025) * r.areaGraph.meta.width + static_cast<int>(x / 0.025)];
            row += l < 0 ? '#' : char('0' + l);
        }
        std::printf("%s\n", row.c_str());
    }
    // An L-shaped desk (arms 1.2 m long, 0.3 m deep) with the same pinholes is as thin and as long as a wall
    // piece, but compact: it covers 44 % of its bounding box. It stays furniture, so the structure has no
    // obstacle beside it (the clearance there is that of the room's walls, 1.4 m and more away).
    test::FloorPlan d(6.0, 4.0, 0.025);
    d.wall(0, 0, 6.0, 0.1).wall(0, 3.9, 6.0, 4.0).wall(0, 0, 0.1, 4.0).wall(5.9, 0, 6.0, 4.0);
    d.wall(2.4, 1.4, 3.6, 1.7).wall(2.4, 1.7, 2.7, 2.6);
    for (const double x : {2.9, 3.2}) {
        d.open(x, 1.55, x + 0.025, 1.575);
    }
    d.open(2.55, 2.1, 2.575, 2.125);
    const PipelineResult rd = run(d.g);
    const auto &clear = rd.rooms.structureClearancePx;
    const int w = d.g.meta.width;
    EXPECT_GT(clear[static_cast<size_t>(1.55 / 0.025) * w + static_cast<int>(3.65 / 0.025)], 40.0f);
}

TEST(AreaGraph, ARoomWallThatEndsAtABlockOfUnmappedSpaceIsAJamb) {
    // A 6 x 8 m room (x 0..6) and, right of it, a 1.2 m corridor (y 3.0..4.2) that runs 6 m away from it. Above
    // the corridor the room's 0.1 m wall (x 6.0..6.1) runs up to the map's edge; below it a solid block
    // (x 6.0..12, y 4.2..8, unmapped space filled in) begins in line with that wall. The corridor's mouth is as
    // wide as the corridor, so no neck ratio parts them; it is a wall gap whose lower jamb is the block's corner,
    // the block's face running on in line with the wall.
    // Above the corridor's 0.1 m wall (y 2.9..3.0) is a third room.
    test::FloorPlan p(12.0, 8.0);
    p.wall(6.0, 0, 6.1, 3.0).wall(6.1, 2.9, 12.0, 3.0).wall(6.0, 4.2, 12.0, 8.0);
    const PipelineResult r = run(p.g);
    EXPECT_NE(areaAt(r, 3.0, 4.0).id, areaAt(r, 9.0, 3.6).id);
    EXPECT_NE(areaAt(r, 9.0, 1.5).id, areaAt(r, 9.0, 3.6).id);
    EXPECT_EQ(r.areaGraph.areas.size(), 3u);
    for (double y = 0.5; y < 8; y += 1.0) {
        std::string row;
        for (double x = 0.5; x < 12; x += 0.5) {
            const int32_t l =
                r.areaGraph.labels[static_cast<size_t>(y / 0.05) * r.areaGraph.meta.width + static_cast<int>(x / 0.05)];
            row += l < 0 ? '#' : char('0' + l);
        }
        std::printf("%s\n", row.c_str());
    }
}

TEST(AreaGraph, AShortConnectorBetweenTwoHallsIsACorridor) {
    // Two 8.5 x 8 m halls joined by a 2 m wide, 3 m long passage (x 8.6..11.6, y 3.0..5.0) in 0.1 m walls. Its
    // mouths are wall gaps, so it is an area of its own; it is no longer than 1.5 x its width, so it is not
    // elongated, but it opens into both halls through its whole width: a corridor. (The spaces above and below
    // it, closed off, are rooms without passages.)
    test::FloorPlan p(20.2, 8.0);
    p.wall(8.5, 0, 8.6, 8.0).wall(11.6, 0, 11.7, 8.0).open(8.5, 3.0, 8.6, 5.0).open(11.6, 3.0, 11.7, 5.0);
    p.wall(8.6, 2.9, 11.6, 3.0).wall(8.6, 5.0, 11.6, 5.1);
    const PipelineResult r = run(p.g);
    const Area &connector = areaAt(r, 10.1, 4.0);
    EXPECT_EQ(connector.kind, AreaKind::kCorridor);
    EXPECT_EQ(connector.neighbours.size(), 2u);
    EXPECT_EQ(areaAt(r, 4.0, 4.0).kind, AreaKind::kRoom);
    EXPECT_EQ(areaAt(r, 16.0, 4.0).kind, AreaKind::kRoom);
    EXPECT_NE(areaAt(r, 4.0, 4.0).id, areaAt(r, 16.0, 4.0).id);
}

TEST(AreaGraph, ASideCorridorAndTheCorridorItMeetsAreOneArea) {
    // A 2 m corridor along the top (y 0..2) and a 1.5 m side corridor leaving it downwards (x 5..6.5, y 2.2..9),
    // with a room on either side of the side corridor, each with a 0.9 m door onto the top corridor. The side
    // corridor's mouth is a wall gap (the top corridor's wall runs on along it beyond both corners), but a
    // strip as wide as the gap leads away from it on one side and the corridor runs on along it on the other:
    // one corridor system, as benchmark ground truths draw it. The rooms stay apart.
    // Walls 0.2 m thick: with 0.1 m walls the mouth is no wall gap in the first place.
    test::FloorPlan p(12.0, 9.0);
    p.wall(0, 2.0, 5.0, 2.2).wall(6.5, 2.0, 12.0, 2.2).wall(4.8, 2.0, 5.0, 9.0).wall(6.5, 2.0, 6.7, 9.0);
    p.open(2.0, 2.0, 2.9, 2.2).open(9.0, 2.0, 9.9, 2.2);
    const PipelineResult r = run(p.g);
    const int32_t corridor = areaAt(r, 3.0, 1.0).id;
    EXPECT_EQ(areaAt(r, 5.75, 6.0).id, corridor);
    EXPECT_EQ(areaAt(r, 11.0, 1.0).id, corridor);
    EXPECT_NE(areaAt(r, 2.5, 6.0).id, corridor);
    EXPECT_NE(areaAt(r, 9.5, 6.0).id, corridor);
    EXPECT_EQ(r.areaGraph.areas.size(), 3u);
    Params off;
    off.rooms.joinCorridorMouths = false;
    const PipelineResult r2 = run(p.g, off);
    EXPECT_NE(areaAt(r2, 5.75, 6.0).id, areaAt(r2, 3.0, 1.0).id);
}

TEST(AreaGraph, ALineFromABranchCornerAcrossTheCorridorToADoorJambIsNoDoor) {
    // A 1.8 m corridor (y 2.16..3.96) between a 0.36 m top wall and a 0.3 m bottom wall. A 1.56 m side branch
    // leaves it upwards between 0.3 m walls (x 1.08..1.38 and 2.94..3.24), with a room on either side of it, and a
    // 1.2 m door (x 1.68..2.88) leads from the corridor into a room below. The line down the branch's right wall
    // face, across the corridor, to the door's right jamb has a T at its top (the branch wall running on, the top
    // wall leaving it) and a wall's end at its bottom (the jamb): a wall gap with a jamb at neither end. The
    // corridor is no wider on either side of it, so it is no door, and the corridor stays one area.
    test::FloorPlan p(6.0, 7.0);
    p.wall(0, 1.8, 1.38, 2.16).wall(2.94, 1.8, 6.0, 2.16).wall(1.08, 0, 1.38, 1.8).wall(2.94, 0, 3.24, 1.8);
    p.open(1.08, 0.6, 1.38, 1.5).open(2.94, 0.6, 3.24, 1.5);
    p.wall(0, 3.96, 6.0, 4.26).open(1.68, 3.96, 2.88, 4.26);
    const PipelineResult r = run(p.g);
    const int32_t corridor = areaAt(r, 0.5, 3.0).id;
    EXPECT_EQ(areaAt(r, 5.0, 3.0).id, corridor);
    EXPECT_NE(areaAt(r, 3.0, 5.5).id, corridor);
    Params off;
    off.rooms.jamblessGapOpensOut = false;
    const PipelineResult r2 = run(p.g, off);
    EXPECT_NE(areaAt(r2, 5.0, 3.0).id, areaAt(r2, 0.5, 3.0).id);
}

TEST(AreaGraph, UnmergedPolygonsCoverTopologyEdges) {
    const PipelineResult r = run(test::corridorWithRooms());
    EXPECT_EQ(r.areaGraph.unmerged.size(), r.voronoi.graph.edges.size());
    for (const EdgePolygon &ep : r.areaGraph.unmerged) {
        EXPECT_GE(ep.area, 0);
    }
}

TEST(AreaGraph, AllFreeMapGivesOneArea) {
    test::FloorPlan p(5.0, 5.0);
    const PipelineResult r = run(p.g);
    EXPECT_EQ(r.areaGraph.areas.size(), 1u);
    EXPECT_TRUE(r.areaGraph.passages.empty());
}

TEST(AreaGraph, DeterministicForTheSameInput) {
    const PipelineResult a = run(test::corridorWithRooms());
    const PipelineResult b = run(test::corridorWithRooms());
    EXPECT_EQ(a.areaGraph, b.areaGraph);
    EXPECT_EQ(a.voronoi.graph, b.voronoi.graph);
}

} // namespace
} // namespace ag
