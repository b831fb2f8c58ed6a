#include "ag/cell_classes.hpp"

#include "ag/grid_ops.hpp"

#include <algorithm>
#include <cmath>

namespace ag {

namespace {

/// Largest grey difference between neighbours of one uniform sheet in a map image (anti-aliasing and JPEG-like noise
/// stay under it; a drawn outline differs by more: Freiburg52's outside 180, wall outline 164, fill 211).
constexpr int kSameGrey = 8;

/// Cells within `b` cells of a set cell in the chessboard metric (dilation by a (2b+1)^2 square), separably: a
/// sliding count along each row, then one down the columns kept for a whole row at a time (row-major memory order).
std::vector<uint8_t> dilateSquare(const std::vector<uint8_t> &set, int w, int h, int b) {
    const auto W = static_cast<size_t>(w);
    const auto H = static_cast<size_t>(h);
    const auto B = static_cast<size_t>(std::max(0, b));
    std::vector<uint8_t> rows(set.size(), 0);
    std::vector<int> prefix(W + 1, 0);
    for (size_t r = 0; r < H; ++r) {
        const uint8_t *in = set.data() + r * W;
        for (size_t c = 0; c < W; ++c) {
            prefix[c + 1] = prefix[c] + (in[c] != 0 ? 1 : 0);
        }
        uint8_t *o = rows.data() + r * W;
        for (size_t c = 0; c < W; ++c) {
            const size_t lo = c >= B ? c - B : 0;
            const size_t hi = std::min(W, c + B + 1);
            o[c] = prefix[hi] > prefix[lo] ? 1 : 0;
        }
    }
    // count[c] = set cells of `rows` in column c, rows r - B .. r + B.
    std::vector<int> count(W, 0);
    for (size_t r = 0; r < std::min(H, B); ++r) {
        for (size_t c = 0; c < W; ++c) {
            count[c] += rows[r * W + c];
        }
    }
    std::vector<uint8_t> out(set.size(), 0);
    for (size_t r = 0; r < H; ++r) {
        if (r + B < H) {
            const uint8_t *add = rows.data() + (r + B) * W;
            for (size_t c = 0; c < W; ++c) {
                count[c] += add[c];
            }
        }
        if (r > B) {
            const uint8_t *drop = rows.data() + (r - B - 1) * W;
            for (size_t c = 0; c < W; ++c) {
                count[c] -= drop[c];
            }
        }
        uint8_t *o = out.data() + r * W;
        for (size_t c = 0; c < W; ++c) {
            o[c] = count[c] > 0 ? 1 : 0;
        }
    }
    return out;
}

} // namespace

std::vector<uint8_t> rasterizeRings(const std::vector<Ring> &rings, int width, int height) {
    const size_t w = static_cast<size_t>(std::max(0, width));
    const size_t h = static_cast<size_t>(std::max(0, height));
    std::vector<uint8_t> inside(w * h, 0);
    if (w == 0 || h == 0) {
        return inside;
    }
    // Each ring edge crosses the rows whose centre line y = r + 0.5 lies in [min y, max y) (half open, so a vertex
    // on a centre line counts once); bucket the crossings by row, then fill between pairs.
    std::vector<std::vector<double>> crossings(h);
    for (const Ring &ring : rings) {
        const size_t n = ring.size();
        for (size_t i = 0; i < n; ++i) {
            const Point2 a = ring[i];
            const Point2 b = ring[(i + 1) % n];
            if (a.y == b.y) {
                continue;
            }
            const double y0 = std::min(a.y, b.y);
            const double y1 = std::max(a.y, b.y);
            const double rFirst = std::max(0.0, std::ceil(y0 - 0.5));
            for (double r = rFirst; r < static_cast<double>(h) && r + 0.5 < y1; r += 1.0) {
                const double y = r + 0.5;
                const double t = (y - a.y) / (b.y - a.y);
                crossings[static_cast<size_t>(r)].push_back(a.x + t * (b.x - a.x));
            }
        }
    }
    for (size_t r = 0; r < h; ++r) {
        std::vector<double> &xs = crossings[r];
        std::sort(xs.begin(), xs.end());
        for (size_t k = 0; k + 1 < xs.size(); k += 2) {
            // Cells whose centre c + 0.5 lies in [xs[k], xs[k + 1]).
            const double c0 = std::max(0.0, std::ceil(xs[k] - 0.5));
            const double c1 = std::min(static_cast<double>(w), std::ceil(xs[k + 1] - 0.5));
            for (auto c = static_cast<size_t>(c0); static_cast<double>(c) < c1; ++c) {
                inside[r * w + c] = 1;
            }
        }
    }
    return inside;
}

CellClasses classifyCells(const OccupancyGrid &grid, const std::vector<Ring> &boundary, const MapParams &p) {
    CellClasses out;
    const int w = grid.meta.width;
    const int h = grid.meta.height;
    const size_t n = grid.cells.size();
    if (w <= 0 || h <= 0 || n != static_cast<size_t>(w) * static_cast<size_t>(h)) {
        return out;
    }
    out.width = w;
    out.height = h;
    out.cells.resize(n);
    for (size_t i = 0; i < n; ++i) {
        out.cells[i] = static_cast<CellClass>(grid.cells[i]); // Cell and CellClass share their first three values
    }
    const std::vector<uint8_t> inRegion =
        boundary.empty() ? std::vector<uint8_t>(n, 1) : rasterizeRings(boundary, w, h);
    out.wallBandCells =
        grid.meta.resolutionM > 0 ? static_cast<int>(std::lround(p.wallBandM / grid.meta.resolutionM)) : 0;
    std::vector<uint8_t> freeCell(n, 0);
    std::vector<uint8_t> blocked(n, 0);
    for (size_t i = 0; i < n; ++i) {
        freeCell[i] = grid.cells[i] == Cell::kFree ? 1 : 0;
        blocked[i] = 1 - freeCell[i];
    }
    // The building's free space without slivers: free strips at most half the wall band wide (0.1 m by default:
    // laser rays through a window or into an unmapped block, one or two cells wide) are opened away (erosion, then
    // dilation, by a square of radius band / 4). A fan of rays through an unmapped block inside the building
    // (lab_ipa) would otherwise give the whole block a wall band and a small depth, and it would be drawn as a wall
    // metres thick. The slivers stay free cells; the outside crosses them.
    const int sliverRadius = out.wallBandCells / 4;
    std::vector<uint8_t> openFree = freeCell;
    if (sliverRadius > 0) {
        openFree = dilateSquare(blocked, w, h, sliverRadius); // 0 = the eroded free space
        for (size_t i = 0; i < n; ++i) {
            openFree[i] = openFree[i] == 0 ? 1 : 0;
        }
        openFree = dilateSquare(openFree, w, h, sliverRadius);
        for (size_t i = 0; i < n; ++i) {
            openFree[i] = openFree[i] != 0 && freeCell[i] != 0 ? 1 : 0;
        }
    }
    std::vector<uint8_t> seed(n, 0);
    bool anySeed = false;
    for (size_t i = 0; i < n; ++i) {
        seed[i] = openFree[i] != 0 && inRegion[i] != 0 ? 1 : 0;
        anySeed = anySeed || seed[i] != 0;
    }
    if (anySeed) {
        // Cells beyond the wall band from the building's free space. The band keeps walls the map does not draw
        // (a building cut out of an occupied or unknown sheet) at that thickness, and walls it draws thinner
        // unchanged. Measured in the chessboard metric, so a building's corners stay square.
        const std::vector<uint8_t> near = dilateSquare(seed, w, h, out.wallBandCells);
        std::vector<uint8_t> far(n, 0);
        for (size_t i = 0; i < n; ++i) {
            far[i] = near[i] == 0 ? 1 : 0;
        }
        // Nothing the map draws inside a building is thicker than p.thickestObstacleM (walls, pillars, cupboards);
        // a region with a cell farther than half of it from free space is not an obstacle but space the building
        // surrounds (a courtyard) or space never mapped. Euclidean, so a diagonal strip is as thick as an upright
        // one.
        const std::vector<float> depth = distanceToBlocked(openFree, w, h);
        const double coreDepthPx = grid.meta.resolutionM > 0 ? 0.5 * p.thickestObstacleM / grid.meta.resolutionM : 0.0;
        // The outside spreads from the map border and from such deep cells through non-free cells beyond the band
        // that look like the cell it started from in the map image (same class, grey within kSameGrey): a wall's
        // outline in the sheet around a building stops it, so the wall behind and a cupboard against it keep the
        // look the map gives them (Freiburg52 draws walls and cupboards as a light grey fill in a dark outline, the
        // outside in a mid grey, all three unknown cells). Free cells stay free wherever they are (a laser ray
        // through a window, a room the mapped region leaves out): only the band needs the mapped region.
        const bool haveGrey = grid.grey.size() == n;
        std::vector<uint8_t> outside(n, 0);
        // The grey of the cell each flood started from, so it cannot creep along an anti-aliased gradient.
        std::vector<uint8_t> sheetGrey = haveGrey ? grid.grey : std::vector<uint8_t>(n, 0);
        // And its map class: the outside crosses slivers (free, left free) into the sheet beyond them.
        std::vector<Cell> sheetClass = grid.cells;
        std::vector<size_t> queue;
        queue.reserve(n / 2);
        for (int r = 0; r < h; ++r) {
            for (int c = 0; c < w; ++c) {
                const size_t i = static_cast<size_t>(r) * static_cast<size_t>(w) + static_cast<size_t>(c);
                // On the map border, a cell at least two bands from free space: a wall the image cuts through
                // (Freiburg52's top wall) is no sheet around the building.
                const bool border = (r == 0 || c == 0 || r == h - 1 || c == w - 1) &&
                                    static_cast<double>(depth[i]) >= 2.0 * out.wallBandCells;
                if (far[i] != 0 && freeCell[i] == 0 && (border || static_cast<double>(depth[i]) > coreDepthPx)) {
                    outside[i] = 1;
                    queue.push_back(i);
                }
            }
        }
        // Two passes: first through cells at least two bands from free space, then at most two bands farther into
        // the thinner rest (down to the band). A wall thicker than two bands that the outside meets keeps its core
        // (no hollow walls), and the outside still reaches the band everywhere around the building.
        const double openDepth = 2.0 * out.wallBandCells;
        const auto stepLimit = static_cast<uint16_t>(std::min(60000, 2 * out.wallBandCells));
        std::vector<uint16_t> steps(n, 0);
        std::vector<size_t> frontier;
        auto spread = [&](bool open) {
            for (size_t q = 0; q < queue.size(); ++q) {
                const size_t i = queue[q];
                const size_t r = i / static_cast<size_t>(w);
                const size_t c = i % static_cast<size_t>(w);
                auto visit = [&](size_t j) {
                    const bool sliver = freeCell[j] != 0 && openFree[j] == 0;
                    if (far[j] == 0 || outside[j] != 0 ||
                        (!sliver && (grid.cells[j] != sheetClass[i] ||
                                     (haveGrey && std::abs(int(grid.grey[j]) - int(sheetGrey[i])) > kSameGrey)))) {
                        return;
                    }
                    sheetClass[j] = sheetClass[i];
                    if (open && static_cast<double>(depth[j]) < openDepth) {
                        // Where pass 2 starts: one step into the thinner rest.
                        if (stepLimit > 0) {
                            outside[j] = 1;
                            sheetGrey[j] = sheetGrey[i];
                            steps[j] = 1;
                            frontier.push_back(j);
                        }
                        return;
                    }
                    if (!open && steps[i] >= stepLimit) {
                        return;
                    }
                    outside[j] = 1;
                    sheetGrey[j] = sheetGrey[i];
                    steps[j] = open ? 0 : static_cast<uint16_t>(steps[i] + 1);
                    queue.push_back(j);
                };
                if (c > 0) {
                    visit(i - 1);
                }
                if (c + 1 < static_cast<size_t>(w)) {
                    visit(i + 1);
                }
                if (r > 0) {
                    visit(i - static_cast<size_t>(w));
                }
                if (r + 1 < static_cast<size_t>(h)) {
                    visit(i + static_cast<size_t>(w));
                }
            }
        };
        spread(true);
        // Pass 2 breadth first from pass 1's neighbours, so each cell gets its fewest steps.
        queue.swap(frontier);
        spread(false);
        for (size_t i = 0; i < n; ++i) {
            if (outside[i] != 0 && freeCell[i] == 0) {
                out.cells[i] = CellClass::kOutside;
            }
        }
    }
    for (CellClass c : out.cells) {
        ++out.count[static_cast<size_t>(c)];
    }
    return out;
}

} // namespace ag
