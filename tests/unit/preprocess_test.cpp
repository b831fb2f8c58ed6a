#include "ag/preprocess.hpp"
#include "unit/builders.hpp"

#include <gtest/gtest.h>

namespace ag {
namespace {

using test::asciiFromGrid;
using test::gridFromAscii;

PreprocessParams speckArea(double cells, double res = 0.05) {
    PreprocessParams p;
    p.speckMaxAreaM2 = cells * res * res;
    return p;
}

TEST(Preprocess, RemovesSmallSpecksInFreeSpace) {
    const OccupancyGrid g = gridFromAscii({
        "##########",
        "#........#",
        "#.#.......",
        "#.....##..",
        "#..#..##.#",
        "#...#....#",
        "#........#",
        "##########",
    });
    // Threshold 4 cells: the single speck, the diagonal pair (8-connected, 2 cells) and the 2x2 block go; the
    // walls (one component, with a gap on the right) stay.
    const CleanGrid c = preprocess(g, speckArea(4), true);
    EXPECT_EQ(asciiFromGrid(c.grid), (std::vector<std::string>{
                                         "##########",
                                         "#........#",
                                         "#.........",
                                         "#.........",
                                         "#........#",
                                         "#........#",
                                         "#........#",
                                         "##########",
                                     }));
    EXPECT_EQ(c.specksRemoved, 3);
    EXPECT_EQ(c.cellsCleared, 1 + 2 + 4);
    EXPECT_EQ(c.freeCells, 50);
    EXPECT_EQ(c.obstacleCells, 30);
    // With a threshold of 3 cells the block stays.
    EXPECT_EQ(preprocess(g, speckArea(3), true).specksRemoved, 2);
}

TEST(Preprocess, AreaThresholdIsInclusive) {
    const OccupancyGrid g = gridFromAscii({
        ".......",
        ".##....",
        ".#...#.",
        ".....##",
    });
    // Left blob has 3 cells, right blob 3 cells (touching the border but not a wall component).
    EXPECT_EQ(preprocess(g, speckArea(3), true).specksRemoved, 2);
    EXPECT_EQ(preprocess(g, speckArea(2.9), true).specksRemoved, 0);
    EXPECT_EQ(preprocess(g, speckArea(0), true).specksRemoved, 0);
    // The threshold is an area in m^2: at 0.1 m/cell the same 0.0075 m^2 is below one cell.
    const OccupancyGrid coarse = gridFromAscii({"...", ".#.", "..."}, 0.1);
    EXPECT_EQ(preprocess(coarse, speckArea(3), true).specksRemoved, 0);
    EXPECT_EQ(preprocess(coarse, speckArea(1, 0.1), true).specksRemoved, 1);
}

TEST(Preprocess, LeavesObstaclesInUnknownSpaceAlone) {
    const OccupancyGrid g = gridFromAscii({
        "?????????",
        "?#?????#?",
        "?????????",
        "###.#.###",
        "#.......#",
        "#########",
    });
    const CleanGrid c = preprocess(g, speckArea(4), false);
    // The specks out in unknown space touch no free cell; the one-cell wall stub between doors touches free cells
    // and is removed; the big wall component stays.
    EXPECT_EQ(asciiFromGrid(c.grid), (std::vector<std::string>{
                                         "?????????",
                                         "?#?????#?",
                                         "?????????",
                                         "###...###",
                                         "#.......#",
                                         "#########",
                                     }));
    EXPECT_EQ(c.specksRemoved, 1);
}

TEST(Preprocess, UnknownBecomesObstacleOnlyWhenAsked) {
    const OccupancyGrid g = gridFromAscii({"??..", "?..#"});
    const CleanGrid keep = preprocess(g, speckArea(0), false);
    EXPECT_EQ(asciiFromGrid(keep.grid), (std::vector<std::string>{"??..", "?..#"}));
    EXPECT_EQ(keep.freeCells, 4);
    EXPECT_EQ(keep.obstacleCells, 1);
    const CleanGrid obst = preprocess(g, speckArea(0), true);
    EXPECT_EQ(asciiFromGrid(obst.grid), (std::vector<std::string>{"##..", "#..#"}));
    EXPECT_EQ(obst.obstacleCells, 4);
    // Unknown cells are never specks, even small ones inside free space.
    const CleanGrid u = preprocess(gridFromAscii({"...", ".?.", "..."}), speckArea(5), true);
    EXPECT_EQ(u.specksRemoved, 0);
    EXPECT_EQ(u.grid.at(1, 1), Cell::kOccupied);
}

TEST(Preprocess, KeepsMetaAndUpdatesGrey) {
    OccupancyGrid g = gridFromAscii({"...", ".#.", "..."}, 0.05, {1.0, 2.0});
    g.meta.name = "tiny";
    const CleanGrid c = preprocess(g, speckArea(1), true);
    EXPECT_EQ(c.grid.meta, g.meta);
    EXPECT_EQ(c.grid.grey[4], 254);
    EXPECT_EQ(c.grid.at(1, 1), Cell::kFree);
}

TEST(Preprocess, DegenerateGrids) {
    const CleanGrid one = preprocess(gridFromAscii({"#"}), speckArea(4), true);
    EXPECT_EQ(one.specksRemoved, 0); // touches no free cell
    EXPECT_EQ(one.obstacleCells, 1);
    const CleanGrid freeOne = preprocess(gridFromAscii({"."}), speckArea(4), true);
    EXPECT_EQ(freeOne.freeCells, 1);
    const CleanGrid empty = preprocess(OccupancyGrid{}, speckArea(4), true);
    EXPECT_EQ(empty.freeCells, 0);
    EXPECT_TRUE(empty.grid.cells.empty());
    const CleanGrid allFree = preprocess(gridFromAscii({"....", "...."}), speckArea(4), true);
    EXPECT_EQ(allFree.freeCells, 8);
    EXPECT_EQ(allFree.specksRemoved, 0);
}

} // namespace
} // namespace ag
