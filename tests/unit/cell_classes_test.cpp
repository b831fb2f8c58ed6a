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

TEST(CellClasses, LaserRaysThroughAnUnmappedBlockDoNotMakeItAWall) {
    // lab_ipa's dark strip: an unmapped block inside the building (3 x 2.5 m, deeper than half the thickest
    // obstacle) with a fan of one-cell laser rays through it. The rays are free space, but no wall band grows
    // around them and they do not make the block shallow: it is outside, the rays stay free, its rim is a wall.
    const int w = 110;
    const int h = 100;
    std::vector<std::string> rows(static_cast<size_t>(h), std::string(static_cast<size_t>(w), '.'));
    auto set = [&](int x, int y, char ch) { rows[static_cast<size_t>(y)][static_cast<size_t>(x)] = ch; };
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const bool sheet = x < 12 || y < 12 || x >= w - 12 || y >= h - 12;
            const bool block = x >= 20 && x < 80 && y >= 20 && y < 70;
            set(x, y, sheet || block ? '#' : '.');
        }
    }
    // Rays from the block's top-left corner to its right and bottom sides (8-connected digital lines).
    for (const auto &[tx, ty] : std::vector<std::pair<int, int>>{{79, 35}, {79, 55}, {79, 69}, {60, 69}, {40, 69}}) {
        const int steps = std::max(tx - 20, ty - 20);
        for (int k = 0; k <= steps; ++k) {
            set(20 + (tx - 20) * k / steps, 20 + (ty - 20) * k / steps, '.');
        }
    }
    const OccupancyGrid g = gridOf(rows);
    const CellClasses k = classifyCells(g, {}, band(4.0)); // 0.2 m band, default 2 m thickest obstacle
    auto at = [&](int x, int y) { return k.cells[static_cast<size_t>(y) * w + x]; };
    long blockCells = 0;
    long blockOutside = 0;
    for (int y = 25; y < 65; ++y) {
        for (int x = 25; x < 75; ++x) {
            if (g.cells[static_cast<size_t>(y) * w + x] == Cell::kFree) {
                EXPECT_EQ(at(x, y), CellClass::kFree) << "a ray cell stays free: " << x << ", " << y;
                continue;
            }
            ++blockCells;
            blockOutside += at(x, y) == CellClass::kOutside ? 1 : 0;
        }
    }
    EXPECT_EQ(blockOutside, blockCells) << "every non-ray cell of the block's inside is outside";
    EXPECT_EQ(at(22, 45), CellClass::kOccupied) << "the block's rim next to the corridor is a wall";
    EXPECT_EQ(at(50, 68), CellClass::kOccupied);
    EXPECT_EQ(at(2, 2), CellClass::kOutside) << "the sheet around the building";
    EXPECT_EQ(at(15, 15), CellClass::kFree);
    // Rays as wide as half the band or wider are the building's free space: with a 2-cell band nothing is opened,
    // and the rays keep the block shallow, as before the fix.
    const CellClasses narrow = classifyCells(g, {}, band(2.0));
    EXPECT_EQ(narrow.cells[static_cast<size_t>(50) * w + 60], CellClass::kOccupied);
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
