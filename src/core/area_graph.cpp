// Step 3 + 5: polygons of Topology Graph edges, their merge into areas by room id, and the passages
// (Hou et al. 2019, Sec. III-B/D).
//
// Every Delaunay face (its Voronoi vertex with the two half-polygons of each incident half-edge) is given to
// exactly one area, so no space is lost: faces of an alpha room go to that room; non-room Voronoi vertices
// of the Topology Graph either form corridor areas or, when they are only a door gap, are split between the
// rooms they join. All remaining faces (pruned dead ends, the thin faces along walls) are handed to their
// neighbours by a flood that crosses wide Delaunay edges first, so fronts meet at the narrowest neck; the
// Delaunay edge where two areas meet joins the neck's two nearest obstacle sites: the passage line.
#include "ag/area_graph.hpp"

#include "ag/grid_ops.hpp"
#include "mesh_util.hpp"
#include "polygon_valid.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <queue>
#include <tbb/parallel_for.h>
#include <unordered_map>

namespace ag {

namespace {

using mesh::UnionFind;

/// A Delaunay edge can be crossed when it is not a wall (its sites are not neighbouring pixels) and its
/// midpoint, where the dual Voronoi edge crosses it for Gabriel edges, lies in free space.
bool passable(const DelaunayMesh &m, const OccupancyGrid &g, int32_t fi, int i) {
    const auto &f = m.faces[fi];
    const Point2 p = m.sites[f.v[(i + 1) % 3]];
    const Point2 q = m.sites[f.v[(i + 2) % 3]];
    if (dist(p, q) <= 1.5) {
        return false;
    }
    return g.isFree(static_cast<int>(std::floor((p.x + q.x) / 2)), static_cast<int>(std::floor((p.y + q.y) / 2)));
}

/// Priority flood (watershed) over faces from labelled marker faces; wider edges are crossed first.
void floodFaces(const DelaunayMesh &m, const std::vector<std::array<char, 3>> &pass, std::vector<int32_t> &label) {
    struct Item {
        double prio;
        int32_t face;
        int32_t lab;
        bool operator<(const Item &o) const { return prio != o.prio ? prio < o.prio : face > o.face; }
    };
    std::priority_queue<Item> pq;
    auto pushEdges = [&](int32_t fi) {
        const auto &f = m.faces[fi];
        for (int i = 0; i < 3; ++i) {
            const int32_t g = f.nb[i];
            if (g >= 0 && pass[fi][i] && label[g] < 0) {
                pq.push({mesh::edgeClearance(m, fi, i), g, label[fi]});
            }
        }
    };
    for (int32_t fi = 0; fi < static_cast<int32_t>(m.faces.size()); ++fi) {
        if (label[fi] >= 0) {
            pushEdges(fi);
        }
    }
    while (!pq.empty()) {
        const Item it = pq.top();
        pq.pop();
        if (label[it.face] >= 0) {
            continue;
        }
        label[it.face] = it.lab;
        pushEdges(it.face);
    }
}

/// Paints labelled faces into a label image restricted to free cells, then gives unlabelled free cells the
/// label of the nearest labelled cell (4-connected breadth-first growth through free space).
std::vector<int32_t> rasterize(const DelaunayMesh &m, const OccupancyGrid &g, const std::vector<int32_t> &label) {
    const int w = g.meta.width;
    const int h = g.meta.height;
    const std::vector<int32_t> painted = mesh::rasterizeFaces(m, label, w, h);
    std::vector<int32_t> out(static_cast<size_t>(w) * h, -1);
    std::vector<int32_t> queue;
    for (int r = 0; r < h; ++r) {
        for (int c = 0; c < w; ++c) {
            const size_t i = static_cast<size_t>(r) * w + c;
            if (g.at(c, r) == Cell::kFree && painted[i] >= 0) {
                out[i] = painted[i];
                queue.push_back(static_cast<int32_t>(i));
            }
        }
    }
    for (size_t head = 0; head < queue.size(); ++head) {
        const int idx = queue[head];
        const int c = idx % w;
        const int r = idx / w;
        const int nc[4] = {c + 1, c - 1, c, c};
        const int nr[4] = {r, r, r + 1, r - 1};
        for (int k = 0; k < 4; ++k) {
            if (g.isFree(nc[k], nr[k])) {
                const size_t j = static_cast<size_t>(nr[k]) * w + nc[k];
                if (out[j] < 0) {
                    out[j] = out[idx];
                    queue.push_back(static_cast<int32_t>(j));
                }
            }
        }
    }
    return out;
}

std::vector<Polygon> groupRings(std::vector<Ring> rings) {
    // Outer rings have positive signed area in the mesh's orientation, holes negative.
    std::vector<Polygon> polys;
    std::vector<Ring> holes;
    for (Ring &r : rings) {
        if (mesh::ringArea2(r) > 0) {
            polys.push_back({std::move(r), {}});
        } else {
            holes.push_back(std::move(r));
        }
    }
    auto contains = [](const Ring &ring, Point2 pt) {
        bool in = false;
        for (size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
            if (((ring[i].y > pt.y) != (ring[j].y > pt.y)) &&
                pt.x < (ring[j].x - ring[i].x) * (pt.y - ring[i].y) / (ring[j].y - ring[i].y) + ring[i].x) {
                in = !in;
            }
        }
        return in;
    };
    for (Ring &hole : holes) {
        for (Polygon &poly : polys) {
            if (contains(poly.outer, hole.front())) {
                poly.holes.push_back(std::move(hole));
                break;
            }
        }
    }
    return polys;
}

/// Outlines of every label of a label image (outer contours with holes), plus a well-inside label point.
void contoursOf(const std::vector<int32_t> &labels, int w, int h, std::vector<Area> &areas) {
    const auto n = static_cast<int32_t>(areas.size());
    std::vector<cv::Rect> box(n, cv::Rect());
    std::vector<int> minX(n, w), minY(n, h), maxX(n, -1), maxY(n, -1);
    for (int r = 0; r < h; ++r) {
        for (int c = 0; c < w; ++c) {
            const int32_t l = labels[static_cast<size_t>(r) * w + c];
            if (l >= 0) {
                minX[l] = std::min(minX[l], c);
                maxX[l] = std::max(maxX[l], c);
                minY[l] = std::min(minY[l], r);
                maxY[l] = std::max(maxY[l], r);
            }
        }
    }
    // Areas are outlined in parallel: each reads the label image and writes only its own Area. Most of the time
    // goes into repairing outlines that touch themselves (validPolygons).
    tbb::parallel_for(int32_t{0}, n, [&](int32_t l) {
        if (maxX[l] < 0) {
            return;
        }
        // One-cell margin so contours never touch the ROI border.
        const int x0 = minX[l] - 1;
        const int y0 = minY[l] - 1;
        const int bw = maxX[l] - minX[l] + 3;
        const int bh = maxY[l] - minY[l] + 3;
        cv::Mat mask(bh, bw, CV_8U, cv::Scalar(0));
        for (int r = minY[l]; r <= maxY[l]; ++r) {
            for (int c = minX[l]; c <= maxX[l]; ++c) {
                if (labels[static_cast<size_t>(r) * w + c] == l) {
                    mask.at<uint8_t>(r - y0, c - x0) = 255;
                }
            }
        }
        cv::Mat dt;
        cv::distanceTransform(mask, dt, cv::DIST_L2, cv::DIST_MASK_PRECISE);
        cv::Point best;
        double bestV = 0;
        cv::minMaxLoc(dt, nullptr, &bestV, nullptr, &best);
        areas[l].labelPoint = {best.x + x0 + 0.5, best.y + y0 + 0.5};
        std::vector<std::vector<cv::Point>> contours;
        std::vector<cv::Vec4i> hier;
        cv::findContours(mask, contours, hier, cv::RETR_CCOMP, cv::CHAIN_APPROX_SIMPLE);
        auto toRing = [&](const std::vector<cv::Point> &ct) {
            std::vector<cv::Point> simple;
            cv::approxPolyDP(ct, simple, 0.75, true);
            Ring ring;
            for (const cv::Point &pt : simple) {
                ring.push_back({pt.x + x0 + 0.5, pt.y + y0 + 0.5});
            }
            return ring;
        };
        for (size_t k = 0; k < contours.size(); ++k) {
            if (hier[k][3] >= 0) {
                continue; // a hole; attached to its parent below
            }
            Polygon poly;
            poly.outer = toRing(contours[k]);
            for (int child = hier[k][2]; child >= 0; child = hier[child][0]) {
                Ring hole = toRing(contours[child]);
                if (hole.size() >= 3) {
                    poly.holes.push_back(std::move(hole));
                }
            }
            if (poly.outer.size() >= 3) {
                areas[l].polygons.push_back(std::move(poly));
            }
        }
        areas[l].polygons = validPolygons(std::move(areas[l].polygons)); // issue 16: valid OGC simple features
        if (areas[l].polygons.empty()) {
            // A line of single cells has a zero-area outline through its cell centres: outline it at half-cell
            // resolution instead, so every labelled area has a polygon (figures, GeoJSON, osmAG).
            cv::Mat fine;
            cv::resize(mask, fine, cv::Size(), 2.0, 2.0, cv::INTER_NEAREST);
            std::vector<std::vector<cv::Point>> pieces;
            cv::findContours(fine, pieces, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
            for (const auto &ct : pieces) {
                Polygon poly;
                for (const cv::Point &pt : ct) {
                    poly.outer.push_back({(pt.x + 0.5) / 2.0 + x0, (pt.y + 0.5) / 2.0 + y0});
                }
                if (poly.outer.size() >= 3) {
                    areas[l].polygons.push_back(std::move(poly));
                }
            }
            areas[l].polygons = validPolygons(std::move(areas[l].polygons));
        }
    });
}

} // namespace

std::vector<int32_t> mesh::rasterizeFaces(const DelaunayMesh &m, const std::vector<int32_t> &faceLabel, int width,
                                          int height) {
    std::vector<int32_t> out(static_cast<size_t>(width) * height, -1);
    if (width == 0 || height == 0) {
        return out;
    }
    cv::Mat img(height, width, CV_32S, out.data()); // paints straight into `out`
    for (int32_t fi = 0; fi < static_cast<int32_t>(m.faces.size()); ++fi) {
        if (faceLabel[fi] < 0) {
            continue;
        }
        cv::Point pts[3];
        for (int k = 0; k < 3; ++k) {
            const Point2 s = m.sites[m.faces[fi].v[k]];
            pts[k] = cv::Point(static_cast<int>(std::lround(s.x - 0.5)), static_cast<int>(std::lround(s.y - 0.5)));
        }
        cv::fillConvexPoly(img, pts, 3, cv::Scalar(faceLabel[fi]), cv::LINE_4);
    }
    return out;
}

namespace {

/// Merges areas that are one open space (before small areas are merged), on the label graph of the raster:
/// `border` counts 4-adjacent cell pairs per label pair, which for a straight contact is about its length [px].
///  - A corridor junction: a room of the alpha shape at most junctionMaxDisks alpha disks large that opens to two
///    or more neighbours through contacts at least half as long as it is wide (where doors meet a corridor the
///    disk just fits, which makes a small "room" that would cut the corridor) joins those neighbours.
///  - An open contact: two areas, not both rooms, touching along at least openContactRatio times the width of
///    the narrower one (the criterion that makes a neck door-like when alpha is chosen, see rooms.cpp) are one;
///    a room and a corridor part only if the part is at most half the room's size (an appendix of the room) or
///    the room is small enough to be a junction.
/// Widths are twice the largest empty circle of an area's Delaunay faces.
void mergeOpenAreas(const DelaunayMesh &m, const std::vector<int32_t> &label, const std::vector<AreaKind> &kind,
                    const std::vector<int32_t> &roomOf, const RoomSet &rooms,
                    const std::map<std::pair<int32_t, int32_t>, long> &border, const AreaParams &p, UnionFind &merge,
                    std::vector<long> &size) {
    const auto nLab = static_cast<int32_t>(kind.size());
    auto join = [&](int32_t from, int32_t into) {
        const int32_t a = merge.find(from);
        const int32_t b = merge.find(into);
        if (a != b) {
            merge.parent[a] = b;
            size[b] += size[a];
        }
    };
    std::vector<double> width(static_cast<size_t>(nLab), 0.0);
    for (size_t fi = 0; fi < m.faces.size(); ++fi) {
        if (label[fi] >= 0 && m.faces[fi].inFree) {
            width[label[fi]] = std::max(width[label[fi]], 2.0 * m.faces[fi].radiusPx);
        }
    }
    constexpr double kJunctionContact = 0.5; // contact length / junction width
    constexpr double kAppendix = 0.5;        // corridor part size / room size, for an open contact
    constexpr int kJunctionContacts = 2;
    const double disk = M_PI * rooms.radiusPx * rooms.radiusPx;
    auto smallRoom = [&](int32_t l) {
        return kind[l] == AreaKind::kRoom && roomOf[l] >= 0 &&
               static_cast<double>(size[l]) <= p.junctionMaxDisks * disk;
    };
    for (int32_t l = 0; l < nLab && p.junctionMaxDisks > 0.0 && !rooms.perNeck; ++l) {
        if (!smallRoom(l)) {
            continue;
        }
        // Its open contacts lead to corridor parts or other junctions; contacts with rooms are their doors.
        const double w = 2.0 * rooms.rooms[static_cast<size_t>(roomOf[l])].maxClearancePx;
        std::vector<int32_t> open;
        for (const auto &[pr, n] : border) {
            const int32_t o = pr.first == l ? pr.second : pr.first;
            if ((pr.first == l || pr.second == l) && static_cast<double>(n) >= kJunctionContact * w &&
                (kind[o] != AreaKind::kRoom || smallRoom(o))) {
                open.push_back(o);
            }
        }
        if (static_cast<int>(open.size()) >= kJunctionContacts) {
            for (const int32_t o : open) {
                join(l, o);
            }
        }
    }
    for (const auto &[pr, n] : border) {
        const auto [a, b] = pr;
        if (p.openContactRatio <= 0.0 || (kind[a] == AreaKind::kRoom && kind[b] == AreaKind::kRoom)) {
            continue;
        }
        // Between a room and a corridor part only when the part is an appendix of the room (at most half its
        // size) or the room is a junction; a larger corridor part a room opens onto stays its own area.
        if (kind[a] == AreaKind::kRoom || kind[b] == AreaKind::kRoom) {
            const int32_t room = kind[a] == AreaKind::kRoom ? a : b;
            const int32_t part = room == a ? b : a;
            if (!smallRoom(room) &&
                static_cast<double>(size[merge.find(part)]) > kAppendix * static_cast<double>(size[merge.find(room)])) {
                continue;
            }
        }
        if (static_cast<double>(n) >= p.openContactRatio * std::min(width[a], width[b])) {
            // The merged area stays a room if one of them is.
            const bool aRoom = kind[static_cast<size_t>(merge.find(a))] == AreaKind::kRoom;
            aRoom ? join(b, a) : join(a, b);
        }
    }
}

} // namespace

namespace {

/// Every area is one 4-connected piece of free cells (the planners cross an area inside it): a stray piece of
/// an area (cut off by a wall from the rest of it, where the flood reached it through another area's faces)
/// joins the area it shares most border with. Faces follow the cell under their centroid.
void keepAreasConnected(const DelaunayMesh &m, int w, int h, int32_t nAreas, std::vector<int32_t> &cells,
                        std::vector<int32_t> &faceLabel) {
    const size_t n = cells.size();
    std::vector<int32_t> comp(n, -1);
    std::vector<int32_t> compLabel;
    std::vector<long> compSize;
    std::vector<int32_t> queue;
    for (size_t s0 = 0; s0 < n; ++s0) {
        if (cells[s0] < 0 || comp[s0] >= 0) {
            continue;
        }
        const auto c = static_cast<int32_t>(compLabel.size());
        compLabel.push_back(cells[s0]);
        queue.assign(1, static_cast<int32_t>(s0));
        comp[s0] = c;
        for (size_t head = 0; head < queue.size(); ++head) {
            const int32_t i = queue[head];
            const int x = i % w;
            const int y = i / w;
            const int nx[4] = {x + 1, x - 1, x, x};
            const int ny[4] = {y, y, y + 1, y - 1};
            for (int k = 0; k < 4; ++k) {
                if (nx[k] < 0 || ny[k] < 0 || nx[k] >= w || ny[k] >= h) {
                    continue;
                }
                const int32_t j = ny[k] * w + nx[k];
                if (comp[j] < 0 && cells[j] == cells[s0]) {
                    comp[j] = c;
                    queue.push_back(j);
                }
            }
        }
        compSize.push_back(static_cast<long>(queue.size()));
    }
    std::vector<int32_t> mainComp(static_cast<size_t>(nAreas), -1);
    for (int32_t c = 0; c < static_cast<int32_t>(compLabel.size()); ++c) {
        int32_t &best = mainComp[compLabel[c]];
        if (best < 0 || compSize[c] > compSize[best]) {
            best = c;
        }
    }
    std::map<std::pair<int32_t, int32_t>, long> contact; // (stray piece, other area) -> 4-adjacent cell pairs
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const int32_t i = y * w + x;
            if (cells[i] < 0 || mainComp[cells[i]] == comp[i]) {
                continue;
            }
            const int nx[4] = {x + 1, x - 1, x, x};
            const int ny[4] = {y, y, y + 1, y - 1};
            for (int k = 0; k < 4; ++k) {
                if (nx[k] >= 0 && ny[k] >= 0 && nx[k] < w && ny[k] < h) {
                    const int32_t o = cells[ny[k] * w + nx[k]];
                    if (o >= 0 && o != cells[i]) {
                        ++contact[{comp[i], o}];
                    }
                }
            }
        }
    }
    std::vector<int32_t> into(compLabel.size(), -1);
    std::vector<long> intoN(compLabel.size(), 0);
    for (const auto &[key, k] : contact) {
        if (k > intoN[key.first]) {
            intoN[key.first] = k;
            into[key.first] = key.second;
        }
    }
    bool changed = false;
    for (size_t i = 0; i < n; ++i) {
        if (cells[i] >= 0 && into[comp[i]] >= 0) {
            cells[i] = into[comp[i]];
            changed = true;
        }
    }
    if (!changed) {
        return;
    }
    for (size_t fi = 0; fi < m.faces.size(); ++fi) {
        if (faceLabel[fi] < 0) {
            continue;
        }
        const auto &f = m.faces[fi];
        const Point2 a = m.sites[f.v[0]];
        const Point2 b = m.sites[f.v[1]];
        const Point2 c = m.sites[f.v[2]];
        const int x = static_cast<int>(std::floor((a.x + b.x + c.x) / 3));
        const int y = static_cast<int>(std::floor((a.y + b.y + c.y) / 3));
        if (x >= 0 && y >= 0 && x < w && y < h && cells[static_cast<size_t>(y) * w + x] >= 0) {
            faceLabel[fi] = cells[static_cast<size_t>(y) * w + x];
        }
    }
}

/// Distance of every cell to the obstacles that bound the areas [px]: the building structure (`structureDt`,
/// clutter left out) without the obstacles that stand free inside one area (beds, racks, pillars, partitions
/// that touch no wall). Such an obstacle is a 4-connected component of structure cells whose free 4-neighbours
/// all lie in that one area and that does not reach the map's edge (it may go on beyond it). Walls, and
/// anything else that has another area (or an unlabelled free cell) beside it, are kept.
std::vector<float> boundingClearance(const std::vector<float> &structureDt, const std::vector<int32_t> &labels, int w,
                                     int h) {
    const size_t n = static_cast<size_t>(w) * static_cast<size_t>(h);
    if (structureDt.size() != n || labels.size() != n) {
        return structureDt;
    }
    std::vector<uint8_t> blocked(n, 0);
    for (size_t i = 0; i < n; ++i) {
        blocked[i] = structureDt[i] < 0.5f ? 1 : 0; // 0 on structure cells, >= 1 elsewhere
    }
    const Components comp = components4(blocked, w, h);
    constexpr int32_t kNoneYet = -2; // no free neighbour seen yet
    constexpr int32_t kBounding = -1;
    std::vector<int32_t> owner(static_cast<size_t>(comp.count), kNoneYet);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const size_t i = static_cast<size_t>(y) * w + x;
            const int32_t c = comp.id[i];
            if (c < 0 || owner[c] == kBounding) {
                continue;
            }
            if (x == 0 || y == 0 || x == w - 1 || y == h - 1) {
                owner[c] = kBounding;
                continue;
            }
            for (const size_t j : {i - 1, i + 1, i - static_cast<size_t>(w), i + static_cast<size_t>(w)}) {
                if (blocked[j] != 0) {
                    continue;
                }
                if (labels[j] < 0 || (owner[c] != kNoneYet && owner[c] != labels[j])) {
                    owner[c] = kBounding;
                    break;
                }
                owner[c] = labels[j];
            }
        }
    }
    bool freed = false;
    for (size_t i = 0; i < n; ++i) {
        if (blocked[i] != 0 && owner[comp.id[i]] >= 0) {
            blocked[i] = 0;
            freed = true;
        }
    }
    return freed ? distanceToBlocked(blocked, w, h) : structureDt;
}

