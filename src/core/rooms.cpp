// Step 4: rooms as alpha shapes (Hou et al. 2019, Sec. III-C). With alpha = R^2 a disk of radius R rolls
// through free space; it cannot pass a door narrower than 2R, so the exterior of the alpha complex falls
// apart into one component per room.
#include "ag/rooms.hpp"

#include "ag/grid_ops.hpp"
#include "mesh_util.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace ag {

namespace {

using mesh::UnionFind;

struct MeshEdge {
    int32_t f = -1;
    int32_t g = -1;
    double clearance = 0.0;
    int i = 0; ///< the edge is opposite vertex i of face f
};

/// Whether the cell containing point (x, y) [px] is inside the grid and occupied (unknown cells are not).
bool occupiedAt(const OccupancyGrid &g, double x, double y) {
    const int c = static_cast<int>(std::floor(x));
    const int r = static_cast<int>(std::floor(y));
    return c >= 0 && r >= 0 && c < g.meta.width && r < g.meta.height && g.at(c, r) == Cell::kOccupied;
}

/// Delaunay edges between two faces inside the mapped region, with their alpha-complex clearance.
std::vector<MeshEdge> innerEdges(const DelaunayMesh &m) {
    std::vector<MeshEdge> edges;
    edges.reserve(m.faces.size() * 3 / 2);
    for (int32_t fi = 0; fi < static_cast<int32_t>(m.faces.size()); ++fi) {
        const auto &f = m.faces[fi];
        if (!f.inFree) {
            continue;
        }
        for (int i = 0; i < 3; ++i) {
            const int32_t g = f.nb[i];
            if (g > fi && m.faces[g].inFree) {
                edges.push_back({fi, g, mesh::edgeClearance(m, fi, i), i});
            }
        }
    }
    return edges;
}

/// The wall-gap test's measures, in cells (from rooms.wall_gap_* in metres).
struct WallGapTest {
    double reachPx = 0;           ///< how far the wall must run on beyond a jamb; 0 = no wall gaps
    double bandPx = 1;            ///< how near the line its occupied cells must be
    double faceReachPx = 0;       ///< thickest wall: both faces free within this
    double minFraction = 0.8;     ///< share of the reach's steps that must be such wall
    double maxSlant = 0;          ///< faces' drift per step; 0 = not tested
    double teeStemPx = 0;         ///< shortest partition of a T jamb; 0 = no T jambs
    bool leaveThroughEnd = false; ///< the line leaves the wall through its end, not through a face
};

/// Whether the cross-section s0-s1 is a gap in a wall, jamb to jamb (a door, or an opening with wall stubs),
/// however wide the spaces on either side are. Each end must be a jamb:
/// - just inside the gap the line has open space on both sides (not a room's corner, not a wall met at a slant);
/// - beyond the end the wall runs on along the line as a thin strip: for at least `minFraction` of the first
///   `reachPx` steps there is an occupied cell within `bandPx` of the line and a cell that is not occupied within
///   `faceReachPx` on either side of it (both faces of the wall), and the distances to those faces stay level
///   along it (they change by at most `maxSlant` per step; 0 = not tested);
/// - (`leaveThroughEnd`) within half a wall's thickness more, the line leaves the wall only through an end of it,
///   into space open on both sides of the line (the next doorway, a room beyond the wall's end), not through one of
///   its faces: a line from the corner of a wall's end at a slant (across a corridor, from one cubicle's front
///   stub to the stub opposite) runs through that corner for about the wall's thickness, as far as a jamb's wall
///   runs on, and would pass the tests above.
/// An end may instead be a T (`teeStemPx` > 0): the line runs along the face of a wall that goes on beyond the jamb
/// while a partition at least `teeStemPx` long leaves its other face there, no thicker than a wall, after which the
/// wall along the line is thin again (a cubicle's side wall meeting its front at the opening). Every T's running face
/// is on the same side of the line, and the space on that side reaches past both jambs.
/// One of the two ends may instead be the end of a wall that runs away from the line (a partition's end on a
/// cubicle row's front line, a room's corner; it may start within `bandPx` of the end along the line), or the corner of
/// an obstacle thicker than a wall whose face runs on in line with the gap (a room's wall that ends where a block of
/// unmapped space begins). And the space on one side of the line reaches past both jambs (the room or corridor along
/// the wall). A cut across a corridor is not a wall gap: past its ends the line runs into the walls, which go on beside
/// it on both sides; nor is a cut along a door's edge to the opposite wall (the wall runs on beside the line). Unknown
/// cells are not wall. `jamblessOut` (if given) tells whether neither end is a jamb (a T at one end, a wall's end at
/// the other).
bool isWallGap(const OccupancyGrid &g, Point2 s0, Point2 s1, const WallGapTest &q, bool *jamblessOut = nullptr) {
    const double len = dist(s0, s1);
    if (len <= 0) {
        return false;
    }
    auto occupied = [&](double x, double y) { return occupiedAt(g, x, y); };
    // Probes (x, y) + k (dx, dy) for k = from..to: is any of them occupied (wantOccupied) or not occupied?
    auto anyAlong = [&](double x, double y, double dx, double dy, int from, int to, bool wantOccupied) {
        for (int k = from; k <= to; ++k) {
            if (occupied(x + k * dx, y + k * dy) == wantOccupied) {
                return true;
            }
        }
        return false;
    };
    const int steps = std::max(1, static_cast<int>(std::lround(q.reachPx)));
    const int band = static_cast<int>(std::lround(q.bandPx));
    const int face = std::max(band + 1, static_cast<int>(std::lround(q.faceReachPx)));
    const int mouthPx = std::max(2, static_cast<int>(std::lround(q.faceReachPx / 2)));
    // Whether the line has open space on both sides at (x, y) (n: its normal): no occupied cell within `mouthPx`.
    auto openAcross = [&](double x, double y, double nx, double ny) {
        return !anyAlong(x, y, nx, ny, 1, mouthPx, true) && !anyAlong(x, y, -nx, -ny, 1, mouthPx, true);
    };
    // Per side of the line (-n, +n): does the space on that side reach past both jambs (a room or corridor
    // along the wall)? Walks from just inside the gap, off the line by `face`, on past the jamb's position.
    std::array<bool, 2> sideReaches{true, true};
    // The same per side of the line, the sides named once for the whole line (0: the left of s1 -> s0).
    std::array<bool, 2> lineSideReaches{true, true};
    int wallEnds = 0;
    int teeSides = 0; // bit per line side: an end is a T whose wall face on that side runs on along the line
    const int lateral = std::max(2, static_cast<int>(std::lround(q.faceReachPx * 0.75)));
    // Both ends are jambs: just inside the gap the line has open space on both sides (not the corner of a room,
    // nor a wall the line meets at a slant). Tested first, at both ends: it is cheap and most edges fail it.
    for (int end = 0; end < 2; ++end) {
        const Point2 s = end == 0 ? s0 : s1;
        const Point2 o = end == 0 ? s1 : s0;
        const double ux = (s.x - o.x) / len;
        const double uy = (s.y - o.y) / len;
        for (int d = 1; d <= 2; ++d) {
            if (!openAcross(s.x - d * ux, s.y - d * uy, -uy, ux)) {
                return false;
            }
        }
    }
    // The first cell from (x, y) along (dx, dy) that is not occupied, within `face` (face + 1: none).
    auto firstFree = [&](double x, double y, double dx, double dy) {
        for (int k = 1; k <= face; ++k) {
            if (!occupied(x + k * dx, y + k * dy)) {
                return k;
            }
        }
        return face + 1;
    };
    // The side (0: +n, 1: -n) of a T at the jamb s whose wall runs on along (ux, uy), or -1. From the jamb on, the
    // line hugs one face of the wall (free within 2 cells) while the other face is blocked by a partition that leaves
    // the wall there: a run of at most a wall's thickness (`face`) of such steps, starting within the jamb test's
    // reach (`steps`: the front wall may stick out a little beyond the partition), after which the wall along the
    // line is thin again (both faces free within `face`) within `face` more steps. A block's side (a bed against a
    // wall, racking) blocks the other face for longer; a line that enters a wall at a slant does not hug its face.
    const int stemLen = static_cast<int>(std::lround(q.teeStemPx));
    const int hugPx = band + 1;
    auto teeSide = [&](Point2 s, double ux, double uy) {
        const double nx = -uy;
        const double ny = ux;
        for (int side = 0; side < 2; ++side) {
            const double fx = side == 0 ? nx : -nx;
            const double fy = side == 0 ? ny : -ny;
            int run = 0;
            int t = 0;
            for (; t <= 2 * face + 1; ++t) {
                const double wx = s.x + t * ux;
                const double wy = s.y + t * uy;
                const bool hug = firstFree(wx, wy, fx, fy) <= hugPx;
                bool blocked = true;
                for (int k = 1; k <= stemLen && blocked; ++k) {
                    blocked = occupied(wx - k * fx, wy - k * fy);
                }
                if (hug && blocked) {
                    ++run;
                } else if (run > 0 || t > steps || !hug) {
                    break;
                }
            }
            if (run == 0 || run > face) {
                continue;
            }
            for (const int t0 = t; t <= t0 + face; ++t) {
                const double wx = s.x + t * ux;
                const double wy = s.y + t * uy;
                if (anyAlong(wx, wy, nx, ny, -band, band, true) && firstFree(wx, wy, nx, ny) <= face &&
                    firstFree(wx, wy, -nx, -ny) <= face) {
                    return side;
                }
            }
        }
        return -1;
    };
    for (int end = 0; end < 2; ++end) {
        const Point2 s = end == 0 ? s0 : s1;
        const Point2 o = end == 0 ? s1 : s0;
        const double ux = (s.x - o.x) / len;
        const double uy = (s.y - o.y) / len;
        const double nx = -uy;
        const double ny = ux;
        const double x = s.x - 2 * ux;
        const double y = s.y - 2 * uy;
        for (int side : {-1, 1}) {
            const bool reaches = !anyAlong(x, y, side * nx, side * ny, 1, face, true) &&
                                 !anyAlong(x + side * face * nx, y + side * face * ny, ux, uy, 1, lateral + 2, true);
            bool &reach = sideReaches[side < 0 ? 0 : 1];
            reach = reach && reaches;
            bool &lineReach = lineSideReaches[(side > 0) == (end == 0) ? 0 : 1];
            lineReach = lineReach && reaches;
        }
        // Beyond the jamb: a thin wall along the line (occupied within `band` of it, both faces free). Its faces
        // run parallel to the line: the distances from the line to the first free cell on either side stay level.
        // A line that crosses the end of a wall at a slant (from a partition's tip to a door jamb across the
        // room, from a bed's corner to the wall) also runs through occupied cells there, but one face comes
        // nearer and the other recedes, by the tangent of the angle per step.
        int hits = 0;
        double st = 0;
        double stt = 0;
        std::array<double, 2> dSum{0, 0};
        std::array<double, 2> tdSum{0, 0};
        for (int t = 1; t <= steps; ++t) {
            const double wx = s.x + t * ux;
            const double wy = s.y + t * uy;
            if (!anyAlong(wx, wy, nx, ny, -band, band, true)) {
                continue;
            }
            const std::array<int, 2> d{firstFree(wx, wy, nx, ny), firstFree(wx, wy, -nx, -ny)};
            if (d[0] > face || d[1] > face) {
                continue;
            }
            ++hits;
            st += t;
            stt += t * t;
            for (int side = 0; side < 2; ++side) {
                dSum[side] += d[side];
                tdSum[side] += t * d[side];
            }
        }
        if (hits < q.minFraction * steps) {
            // Or the end is a T: the wall runs on along the line, the line along its face, and a partition
            // leaves it on the other face (a cubicle's side wall meeting its front at the opening).
            if (const int tee = stemLen > 0 ? teeSide(s, ux, uy) : -1; tee >= 0) {
                // Side 0 is towards +n: the line's side 0 at end 0 and its side 1 at end 1.
                teeSides |= 1 << ((tee == 0) == (end == 0) ? 0 : 1);
                continue;
            }
            // Or the line ends at the end of a wall that runs away from it on one side (a partition's end, a
            // corner): occupied from the end for `steps` cells on one side of the line, free at once on the
            // other, and the wall is thin along the line. At most one end may be such an end.
            // The cells from the end along (dx, dy) that are occupied; `beside`: or any within `band` of them
            // along the line (the wall that runs away may start a cell beside the line's end cell, as where a
            // partition's end row is a cell wider than the partition).
            auto run = [&](double dx, double dy, bool beside) {
                int k = 0;
                while (k <= steps && (beside ? anyAlong(s.x + k * dx, s.y + k * dy, ux, uy, -band, band, true)
                                             : occupied(s.x + k * dx, s.y + k * dy))) {
                    ++k;
                }
                return k;
            };
            const int along = run(ux, uy, false);
            const int up = run(nx, ny, true);
            const int down = run(-nx, -ny, true);
            const bool perpEnd = along <= face && anyAlong(s.x, s.y, ux, uy, 1, face, false) &&
                                 ((up > steps && down <= band + 1) || (down > steps && up <= band + 1));
            // Or the line runs on along one face of an obstacle thicker than a wall (a block of unmapped space
            // inside the building, a thick outer wall), in line with the gap: the face within `hugPx` of the line on
            // one side, the obstacle deeper than `face` on the other, for longer than a wall is thick (so that a
            // line along a door jamb's end face, where the wall leaves at right angles, is not such an end).
            auto faceEnd = [&] {
                const int runLen = std::max({steps, face + 2, static_cast<int>(std::ceil(len))});
                for (const double side : {1.0, -1.0}) {
                    int level = 0;
                    for (int t = 1; t <= runLen; ++t) {
                        const double wx = s.x + t * ux;
                        const double wy = s.y + t * uy;
                        if (anyAlong(wx, wy, nx, ny, -band, band, true) &&
                            firstFree(wx, wy, side * nx, side * ny) <= hugPx &&
                            firstFree(wx, wy, -side * nx, -side * ny) > face) {
                            ++level;
                        }
                    }
                    if (level >= q.minFraction * runLen) {
                        return true;
                    }
                }
                return false;
            };
            if (!(perpEnd || faceEnd()) || ++wallEnds > 1) {
                return false;
            }
            continue;
        }
        // Least-squares slopes of the two face distances against the distance along the line.
        const double den = hits * stt - st * st;
        if (q.maxSlant > 0 && hits >= 3 && den > 0) {
            const double slant =
                (std::abs(hits * tdSum[0] - st * dSum[0]) + std::abs(hits * tdSum[1] - st * dSum[1])) / (2 * den);
            if (slant > q.maxSlant) {
                return false;
            }
        }
        if (q.leaveThroughEnd) {
            for (int t = steps + 1; t <= steps + face / 2; ++t) {
                const double wx = s.x + t * ux;
                const double wy = s.y + t * uy;
                if (anyAlong(wx, wy, nx, ny, -band, band, true)) {
                    continue;
                }
                if (!openAcross(wx, wy, nx, ny)) {
                    return false;
                }
                break;
            }
        }
    }
    if (jamblessOut != nullptr) {
        *jamblessOut = teeSides != 0 && wallEnds > 0;
    }
    if (teeSides != 0) {
        // Every T's running face is on the same side of the line, and the space on that side reaches past both
        // jambs (the corridor along the cubicles' fronts).
        return teeSides != 3 && lineSideReaches[teeSides == 1 ? 0 : 1];
    }
    return sideReaches[0] || sideReaches[1];
}

/// Whether the wall gap s0-s1 is the mouth of a side corridor where it meets a corridor: on one side of the line
/// a strip as wide as the gap leads away from it (free along its middle, its two walls running on from the jambs
/// across the line's direction) for at least 1.5 x the gap's length, and on the other side a corridor runs along
/// the line: its far wall is at most 4 x the gap's length away, and for another such depth beyond each jamb its
/// middle stays free and its far wall goes on beside it. Both are one corridor system. A room's door opens from a
/// space wider than the door, or onto a hall or a room rather than a corridor along it.
bool isCorridorMouth(const OccupancyGrid &g, Point2 s0, Point2 s1) {
    const double len = dist(s0, s1);
    if (len < 4) {
        return false;
    }
    auto occupied = [&](double x, double y) { return occupiedAt(g, x, y); };
    const double ux = (s1.x - s0.x) / len;
    const double uy = (s1.y - s0.y) / len;
    const Point2 mid{0.5 * (s0.x + s1.x), 0.5 * (s0.y + s1.y)};
    const double half = len / 2;
    // Free cells from p along (dx, dy), up to `limit`.
    auto freeRun = [&](Point2 p, double dx, double dy, int limit) {
        int run = 0;
        while (run < limit && !occupied(p.x + (run + 1) * dx, p.y + (run + 1) * dy)) {
            ++run;
        }
        return run;
    };
    for (const int side : {-1, 1}) {
        const double nx = -uy * side;
        const double ny = ux * side;
        const int far = static_cast<int>(std::ceil(1.5 * len));
        int steps = 0;
        int strip = 0;
        bool blocked = false;
        for (int t = 2; t <= far && !blocked; ++t) {
            const double px = mid.x + t * nx;
            const double py = mid.y + t * ny;
            blocked = occupied(px, py);
            ++steps;
            // The line between the jamb cells may be a little skewed against the strip's walls: the band where a
            // wall is looked for widens by 0.15 per step (about 8 degrees).
            const int slack = static_cast<int>(std::ceil(0.15 * t));
            bool walls = true;
            for (const int e : {-1, 1}) {
                bool wall = false;
                for (int k = -1 - slack; k <= 3 + slack && !wall; ++k) {
                    wall = occupied(px + e * (half + k) * ux, py + e * (half + k) * uy);
                }
                const double in = std::max(1.0, half - 2 - slack);
                walls = walls && wall && !occupied(px + e * in * ux, py + e * in * uy);
            }
            strip += walls ? 1 : 0;
        }
        if (blocked || strip < 0.6 * steps) {
            continue;
        }
        const int limit = static_cast<int>(std::ceil(4 * len));
        const int depth = freeRun(mid, -nx, -ny, limit);
        if (depth >= limit || depth < 2) {
            continue;
        }
        // The corridor on the other side runs on along the line past both jambs: its middle (half its depth off
        // the line) is free for another depth beyond each jamb, and its far wall goes on beside it.
        bool along = true;
        for (const int e : {-1, 1}) {
            int freeMid = 0;
            int wallFar = 0;
            int n = 0;
            for (int j = static_cast<int>(half); j <= static_cast<int>(half) + depth; ++j, ++n) {
                const double qx = mid.x - 0.5 * depth * nx + e * j * ux;
                const double qy = mid.y - 0.5 * depth * ny + e * j * uy;
                freeMid += occupied(qx, qy) ? 0 : 1;
                const int slack = static_cast<int>(std::ceil(0.15 * j)) + 2;
                bool wall = false;
                for (int k = -slack; k <= slack && !wall; ++k) {
                    const double r = 0.5 * depth + k;
                    wall = occupied(qx - r * nx, qy - r * ny);
                }
                wallFar += wall ? 1 : 0;
            }
            along = along && freeMid >= 0.9 * n && wallFar >= 0.6 * n;
        }
        if (along) {
            return true;
        }
    }
    return false;
}

/// Wall-gap marks of the filtration's edges: not a gap, a gap with a jamb at one end or both, a gap with neither.
constexpr char kJambGap = 1;
constexpr char kJamblessGap = 2;

/// Per-neck alpha (the alpha filtration read as a merge tree). Faces enter in the order of their empty-circle
/// radius and Delaunay edges join them in the order of their clearance, from the widest down to the narrowest
/// door (doorMinPx): this is the exterior of the alpha complex as R shrinks, one component per region. When
/// two regions meet, the edge joining them is the narrowest point between them (the neck). It is a door, and the
/// two stay apart, when the wider region is clearly wider than the neck (neck <= wideRatio x its largest empty
/// circle), the narrower one still widens beyond the neck (neck <= narrowRatio x its circle), both are
/// room-sized and the neck is no wider than a door can be. Otherwise they are one region: a bulge of a corridor,
/// aisles between racks (a crossing is only about 1.4x wider than an aisle), a hall's alcove. So every region
/// gets its own alpha (the neck where it would join its neighbour), not one disk for the whole map. Edges
/// narrower than doorMinPx never join regions: a gap narrower than any door is a wall.
struct NeckSplit {
    std::vector<int32_t> faceRegion; ///< per face: region id, or -1 (too narrow, or in a too small region)
    std::vector<double> regionArea;  ///< [px^2]
    std::vector<double> regionMaxR;  ///< largest empty circle [px]
    std::vector<double> necks;       ///< clearance of every door neck [px], sorted
};

NeckSplit splitAtNecks(const DelaunayMesh &m, const OccupancyGrid &structure, std::vector<MeshEdge> edges,
                       double doorMinPx, double doorMaxPx, double minAreaPx, double wideRatio, double narrowRatio,
                       int porousGaps, const WallGapTest &gapTest, bool joinMouths, bool jamblessWide, double tubeRatio,
                       double tubeMinLength) {
    std::erase_if(edges, [&](const MeshEdge &e) { return e.clearance < doorMinPx; });
    std::sort(edges.begin(), edges.end(), [](const MeshEdge &a, const MeshEdge &b) {
        return a.clearance != b.clearance ? a.clearance > b.clearance : (a.f != b.f ? a.f < b.f : a.g < b.g);
    });
    const auto nf = static_cast<int32_t>(m.faces.size());
    UnionFind uf(m.faces.size());
    std::vector<double> area(m.faces.size());
    std::vector<double> maxR(m.faces.size());
    // Wall gaps depend on the walls alone, not on the order of the filtration: every edge that could be a door is
    // tested first (in parallel). A face whose empty circle reaches across a wall gap's line spans that doorway:
    // in the region it joins it counts only with the part of its circle on its own side (its distance to the
    // line). Otherwise where a room opens onto a corridor through a wide gap the corridor takes the gap's circle
    // for its width, and every plain stretch of the corridor looks like a neck between two wide spaces.
    auto edgeSites = [&](const MeshEdge &e) {
        const auto &v = m.faces[e.f].v;
        return std::pair<Point2, Point2>{m.sites[v[(e.i + 1) % 3]], m.sites[v[(e.i + 2) % 3]]};
    };
    std::vector<char> gapEdge(edges.size(), 0);
    cv::Mat gapDist;
    if (gapTest.reachPx > 0) {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, edges.size(), 4096), [&](const tbb::blocked_range<size_t> &rg) {
            for (size_t k = rg.begin(); k < rg.end(); ++k) {
                if (edges[k].clearance <= doorMaxPx) {
                    const auto [a, b] = edgeSites(edges[k]);
                    bool jambless = false;
                    if (isWallGap(structure, a, b, gapTest, &jambless)) {
                        gapEdge[k] = jambless ? kJamblessGap : kJambGap;
                    }
                }
            }
        });
        if (std::any_of(gapEdge.begin(), gapEdge.end(), [](char c) { return c != 0; })) {
            cv::Mat lines(structure.meta.height, structure.meta.width, CV_8U, cv::Scalar(255));
            for (size_t k = 0; k < edges.size(); ++k) {
                if (gapEdge[k] != 0) {
                    const auto [a, b] = edgeSites(edges[k]);
                    cv::line(lines, cv::Point(static_cast<int>(a.x), static_cast<int>(a.y)),
                             cv::Point(static_cast<int>(b.x), static_cast<int>(b.y)), cv::Scalar(0), 1);
                }
            }
            cv::distanceTransform(lines, gapDist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
        }
    }
    for (int32_t fi = 0; fi < nf; ++fi) {
        area[fi] = mesh::faceArea(m, fi);
        maxR[fi] = m.faces[fi].radiusPx;
        const Point2 cc = m.faces[fi].circumcenter;
        const int c = static_cast<int>(std::floor(cc.x));
        const int r = static_cast<int>(std::floor(cc.y));
        if (!gapDist.empty() && c >= 0 && r >= 0 && c < gapDist.cols && r < gapDist.rows) {
            maxR[fi] = std::min(maxR[fi], static_cast<double>(gapDist.at<float>(r, c)) + 0.5);
        }
    }
    // Joins two regions (roots); the smaller id stays the root, as in UnionFind::unite.
    auto join = [&](int32_t a, int32_t b) {
        if (a > b) {
            std::swap(a, b);
        }
        uf.parent[b] = a;
        area[a] += area[b];
        maxR[a] = std::max(maxR[a], maxR[b]);
    };
    NeckSplit out;
    std::vector<MeshEdge> doors;
    std::vector<char> doorIsGap;
    for (size_t k = 0; k < edges.size(); ++k) {
        const MeshEdge &e = edges[k];
        int32_t a = uf.find(e.f);
        int32_t b = uf.find(e.g);
        if (a == b) {
            continue;
        }
        const int32_t wide = maxR[a] >= maxR[b] ? a : b;
        const int32_t narrow = wide == a ? b : a;
        const double c = e.clearance;
        if (c <= doorMaxPx && ((c <= wideRatio * maxR[wide] && c <= narrowRatio * maxR[narrow] &&
                                area[wide] >= minAreaPx && area[narrow] >= minAreaPx) ||
                               gapEdge[k] != 0)) {
            doors.push_back({e.f, e.g, c, e.i});
            doorIsGap.push_back(gapEdge[k]);
            continue;
        }
        join(a, b);
    }
    // A wall gap across a side corridor's mouth joins it to the corridor it meets: one corridor system.
    if (joinMouths) {
        for (size_t k = 0; k < doors.size(); ++k) {
            const MeshEdge &d = doors[k];
            const int32_t a = uf.find(d.f);
            const int32_t b = uf.find(d.g);
            if (a != b && doorIsGap[k] != 0) {
                const auto [s0, s1] = edgeSites(d);
                if (isCorridorMouth(structure, s0, s1)) {
                    join(a, b);
                }
            }
        }
    }
    // Joins the two regions of every door k for which joinHere(k, a, b) holds (a, b: their roots), in the doors'
    // order, over and over until no door's regions join any more.
    auto joinDoorsWhile = [&](auto joinHere) {
        for (bool changed = true; changed;) {
            changed = false;
            for (size_t k = 0; k < doors.size(); ++k) {
                const int32_t a = uf.find(doors[k].f);
                const int32_t b = uf.find(doors[k].g);
                if (a != b && joinHere(k, a, b)) {
                    join(a, b);
                    changed = true;
                }
            }
        }
    };
    // A wall gap is a door whatever the size of the spaces beside it when the filtration reaches it; a side that
    // stays smaller than a room (the faces inside the gap itself, a niche) is part of the space it opens onto.
    joinDoorsWhile([&](size_t, int32_t a, int32_t b) { return area[a] < minAreaPx || area[b] < minAreaPx; });
    // A partition with porousGaps or more door-wide gaps onto the same region is porous (racking, a
    // colonnade, screens): a room has one or two doors onto one neighbour. Such regions are one space.
    for (bool changed = porousGaps > 0; changed;) {
        changed = false;
        std::map<std::pair<int32_t, int32_t>, int> count;
        for (const MeshEdge &d : doors) {
            const int32_t a = uf.find(d.f);
            const int32_t b = uf.find(d.g);
            if (a != b) {
                ++count[{std::min(a, b), std::max(a, b)}];
            }
        }
        for (const auto &[pr, k] : count) {
            const int32_t a = uf.find(pr.first);
            const int32_t b = uf.find(pr.second);
            if (k >= porousGaps && a != b) {
                join(a, b);
                changed = true;
            }
        }
    }
    // A wall gap without a jamb at either end (a T at one, a wall's end at the other) is as often a cut across a
    // corridor at a junction, or a wall's line drawn on across a room, as a doorway. It stays a door only where the
    // space beyond opens out as the ratio test asks of its wider side (neck <= wideRatio x that side's circle):
    // the mouth of a connector onto a hall does, a cut across a corridor does not.
    if (jamblessWide) {
        joinDoorsWhile([&](size_t k, int32_t a, int32_t b) {
            return doorIsGap[k] == kJamblessGap && doors[k].clearance > wideRatio * std::max(maxR[a], maxR[b]);
        });
    }
    for (const MeshEdge &d : doors) {
        if (uf.find(d.f) != uf.find(d.g)) {
            out.necks.push_back(d.clearance);
        }
    }
    std::sort(out.necks.begin(), out.necks.end());
    // A tube: a door neck inside a strip of about its own width that runs between two spaces much wider than
    // it (at least 1 / tubeRatio x, a corridor between halls). Cut at the neck alone, each half of the strip
    // would join the space it leads to. The strip is its own region, cut where it opens out: its faces are
    // those reached from the neck that are no wider than a door's narrower side may be (neck / narrowRatio).
    std::vector<int32_t> tubeOf(m.faces.size(), -1);
    std::vector<double> tubeArea;
    std::vector<double> tubeMaxR;
    std::vector<int32_t> stack;
    std::vector<int32_t> tube;
    for (const MeshEdge &d : doors) {
        const int32_t a = uf.find(d.f);
        const int32_t b = uf.find(d.g);
        const double c = d.clearance;
        if (tubeRatio <= 0 || a == b || c > tubeRatio * maxR[a] || c > tubeRatio * maxR[b] || tubeOf[d.f] >= 0 ||
            tubeOf[d.g] >= 0) {
            continue;
        }
        const double widest = c / narrowRatio;
        const auto id = static_cast<int32_t>(tubeArea.size());
        tube.clear();
        double tArea = 0;
        double tMaxR = 0;
        for (const int32_t start : {d.f, d.g}) {
            const int32_t root = uf.find(start);
            if (m.faces[start].radiusPx > widest) {
                continue;
            }
            stack.assign(1, start);
            tubeOf[start] = id;
            while (!stack.empty()) {
                const int32_t fi = stack.back();
                stack.pop_back();
                tube.push_back(fi);
                tArea += mesh::faceArea(m, fi);
                tMaxR = std::max(tMaxR, m.faces[fi].radiusPx);
                for (const int32_t g : m.faces[fi].nb) {
                    if (g >= 0 && tubeOf[g] < 0 && m.faces[g].inFree && m.faces[g].radiusPx <= widest &&
                        uf.find(g) == root) {
                        tubeOf[g] = id;
                        stack.push_back(g);
                    }
                }
            }
        }
        if (tArea >= std::max(minAreaPx, tubeMinLength * 4 * c * c)) {
            tubeArea.push_back(tArea);
            tubeMaxR.push_back(tMaxR);
        } else {
            for (const int32_t fi : tube) {
                tubeOf[fi] = -1;
            }
        }
    }
    out.faceRegion.assign(m.faces.size(), -1);
    std::vector<int32_t> regionOfRoot(m.faces.size(), -1);
    std::vector<int32_t> regionOfTube(tubeArea.size(), -1);
    for (int32_t fi = 0; fi < nf; ++fi) {
        if (!m.faces[fi].inFree || m.faces[fi].radiusPx < doorMinPx) {
            continue;
        }
        if (const int32_t t = tubeOf[fi]; t >= 0) {
            if (regionOfTube[t] < 0) {
                regionOfTube[t] = static_cast<int32_t>(out.regionArea.size());
                out.regionArea.push_back(tubeArea[t]);
                out.regionMaxR.push_back(tubeMaxR[t]);
            }
            out.faceRegion[fi] = regionOfTube[t];
            continue;
        }
        const int32_t root = uf.find(fi);
        if (area[root] < minAreaPx) {
            continue;
        }
        if (regionOfRoot[root] < 0) {
            regionOfRoot[root] = static_cast<int32_t>(out.regionArea.size());
            out.regionArea.push_back(area[root]);
            out.regionMaxR.push_back(maxR[root]);
        }
        out.faceRegion[fi] = regionOfRoot[root];
    }
    return out;
}

