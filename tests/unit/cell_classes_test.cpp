// cell_classes (issue 15, item 4): what each map cell shows in a figure, on hand-drawn grids.
#include "ag/cell_classes.hpp"

#include <gtest/gtest.h>
#include <string>
#include <vector>

namespace ag {
namespace {

/// A grid from rows of characters: '.' free, '#' occupied, '?' and ':' unknown (two greys); 0.05 m per cell.
OccupancyGrid gridOf(const std::vector<std::string> &rows) {
    OccupancyGrid g;
    g.meta.width = static_cast<int>(rows.front().size());
    g.meta.height = static_cast<int>(rows.size());
    g.meta.resolutionM = 0.05;
    for (const std::string &row : rows) {
        for (char ch : row) {
            g.cells.push_back(ch == '.' ? Cell::kFree : ch == '#' ? Cell::kOccupied : Cell::kUnknown);
        }
    }
    for (const std::string &row : rows) {
        for (char ch : row) {
            // As Freiburg52 draws them: '?' outside 180, ':' a wall or cupboard fill 211 (unknown too).
            g.grey.push_back(ch == '.' ? 255 : ch == '#' ? 0 : ch == ':' ? 211 : 180);
        }
    }
    return g;
}

/// The classes as characters: '.' free, '#' occupied, '?' unknown, ' ' outside.
std::vector<std::string> picture(const CellClasses &k) {
    std::vector<std::string> out(static_cast<size_t>(k.height), std::string(static_cast<size_t>(k.width), 'x'));
    for (int r = 0; r < k.height; ++r) {
        for (int c = 0; c < k.width; ++c) {
            const CellClass v = k.cells[static_cast<size_t>(r) * k.width + c];
            out[r][c] = v == CellClass::kFree       ? '.'
                        : v == CellClass::kOccupied ? '#'
                        : v == CellClass::kUnknown  ? '?'
                                                    : ' ';
        }
    }
    return out;
}

MapParams band(double cells) {
    MapParams p;
    p.wallBandM = cells * 0.05;
    return p;
}

TEST(CellClasses, BuildingCutOutOfAnOccupiedSheetKeepsWallsOfTheBandOnly) {
    // lab_ipa's kind of map: no walls drawn, the building is free space in a black sheet.
    const OccupancyGrid g =
        gridOf({"##########", "##########", "##......##", "##......##", "##......##", "##########", "##########"});
    const CellClasses k = classifyCells(g, {}, band(1.0));
    EXPECT_EQ(picture(k), (std::vector<std::string>{"          ", " ######## ", " #......# ", " #......# ",
                                                    " #......# ", " ######## ", "          "}));
    EXPECT_EQ(k.of(CellClass::kOutside), 10 * 7 - 8 * 5);
    EXPECT_EQ(k.of(CellClass::kFree), 18);
    EXPECT_EQ(k.of(CellClass::kOccupied), 8 * 5 - 18);
    EXPECT_EQ(k.of(CellClass::kUnknown), 0);
}

TEST(CellClasses, ThinWallsAndFurnitureStayAsTheMapDrawsThem) {
    // Freiburg52's kind: thin black walls, unknown outside, a grey (unknown) wall and a black block in a room.
    const OccupancyGrid g = gridOf({"????????????", "?##########?", "?#....?...#?", "?#.##.?...#?", "?#.##.?...#?",
                                    "?#....?...#?", "?##########?", "????????????"});
    const CellClasses k = classifyCells(g, {}, band(1.0));
    EXPECT_EQ(picture(k), (std::vector<std::string>{"            ", " ########## ", " #....?...# ", " #.##.?...# ",
                                                    " #.##.?...# ", " #....?...# ", " ########## ", "            "}));
}

TEST(CellClasses, AnOutlineOfAnotherClassStopsTheOutside) {
    // Freiburg52's kind: walls and cupboards drawn as a grey fill in a black outline, the outside a grey of the same
    // (unknown) class. The outside stops at the wall's outline, so the wall fill and a cupboard against it stay.
    const OccupancyGrid g = gridOf({"????????????????", "?##############?", "?#????????????#?", "?#?#####......#?",
                                    "?#?#???#......#?", "?#?#???#......#?", "?#?#####......#?", "?#?...........#?",
                                    "?#????????????#?", "?##############?", "????????????????"});
    const CellClasses k = classifyCells(g, {}, band(1.0));
    std::vector<std::string> want = {"                ", " ############## ", " #????????????# ", " #?#####......# ",
                                     " #?#???#......# ", " #?#???#......# ", " #?#####......# ", " #?...........# ",
                                     " #????????????# ", " ############## ", "                "};
    EXPECT_EQ(picture(k), want);
}

TEST(CellClasses, ASheetOfAnotherGreyStopsTheOutsideToo) {
    // A thick wall drawn in a lighter grey than the outside, both unknown cells, and no outline: the wall stays.
    const OccupancyGrid g = gridOf(
        {"?????????", "?:::::::?", "?:::::::?", "?::...::?", "?::...::?", "?:::::::?", "?:::::::?", "?????????"});
    const CellClasses k = classifyCells(g, {}, band(1.0));
    EXPECT_EQ(picture(k), (std::vector<std::string>{"         ", " ??????? ", " ??????? ", " ??...?? ", " ??...?? ",
                                                    " ??????? ", " ??????? ", "         "}));
}

TEST(CellClasses, EnclosedRegionsThickerThanAnyObstacleAreOutsideThinnerOnesAreNot) {
    // NLB's courtyard and lab_ipa's unmapped wedge: regions the building surrounds, thicker than any obstacle; next
    // to it a cupboard drawn in grey (Freiburg52), thinner: it stays as drawn, whatever the classes.
    const OccupancyGrid g =
        gridOf({"####################", "#..................#", "#.#######...???....#", "#.#######...???....#",
                "#.#######...???....#", "#.#######...???....#", "#.#######...???....#", "#.#######...???....#",
                "#.#######...???....#", "#..................#", "####################"});
    MapParams p = band(1.0);
    p.thickestObstacleM = 4 * 0.05; // a cell more than 2 cells from free space is too deep for an obstacle
    const CellClasses k = classifyCells(g, {}, p);
    EXPECT_EQ(picture(k),
              (std::vector<std::string>{"####################", "#..................#", "#.#######...???....#",
                                        "#.#     #...???....#", "#.#     #...???....#", "#.#     #...???....#",
                                        "#.#     #...???....#", "#.#     #...???....#", "#.#######...???....#",
                                        "#..................#", "####################"}));
    // With the default (2 m) both are obstacles at this size.
    EXPECT_EQ(classifyCells(g, {}, band(1.0)).of(CellClass::kOutside), 0);
}

TEST(CellClasses, OnlyTheMappedRegionHasWallsFreeCellsBeyondItStayFree) {
    // A laser ray through a window, beyond the mapped region: free cells, drawn free, with no wall band of their own.
    const OccupancyGrid g =
        gridOf({"##########", "#....#####", "#....#####", "#.........", "#....#####", "#....#####", "##########"});
    // The mapped region: columns 0..5 (cell centres 0.5..5.5 inside).
    const std::vector<Ring> boundary = {{{0, 0}, {6, 0}, {6, 7}, {0, 7}}};
    const CellClasses k = classifyCells(g, boundary, band(1.0));
    EXPECT_EQ(picture(k), (std::vector<std::string>{"######    ", "#....#    ", "#....##   ", "#.........",
                                                    "#....##   ", "#....#    ", "######    "}));
}

TEST(CellClasses, NoFreeSpaceOrNoBandKeepsTheMap) {
    const OccupancyGrid g = gridOf({"###", "#?#", "###"});
    const CellClasses k = classifyCells(g, {}, band(1.0));
    EXPECT_EQ(picture(k), (std::vector<std::string>{"###", "#?#", "###"}));
    EXPECT_EQ(k.of(CellClass::kOutside), 0);
    EXPECT_TRUE(classifyCells(OccupancyGrid{}, {}, band(1.0)).cells.empty());
}

TEST(CellClasses, RasterizeRingsFillsCellCentresEvenOdd) {
    // A 6 x 6 square with a 2 x 2 hole: 36 - 4 cells.
    const std::vector<Ring> rings = {{{1, 1}, {7, 1}, {7, 7}, {1, 7}}, {{3, 3}, {5, 3}, {5, 5}, {3, 5}}};
    const std::vector<uint8_t> in = rasterizeRings(rings, 8, 8);
    int n = 0;
    for (uint8_t v : in) {
        n += v;
    }
    EXPECT_EQ(n, 32);
    EXPECT_EQ(in[1 * 8 + 1], 1);
    EXPECT_EQ(in[0 * 8 + 0], 0);
    EXPECT_EQ(in[3 * 8 + 3], 0) << "the hole";
    EXPECT_EQ(in[6 * 8 + 6], 1);
    EXPECT_EQ(in[7 * 8 + 7], 0);
    // A diagonal edge: the triangle (0,0) (8,0) (0,8) holds the cells with c + r + 1 < 8.
    const std::vector<uint8_t> tri = rasterizeRings({{{0, 0}, {8, 0}, {0, 8}}}, 8, 8);
    for (int r = 0; r < 8; ++r) {
        for (int c = 0; c < 8; ++c) {
            EXPECT_EQ(tri[static_cast<size_t>(r) * 8 + c], c + r + 1 < 8 ? 1 : 0) << c << "," << r;
        }
    }
}

} // namespace
} // namespace ag