/// Kinds from each area's shape (after the merge, so they describe the final areas):
///  - unknown: most of its cells are the map's unknown grey made free by the map's thresholds;
///  - sliver: no empty circle in it is as wide as the narrowest door (laser-ray slivers, gaps along walls);
///  - pocket: no passage to any other area and smaller than a room (free pockets inside walls);
///  - corridor: joining at least two areas and elongated, both by its typical width and by its widest circle.
///    Both widths are measured to the obstacles that bound the area (boundingClearance: walls, not clutter nor
///    what stands free inside it). Its area is at least corridorElongation times the square of its typical width
///    (4 x the mean distance of its cells to those obstacles: for a strip of width w and length L, area /
///    width^2 is L / w; a closed 1:2 rectangle gives 2.9, a square 2.25) and at least corridorWidestElongation
///    times the square of its widest circle's diameter (L / w for a strip, 1 for a square: a hall is no corridor;
///    a strip with a T junction, whose circle is 1.25 w wide, passes 2 from L / w = 3.1); or a connector however
///    short (see opensThroughTwoSides below);
///  - room otherwise.
void classifyAreas(const DelaunayMesh &m, const OccupancyGrid &grid, const RoomSet &rooms, const AreaParams &p,
                   AreaGraph &ag) {
    const size_t n = ag.areas.size();
    const int w = grid.meta.width;
    const int h = grid.meta.height;
    auto labelAt = [&](Point2 q) {
        const int c = static_cast<int>(std::floor(q.x));
        const int r = static_cast<int>(std::floor(q.y));
        return c >= 0 && r >= 0 && c < w && r < h ? ag.labels[static_cast<size_t>(r) * w + c] : -1;
    };
    // Widest empty circle per area (obstacles of every kind), by the cell its centre lies in (pockets the flood
    // never reached too): the sliver test.
    std::vector<double> maxR(n, 0.0);
    for (const auto &f : m.faces) {
        if (f.inFree) {
            const int32_t l = labelAt(f.circumcenter);
            if (l >= 0) {
                maxR[l] = std::max(maxR[l], f.radiusPx);
            }
        }
    }
    std::vector<long> unknownGrey(n, 0);
    if (grid.grey.size() == ag.labels.size()) {
        for (size_t i = 0; i < ag.labels.size(); ++i) {
            if (ag.labels[i] >= 0 && grid.grey[i] == kMapUnknownGrey) {
                ++unknownGrey[ag.labels[i]];
            }
        }
    }
    // Distances to the bounding obstacles: their mean over an area's cells is its typical width / 4 (a strip of
    // width w has mean w / 4), untouched by the bulges (junctions, door recesses) that widen its widest circle;
    // their maximum is its widest circle's radius. Furniture, racks and pillars standing in a ward, a warehouse
    // or a hall do not make it read as a strip, nor do they shrink its widest circle.
    const std::vector<float> dt = boundingClearance(rooms.structureClearancePx, ag.labels, w, h);
    std::vector<double> dtSum(n, 0.0);
    std::vector<double> dtMax(n, 0.0);
    for (size_t i = 0; i < ag.labels.size() && i < dt.size(); ++i) {
        if (ag.labels[i] >= 0 && dt[i] < 1e9f) {
            dtSum[ag.labels[i]] += dt[i];
            dtMax[ag.labels[i]] = std::max(dtMax[ag.labels[i]], static_cast<double>(dt[i]));
        }
    }
    std::vector<double> width(n, 0.0);
    for (size_t l = 0; l < n; ++l) {
        width[l] = ag.areas[l].cells > 0 ? 4.0 * dtSum[l] / static_cast<double>(ag.areas[l].cells) : 0.0;
    }
    const double minRoomPx = rooms.minRoomAreaPx;
    // A connector: a short stretch of corridor between two spaces (halls joined by a passage) opens into them
    // through its whole width at two sides or more, where a room has doors narrower than itself (or one open
    // side). Two of its passages are at least 0.75 x its typical width (a strip's typical width is its width;
    // a square room's is two thirds of its side), and it is at least corridorMinAreaM2 large (not a door's
    // recess between two areas).
    auto opensThroughTwoSides = [&](size_t l) {
        const double typicalM = width[l] * grid.meta.resolutionM;
        int wide = 0;
        for (const int32_t pid : ag.areas[l].passages) {
            wide += ag.passages[static_cast<size_t>(pid)].widthM >= 0.75 * typicalM;
        }
        return typicalM > 0 && wide >= 2 && ag.areas[l].areaM2 >= p.corridorMinAreaM2;
    };
    for (size_t l = 0; l < n; ++l) {
        Area &a = ag.areas[l];
        const auto cells = static_cast<double>(a.cells);
        if (a.cells > 0 && 2 * unknownGrey[l] > a.cells) {
            a.kind = AreaKind::kUnknown;
        } else if (2.0 * maxR[l] < rooms.doorMinPx) {
            a.kind = AreaKind::kSliver;
        } else if (a.passages.empty() && cells < minRoomPx) {
            a.kind = AreaKind::kPocket;
        } else if (a.neighbours.size() >= 2 && ((cells >= p.corridorElongation * width[l] * width[l] &&
                                                 cells >= p.corridorWidestElongation * 4.0 * dtMax[l] * dtMax[l]) ||
                                                opensThroughTwoSides(l))) {
            a.kind = AreaKind::kCorridor;
        } else {
            a.kind = AreaKind::kRoom;
        }
    }
}

} // namespace