/// The building structure: the map without clutter. Clutter is a compact obstacle blob (furniture, bins,
/// pillars): small and not elongated. Walls, even short stubs between two doors, are long and thin. So is a
/// free-standing piece of partitions whose outline is not elongated (a cubicle's side wall with the stub of its
/// front wall, cut off from the back wall by a door: a T or an L): no thicker than `maxWallPx`, at least
/// `minElongation` times as long as thick and at least `minPieceLengthPx` long, both measured along its middle
/// (its area over its thickness), and solid: a blob that encloses a hole is the outline of an object. 0 = no such
/// pieces.
OccupancyGrid structureGrid(const OccupancyGrid &g, double maxAreaPx, double minElongation, double maxWallPx,
                            double minPieceLengthPx) {
    const int w = g.meta.width;
    const int h = g.meta.height;
    OccupancyGrid out = g;
    if (w == 0 || h == 0 || maxAreaPx <= 0) {
        return out;
    }
    cv::Mat occ(h, w, CV_8U);
    for (int r = 0; r < h; ++r) {
        auto *row = occ.ptr<uint8_t>(r);
        for (int c = 0; c < w; ++c) {
            row[c] = g.at(c, r) == Cell::kFree ? 0 : 255;
        }
    }
    cv::Mat labels;
    cv::Mat stats;
    cv::Mat centroids;
    const int n = cv::connectedComponentsWithStats(occ, labels, stats, centroids, 8, CV_32S);
    // Thickness along the middle: a strip t cells thick has a mean distance of (t + 2) / 4 from its cells to the
    // nearest cell that is not occupied, so 4 x mean - 2 is its thickness whatever its outline (straight, L, T).
    const bool pieces = maxWallPx > 0 && minPieceLengthPx > 0;
    cv::Mat inner;
    if (pieces) {
        cv::distanceTransform(occ, inner, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    }
    // Second moments per component give its elongation (ratio of principal axes); with them, in the same pass,
    // the sum of its cells' distances to free space.
    std::vector<std::array<double, 3>> mom(static_cast<size_t>(n), {0, 0, 0});
    std::vector<double> dtSum(static_cast<size_t>(n), 0.0);
    for (int r = 0; r < h; ++r) {
        const auto *lr = labels.ptr<int32_t>(r);
        const auto *dr = pieces ? inner.ptr<float>(r) : nullptr;
        for (int c = 0; c < w; ++c) {
            const int l = lr[c];
            if (l > 0) {
                const double dx = c - centroids.at<double>(l, 0);
                const double dy = r - centroids.at<double>(l, 1);
                mom[l][0] += dx * dx;
                mom[l][1] += dy * dy;
                mom[l][2] += dx * dy;
                if (dr != nullptr) {
                    dtSum[l] += dr[c];
                }
            }
        }
    }
    // Per component, the smallest extent of its widest hole [cells] (the hole's bounding box less the ring of
    // obstacle cells its contour runs along); -1: no hole.
    std::vector<int> holeExtent(static_cast<size_t>(n), -1);
    if (pieces) {
        std::vector<std::vector<cv::Point>> contours;
        std::vector<cv::Vec4i> hierarchy;
        cv::findContours(occ, contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_SIMPLE);
        for (size_t i = 0; i < contours.size(); ++i) {
            if (hierarchy[i][3] < 0 && !contours[i].empty()) {
                int &ext = holeExtent[labels.at<int32_t>(contours[i][0])];
                for (int c = hierarchy[i][2]; c >= 0; c = hierarchy[c][0]) {
                    const cv::Rect box = cv::boundingRect(contours[c]);
                    ext = std::max(ext, std::min(box.width, box.height) - 1);
                }
            }
        }
    }
    std::vector<char> clutter(static_cast<size_t>(n), 0);
    for (int l = 1; l < n; ++l) {
        const double area = stats.at<int>(l, cv::CC_STAT_AREA);
        if (area > maxAreaPx) {
            continue;
        }
        if (pieces) {
            const double thick = std::max(1.0, 4.0 * dtSum[l] / area - 2.0);
            // A blob that encloses a hole is the outline of an object, unless the hole is a pinhole inside a ragged
            // wall (it is no wider than the wall less a cell of wall on either side: its contour's box less one
            // cell, at most thickness - 2) and the blob is a sparse L or T: it covers at most a quarter of its
            // bounding box, as arms at least 8 x as long as thick do. Scanned furniture is compact, and a line
            // drawing one or two cells thick has no room for a pinhole.
            const double box =
                static_cast<double>(stats.at<int>(l, cv::CC_STAT_WIDTH)) * stats.at<int>(l, cv::CC_STAT_HEIGHT);
            const bool outline = holeExtent[l] >= 0 && (holeExtent[l] - 1 > thick - 2 || area > 0.25 * box);
            if (!outline && thick <= maxWallPx && area >= minElongation * thick * thick &&
                area / thick >= minPieceLengthPx) {
                continue;
            }
        }
        const double a = mom[l][0] / area + 1.0 / 12;
        const double b = mom[l][1] / area + 1.0 / 12;
        const double cxy = mom[l][2] / area;
        const double tr = a + b;
        const double disc = std::sqrt(std::max(0.0, (a - b) * (a - b) / 4 + cxy * cxy));
        const double l1 = tr / 2 + disc;
        const double l2 = std::max(tr / 2 - disc, 1e-9);
        clutter[l] = std::sqrt(l1 / l2) < minElongation ? 1 : 0;
    }
    for (int r = 0; r < h; ++r) {
        const auto *lr = labels.ptr<int32_t>(r);
        for (int c = 0; c < w; ++c) {
            if (clutter[lr[c]]) {
                out.cells[static_cast<size_t>(r) * w + c] = Cell::kFree;
            }
        }
    }
    return out;
}

std::string fmt(double v, int prec = 2) {
    std::ostringstream os;
    os.setf(std::ios::fixed);
    os.precision(prec);
    os << v;
    return os.str();
}

} // namespace