const char *passageKindName(PassageKind k) {
    return k == PassageKind::kContact ? "contact" : "door";
}

const char *areaKindName(AreaKind k) {
    switch (k) {
    case AreaKind::kRoom:
        return "room";
    case AreaKind::kCorridor:
        return "corridor";
    case AreaKind::kPocket:
        return "pocket";
    case AreaKind::kSliver:
        return "sliver";
    case AreaKind::kUnknown:
        return "unknown";
    }
    return "room";
}

AreaGraph buildAreaGraph(const CleanGrid &clean, const VoronoiResult &vor, const RoomSet &rooms, const AreaParams &p) {
    AreaGraph ag;
    const OccupancyGrid &grid = clean.grid;
    ag.meta = grid.meta;
    const int w = grid.meta.width;
    const int h = grid.meta.height;
    const double res = grid.meta.resolutionM;
    const double pxPerM = 1.0 / res;
    const DelaunayMesh &m = vor.mesh;
    const auto nf = static_cast<int32_t>(m.faces.size());
    ag.labels.assign(static_cast<size_t>(w) * h, -1);
    if (nf == 0) {
        return ag;
    }

    std::vector<std::array<char, 3>> pass(m.faces.size());
    for (int32_t fi = 0; fi < nf; ++fi) {
        for (int i = 0; i < 3; ++i) {
            pass[fi][i] = m.faces[fi].nb[i] >= 0 && passable(m, grid, fi, i) ? 1 : 0;
        }
    }

    // Markers: rooms first, then corridor parts of the Topology Graph.
    std::vector<int32_t> label(m.faces.size(), -1);
    std::vector<AreaKind> kind;
    std::vector<int32_t> roomOf;
    for (const AlphaRoom &r : rooms.rooms) {
        kind.push_back(AreaKind::kRoom);
        roomOf.push_back(r.id);
    }
    for (int32_t fi = 0; fi < nf; ++fi) {
        label[fi] = rooms.faceRoom.empty() ? -1 : rooms.faceRoom[fi];
    }
    const TopologyGraph &tg = vor.graph;
    {
        // Non-room Voronoi vertices of the Topology Graph, grouped into connected parts.
        UnionFind uf(m.faces.size());
        std::vector<int32_t> vertexFace(tg.vertices.size(), -1);
        std::vector<double> partArea(m.faces.size(), 0.0);
        std::vector<char> isPart(m.faces.size(), 0);
        for (size_t e = 0; e < tg.edges.size(); ++e) {
            const TopoEdge &te = tg.edges[e];
            const size_t n = te.faces.size();
            for (size_t k = 0; k < n; ++k) {
                const int32_t f = te.faces[k];
                if (label[f] >= 0) {
                    continue;
                }
                isPart[f] = 1;
                if (p.splitCorridors) {
                    continue; // one part per edge run, joined below
                }
                if (k > 0 && label[te.faces[k - 1]] < 0) {
                    uf.unite(f, te.faces[k - 1]);
                }
            }
            if (p.splitCorridors) {
                for (size_t k = 1; k < n; ++k) {
                    if (label[te.faces[k]] < 0 && label[te.faces[k - 1]] < 0) {
                        uf.unite(te.faces[k], te.faces[k - 1]);
                    }
                }
                continue;
            }
            for (int32_t end : {te.a, te.b}) {
                const int32_t f = end == te.a ? te.faces.front() : te.faces.back();
                if (label[f] >= 0) {
                    continue;
                }
                if (vertexFace[end] < 0) {
                    vertexFace[end] = f;
                } else {
                    uf.unite(vertexFace[end], f);
                }
            }
        }
        std::vector<std::vector<int32_t>> roomsTouched(m.faces.size());
        for (const TopoEdge &te : tg.edges) {
            for (size_t k = 0; k < te.faces.size(); ++k) {
                const int32_t f = te.faces[k];
                if (!isPart[f]) {
                    continue;
                }
                auto &touched = roomsTouched[uf.find(f)];
                for (size_t nb : {k - 1, k + 1}) {
                    if (nb < te.faces.size() && label[te.faces[nb]] >= 0 &&
                        std::find(touched.begin(), touched.end(), label[te.faces[nb]]) == touched.end()) {
                        touched.push_back(label[te.faces[nb]]);
                    }
                }
            }
        }
        for (int32_t f = 0; f < nf; ++f) {
            if (isPart[f]) {
                partArea[uf.find(f)] += mesh::faceArea(m, f);
            }
        }
        const double minPx = p.corridorMinAreaM2 * pxPerM * pxPerM;
        std::vector<int32_t> partLabel(m.faces.size(), -1);
        for (int32_t f = 0; f < nf; ++f) {
            if (!isPart[f]) {
                continue;
            }
            const int32_t root = uf.find(f);
            // A part hanging off one room is a dead end of that room (the paper's rule); a small part between
            // rooms is a door gap, split between them by the flood. Larger parts joining rooms are corridors.
            const size_t nRooms = roomsTouched[root].size();
            if (!p.splitCorridors &&
                ((nRooms == 1 && partArea[root] < 3 * minPx) || (nRooms >= 2 && partArea[root] < minPx))) {
                continue;
            }
            if (partLabel[root] < 0) {
                partLabel[root] = static_cast<int32_t>(kind.size());
                kind.push_back(AreaKind::kCorridor);
                roomOf.push_back(-1);
            }
            label[f] = partLabel[root];
        }
    }
    floodFaces(m, pass, label);

    // Label image, then merge areas that are too small into the neighbour they share most boundary with.
    std::vector<int32_t> cellLabel = rasterize(m, grid, label);
    {
        // Free pockets the Topology Graph never reaches (laser rays through windows, closed-off rooms too
        // small for a Voronoi edge) keep their space as areas of their own.
        cv::Mat pocket(h, w, CV_8U, cv::Scalar(0));
        for (size_t i = 0; i < cellLabel.size(); ++i) {
            pocket.data[i] = (cellLabel[i] < 0 && grid.cells[i] == Cell::kFree) ? 255 : 0;
        }
        cv::Mat cc;
        cv::Mat stats;
        cv::Mat centroids;
        const int n = cv::connectedComponentsWithStats(pocket, cc, stats, centroids, 8, CV_32S);
        std::vector<int32_t> pocketLabel(static_cast<size_t>(n), -1);
        const double minPocket = p.islandMinAreaM2 * pxPerM * pxPerM;
        for (int k = 1; k < n; ++k) {
            if (stats.at<int>(k, cv::CC_STAT_AREA) >= minPocket) {
                pocketLabel[k] = static_cast<int32_t>(kind.size());
                kind.push_back(AreaKind::kRoom);
                roomOf.push_back(-1);
            }
        }
        for (size_t i = 0; i < cellLabel.size(); ++i) {
            const int k = reinterpret_cast<const int32_t *>(cc.data)[i];
            if (k > 0 && pocketLabel[k] >= 0) {
                cellLabel[i] = pocketLabel[k];
            }
        }
    }
    const auto nLab = static_cast<int32_t>(kind.size());
    std::vector<long> cells(nLab, 0);
    std::map<std::pair<int32_t, int32_t>, long> border;
    for (int r = 0; r < h; ++r) {
        for (int c = 0; c < w; ++c) {
            const int32_t l = cellLabel[static_cast<size_t>(r) * w + c];
            if (l < 0) {
                continue;
            }
            ++cells[l];
            if (c + 1 < w) {
                const int32_t o = cellLabel[static_cast<size_t>(r) * w + c + 1];
                if (o >= 0 && o != l) {
                    ++border[{std::min(l, o), std::max(l, o)}];
                }
            }
            if (r + 1 < h) {
                const int32_t o = cellLabel[static_cast<size_t>(r + 1) * w + c];
                if (o >= 0 && o != l) {
                    ++border[{std::min(l, o), std::max(l, o)}];
                }
            }
        }
    }
    UnionFind merge(static_cast<size_t>(nLab));
    std::vector<long> size = cells;
    mergeOpenAreas(m, label, kind, roomOf, rooms, border, p, merge, size);
    std::vector<int32_t> order(nLab);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int32_t a, int32_t b) { return cells[a] < cells[b]; });
    const double minCells = p.minAreaM2 * pxPerM * pxPerM;
    for (int32_t l : order) {
        const int32_t root = merge.find(l);
        if (static_cast<double>(size[root]) >= minCells || size[root] == 0) {
            continue;
        }
        std::map<int32_t, long> shared;
        for (const auto &[pr, n] : border) {
            const int32_t a = merge.find(pr.first);
            const int32_t b = merge.find(pr.second);
            if (a == root && b != root) {
                shared[b] += n;
            } else if (b == root && a != root) {
                shared[a] += n;
            }
        }
        int32_t best = -1;
        long bestN = 0;
        for (const auto &[o, n] : shared) {
            if (n > bestN) {
                best = o;
                bestN = n;
            }
        }
        if (best < 0) {
            continue;
        }
        const int32_t into = best;
        const long total = size[root] + size[into];
        if (kind[root] == AreaKind::kRoom && kind[into] != AreaKind::kRoom) {
            kind[into] = AreaKind::kRoom;
            roomOf[into] = roomOf[root];
        }
        merge.parent[root] = into;
        size[into] = total;
    }
    // Compact ids in raster order of first cell (deterministic, top-left first).
    std::vector<int32_t> finalId(nLab, -1);
    int32_t next = 0;
    for (int32_t &l : cellLabel) {
        if (l < 0) {
            continue;
        }
        const int32_t root = merge.find(l);
        if (finalId[root] < 0) {
            finalId[root] = next++;
            Area a;
            a.id = finalId[root];
            a.kind = kind[root];
            a.roomId = roomOf[root];
            ag.areas.push_back(a);
        }
        l = finalId[root];
    }
    for (int32_t &l : label) {
        if (l >= 0) {
            l = finalId[merge.find(l)];
        }
    }
    keepAreasConnected(m, w, h, static_cast<int32_t>(ag.areas.size()), cellLabel, label);
    ag.labels = std::move(cellLabel);
    for (int32_t l : ag.labels) {
        if (l >= 0) {
            ++ag.areas[l].cells;
        }
    }
    for (Area &a : ag.areas) {
        a.areaM2 = static_cast<double>(a.cells) * res * res;
    }

    // Passages: connected groups of passable Delaunay edges between faces of two different areas.
    struct Cut {
        int32_t a, b, s0, s1;
    };
    std::vector<Cut> cuts;
    for (int32_t fi = 0; fi < nf; ++fi) {
        const auto &f = m.faces[fi];
        for (int i = 0; i < 3; ++i) {
            const int32_t g = f.nb[i];
            if (g <= fi || !pass[fi][i] || label[fi] < 0 || label[g] < 0 || label[fi] == label[g]) {
                continue;
            }
            cuts.push_back(
                {std::min(label[fi], label[g]), std::max(label[fi], label[g]), f.v[(i + 1) % 3], f.v[(i + 2) % 3]});
        }
    }
    std::sort(cuts.begin(), cuts.end(), [](const Cut &x, const Cut &y) {
        return std::tie(x.a, x.b, x.s0, x.s1) < std::tie(y.a, y.b, y.s0, y.s1);
    });
    for (size_t i = 0; i < cuts.size();) {
        size_t j = i;
        while (j < cuts.size() && cuts[j].a == cuts[i].a && cuts[j].b == cuts[i].b) {
            ++j;
        }
        // Group this pair's cut edges by shared sites.
        std::unordered_map<int32_t, int32_t> siteIdx;
        std::vector<int32_t> sites;
        for (size_t k = i; k < j; ++k) {
            for (int32_t s : {cuts[k].s0, cuts[k].s1}) {
                if (siteIdx.emplace(s, static_cast<int32_t>(sites.size())).second) {
                    sites.push_back(s);
                }
            }
        }
        UnionFind uf(sites.size());
        for (size_t k = i; k < j; ++k) {
            uf.unite(siteIdx[cuts[k].s0], siteIdx[cuts[k].s1]);
        }
        std::map<int32_t, std::vector<int32_t>> groups;
        for (size_t k = 0; k < sites.size(); ++k) {
            groups[uf.find(static_cast<int32_t>(k))].push_back(sites[k]);
        }
        for (const auto &[root, members] : groups) {
            // The passage line joins the two farthest sites of the group (jamb to jamb).
            Segment best{m.sites[members[0]], m.sites[members[0]]};
            double bestD = -1;
            for (size_t u = 0; u < members.size(); ++u) {
                for (size_t v = u + 1; v < members.size(); ++v) {
                    const double d = dist(m.sites[members[u]], m.sites[members[v]]);
                    if (d > bestD) {
                        bestD = d;
                        best = {m.sites[members[u]], m.sites[members[v]]};
                    }
                }
            }
            // A gap narrower than the narrowest door is a crack in a wall, never a passage.
            if (bestD < std::max(2.0, rooms.doorMinPx)) {
                continue;
            }
            Passage ps;
            ps.id = static_cast<int32_t>(ag.passages.size());
            ps.line = best;
            ps.areaA = cuts[i].a;
            ps.areaB = cuts[i].b;
            ps.center = {(best.a.x + best.b.x) / 2, (best.a.y + best.b.y) / 2};
            ps.widthM = bestD * res;
            ag.passages.push_back(ps);
        }
        i = j;
    }
    for (const Passage &ps : ag.passages) {
        for (auto [x, y] : {std::pair{ps.areaA, ps.areaB}, std::pair{ps.areaB, ps.areaA}}) {
            Area &a = ag.areas[x];
            a.passages.push_back(ps.id);
            if (std::find(a.neighbours.begin(), a.neighbours.end(), y) == a.neighbours.end()) {
                a.neighbours.push_back(y);
            }
        }
    }
    for (Area &a : ag.areas) {
        std::sort(a.neighbours.begin(), a.neighbours.end());
    }
    contoursOf(ag.labels, w, h, ag.areas);
    classifyAreas(m, grid, rooms, p, ag);
    addContactPassages(ag, p); // after the kinds, which read door passages only

    // Edge polygons before the merge: the same flood seeded with each Topology Graph edge's vertices.
    std::vector<int32_t> edgeLabel(m.faces.size(), -1);
    for (int32_t fi = 0; fi < nf; ++fi) {
        edgeLabel[fi] = vor.faceEdge.empty() ? -1 : vor.faceEdge[fi];
    }
    floodFaces(m, pass, edgeLabel);
    const auto nEdges = static_cast<int32_t>(tg.edges.size());
    auto rings = mesh::traceLabelRings(m, edgeLabel, nEdges);
    std::vector<std::map<int32_t, long>> votes(static_cast<size_t>(nEdges));
    for (int32_t fi = 0; fi < nf; ++fi) {
        if (edgeLabel[fi] >= 0 && label[fi] >= 0) {
            ++votes[edgeLabel[fi]][label[fi]];
        }
    }
    for (int32_t e = 0; e < nEdges; ++e) {
        EdgePolygon ep;
        ep.topoEdge = e;
        long bestN = 0;
        for (const auto &[a, n] : votes[e]) {
            if (n > bestN) {
                bestN = n;
                ep.area = a;
            }
        }
        ep.polygons = groupRings(std::move(rings[e]));
        ag.unmerged.push_back(std::move(ep));
    }
    return ag;
}

} // namespace ag