RoomSet findRooms(const CleanGrid &clean, const VoronoiResult &vor, const VoronoiParams &vp, const RoomParams &p) {
    RoomSet rs;
    const MapMeta &meta = clean.grid.meta;
    const double pxPerM = 1.0 / meta.resolutionM;
    const OccupancyGrid structure = structureGrid(clean.grid, p.clutterMaxAreaM2 * pxPerM * pxPerM, p.wallMinElongation,
                                                  p.wallGapFaceM * pxPerM, p.wallPieceMinLengthM * pxPerM);
    const DelaunayMesh m = buildDelaunay(structure, vp.boundaryAlphaM * pxPerM);
    {
        std::vector<uint8_t> blocked(structure.cells.size());
        for (size_t i = 0; i < blocked.size(); ++i) {
            blocked[i] = structure.cells[i] == Cell::kFree ? 0 : 1;
        }
        rs.structureClearancePx = distanceToBlocked(blocked, meta.width, meta.height);
    }
    const double minAreaPx = p.minRoomAreaM2 * pxPerM * pxPerM;
    auto edges = innerEdges(m);
    rs.doorMinPx = p.doorMinWidthM * pxPerM;
    rs.minRoomAreaPx = minAreaPx;

    // Choose R.
    if (p.alphaRadiusM > 0) {
        rs.radiusPx = p.alphaRadiusM * pxPerM;
        rs.alphaSource = "explicit";
        rs.alphaReason = "rooms.alpha_radius_m = " + fmt(p.alphaRadiusM) + " m given";
    } else if (p.doorWidthM > 0 || p.corridorWidthM > 0) {
        // The paper's rule: alpha >= (door/2)^2 closes doors, alpha <= (corridor/2)^2 keeps corridors whole.
        // Its width strategy: 0.1 m wider than the widest door, unless that exceeds the narrowest corridor.
        double w = 0;
        if (p.doorWidthM > 0 && (p.corridorWidthM <= 0 || p.doorWidthM <= p.corridorWidthM)) {
            w = p.doorWidthM + 0.1;
        } else {
            w = std::max(p.corridorWidthM - 0.1, 0.05);
        }
        rs.radiusPx = w / 2 * pxPerM;
        rs.alphaSource = "widths";
        rs.alphaReason = "from given widths (door " + fmt(p.doorWidthM) + " m, corridor " + fmt(p.corridorWidthM) +
                         " m): disk diameter " + fmt(w) + " m";
    }
    std::vector<int32_t> faceRoom;
    if (rs.alphaSource.empty()) {
        const double doorMinPx = rs.doorMinPx / 2; // a clearance: half the width
        WallGapTest gap;
        gap.reachPx = p.wallGapReachM > 0 ? std::max(3.0, p.wallGapReachM * pxPerM) : 0.0;
        gap.bandPx = std::max(1.0, std::round(0.05 * pxPerM));
        gap.faceReachPx = p.wallGapFaceM * pxPerM;
        gap.maxSlant = p.wallGapMaxSlant;
        gap.teeStemPx = p.wallGapTeeStemM * pxPerM;
        gap.leaveThroughEnd = p.wallGapLeavesThroughEnd;
        NeckSplit ns = splitAtNecks(m, structure, std::move(edges), doorMinPx, p.doorMaxWidthM / 2 * pxPerM, minAreaPx,
                                    p.neckRatio, p.neckRatioNarrowSide, p.porousMinGaps, gap, p.joinCorridorMouths,
                                    p.jamblessGapOpensOut, p.tubeRatio, p.tubeMinLength);
        rs.perNeck = true;
        rs.alphaSource = "auto";
        rs.neckClearancesPx = ns.necks;
        const auto &n = rs.neckClearancesPx;
        // R reported for the figures and the log: just wider than the widest door neck (every door closes).
        rs.radiusPx = (n.empty() ? doorMinPx : n.back()) + std::max(1.0, 0.05 * pxPerM);
        rs.alphaReason =
            "per-neck alpha: " + std::to_string(ns.regionArea.size()) + " regions apart at " +
            std::to_string(n.size()) + " door necks" +
            (n.empty() ? std::string()
                       : " (widths " + fmt(2 * n.front() / pxPerM) + ".." + fmt(2 * n.back() / pxPerM) + " m)") +
            "; a neck is a door when it is at most " + fmt(p.neckRatio) + "x the wider and " +
            fmt(p.neckRatioNarrowSide) + "x the narrower side's widest circle; gaps under " + fmt(p.doorMinWidthM) +
            " m are walls";
        for (size_t r = 0; r < ns.regionArea.size(); ++r) {
            AlphaRoom room;
            room.id = static_cast<int32_t>(r);
            room.areaPx = ns.regionArea[r];
            room.maxClearancePx = ns.regionMaxR[r];
            rs.rooms.push_back(room);
        }
        faceRoom = std::move(ns.faceRegion);
    } else {
        // Exterior of the alpha complex: faces wider than R joined through edges wider than R.
        const double R = rs.radiusPx;
        UnionFind uf(m.faces.size());
        for (const MeshEdge &e : edges) {
            if (e.clearance > R && m.faces[e.f].radiusPx > R && m.faces[e.g].radiusPx > R) {
                uf.unite(e.f, e.g);
            }
        }
        std::vector<double> compArea(m.faces.size(), 0.0);
        for (int32_t fi = 0; fi < static_cast<int32_t>(m.faces.size()); ++fi) {
            if (m.faces[fi].inFree && m.faces[fi].radiusPx > R) {
                compArea[uf.find(fi)] += mesh::faceArea(m, fi);
            }
        }
        std::vector<int32_t> roomOfRoot(m.faces.size(), -1);
        faceRoom.assign(m.faces.size(), -1);
        for (int32_t fi = 0; fi < static_cast<int32_t>(m.faces.size()); ++fi) {
            if (!m.faces[fi].inFree || m.faces[fi].radiusPx <= R) {
                continue;
            }
            const int32_t root = uf.find(fi);
            if (compArea[root] < minAreaPx) {
                continue;
            }
            if (roomOfRoot[root] < 0) {
                roomOfRoot[root] = static_cast<int32_t>(rs.rooms.size());
                AlphaRoom room;
                room.id = roomOfRoot[root];
                room.areaPx = compArea[root];
                rs.rooms.push_back(room);
            }
            const int32_t id = roomOfRoot[root];
            faceRoom[fi] = id;
            rs.rooms[id].maxClearancePx = std::max(rs.rooms[id].maxClearancePx, m.faces[fi].radiusPx);
        }
    }
    rs.alphaPx2 = rs.radiusPx * rs.radiusPx;
    auto rings = mesh::traceLabelRings(m, faceRoom, static_cast<int32_t>(rs.rooms.size()));
    for (size_t r = 0; r < rs.rooms.size(); ++r) {
        rs.rooms[r].outlines = std::move(rings[r]);
    }

    // Transfer to the full map's faces: a face belongs to the room its Voronoi vertex lies in.
    const int w = meta.width;
    const int h = meta.height;
    const std::vector<int32_t> img = mesh::rasterizeFaces(m, faceRoom, w, h);
    const DelaunayMesh &full = vor.mesh;
    rs.faceRoom.assign(full.faces.size(), -1);
    for (size_t fi = 0; fi < full.faces.size(); ++fi) {
        const auto &f = full.faces[fi];
        const int c = static_cast<int>(std::floor(f.circumcenter.x));
        const int r = static_cast<int>(std::floor(f.circumcenter.y));
        if (f.inFree && c >= 0 && r >= 0 && c < w && r < h) {
            rs.faceRoom[fi] = img[static_cast<size_t>(r) * w + c];
        }
    }
    return rs;
}

} // namespace ag
