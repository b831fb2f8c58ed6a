// The figure layers. Pure consumers of stage results: they pick colours, place labels and draw, nothing else.
#include "ag/render/layers.hpp"

#include "ag/errors.hpp"
#include "ag/pipeline.hpp"
#include "ag/render/colour_vision.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>

namespace ag::render {

namespace {

Color withOpacity(Color c, double opacity) {
    c.a = static_cast<uint8_t>(std::lround(c.a * std::clamp(opacity, 0.0, 1.0)));
    return c;
}

Polygon ringsAsPolygon(const std::vector<Ring> &rings) {
    Polygon p;
    if (rings.empty()) {
        return p;
    }
    p.outer = rings.front();
    p.holes.assign(rings.begin() + 1, rings.end());
    return p;
}

/// Smallest area number a crowded figure falls back to [pt at the final size] (print journals ask for >= 6 pt).
constexpr double kSmallestLabelPt = 6.0;

/// Axis-aligned box in figure units.
struct Box {
    double x0, y0, x1, y1;
    [[nodiscard]] bool overlaps(const Box &o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
};

Box textBoxAt(Point2 centerFig, const TextExtent &e, double pad) {
    return {centerFig.x - e.width / 2 - pad, centerFig.y - e.height / 2 - pad, centerFig.x + e.width / 2 + pad,
            centerFig.y + e.height / 2 + pad};
}

/// What placeTexts does with a text that finds no free place near its point.
struct Crowding {
    double shrinkTo = 0.0;    ///< try again at this font size first (only if smaller) [figure units]; 0 = never
    bool dropCrowded = false; ///< then leave it out; false = draw it on its point anyway
};

/// Places centred texts without overlaps: each tries its own point, then nearby offsets (widening rings); a text
/// moved far from its point gets a thin leader line. Earlier items have priority; `placed` holds the boxes taken
/// so far (by earlier calls too) and gets the new ones. A text with no free place is shrunk and/or dropped as
/// `crowding` says. Returns how many were left out.
size_t placeTexts(Canvas &c, const std::vector<std::pair<Point2, std::string>> &items, const TextStyle &ts,
                  const Stroke &leader, std::vector<Box> &placed, const Crowding &crowding = {}) {
    const View &v = c.view();
    // Labels stay on the map, never in the legend strip below it.
    const Box frame{0.0, 0.0, static_cast<double>(v.width), static_cast<double>(v.mapFrameBottom())};
    std::vector<double> sizes = {ts.size};
    if (crowding.shrinkTo > 0.0 && crowding.shrinkTo < ts.size) {
        sizes.push_back(crowding.shrinkTo);
    }
    size_t dropped = 0;
    for (const auto &[at, text] : items) {
        const Point2 f = v.toFigure(at);
        bool done = false;
        for (size_t k = 0; k < sizes.size() && !done; ++k) {
            TextStyle centred = ts;
            centred.anchor = Anchor::kCenter;
            centred.size = sizes[k];
            const TextExtent e = measureText(text, centred);
            const double stepX = e.width * 0.75 + 2.0;
            const double stepY = e.height * 0.75 + 2.0;
            for (int ring = 0; ring <= 3 && !done; ++ring) {
                static const int kDirs[9][2] = {{0, 0},  {0, -1},  {0, 1}, {1, 0}, {-1, 0},
                                                {1, -1}, {-1, -1}, {1, 1}, {-1, 1}};
                for (int d = ring == 0 ? 0 : 1; d < (ring == 0 ? 1 : 9) && !done; ++d) {
                    const Point2 cand{f.x + kDirs[d][0] * stepX * ring, f.y + kDirs[d][1] * stepY * ring};
                    const Box b = textBoxAt(cand, e, 1.0);
                    if (b.x0 < frame.x0 || b.y0 < frame.y0 || b.x1 > frame.x1 || b.y1 > frame.y1) {
                        continue;
                    }
                    if (std::any_of(placed.begin(), placed.end(), [&](const Box &o) { return o.overlaps(b); })) {
                        continue;
                    }
                    placed.push_back(b);
                    if (ring >= 2 && leader.visible()) {
                        // Leader from the anchor point to the nearest edge of the moved label.
                        const Point2 edge{std::clamp(f.x, b.x0, b.x1), std::clamp(f.y, b.y0, b.y1)};
                        c.polyline({at, v.fromFigure(edge)}, leader);
                    }
                    c.text(v.fromFigure(cand), text, centred);
                    done = true;
                }
            }
        }
        if (!done && crowding.dropCrowded) {
            ++dropped;
        } else if (!done) {
            // Nowhere free nearby: draw in place rather than drop it (a dropped debug id is worse than an overlap).
            TextStyle centred = ts;
            centred.anchor = Anchor::kCenter;
            placed.push_back(textBoxAt(f, measureText(text, centred), 1.0));
            c.text(at, text, centred);
        }
    }
    return dropped;
}

/// The map rows drawn: those above the bottom of the map frame (a legend strip under a cropped map must not
/// show the map rows below the crop).
int visibleRows(const View &v, int height) {
    const double bottom = v.fromFigure({0.0, static_cast<double>(v.mapFrameBottom())}).y;
    return std::clamp(static_cast<int>(std::ceil(bottom - 1e-9)), 0, height);
}

/// "v12" etc. (built by appending: GCC 12 warns falsely on `"v" + std::to_string(i)`).
std::string prefixed(char prefix, long long id) {
    std::string s(1, prefix);
    s += std::to_string(id);
    return s;
}

Point2 midPoint(const std::vector<Point2> &pl) {
    return pl[pl.size() / 2];
}

std::vector<int> vertexDegrees(const TopologyGraph &g) {
    std::vector<int> deg(g.vertices.size(), 0);
    for (const TopoEdge &e : g.edges) {
        for (int32_t v : {e.a, e.b}) {
            if (v >= 0 && static_cast<size_t>(v) < deg.size()) {
                ++deg[static_cast<size_t>(v)];
            }
        }
    }
    return deg;
}

/// Greedy colouring of an adjacency list, largest degree first, smallest free colour.
std::vector<int> greedyColour(const std::vector<std::set<int>> &adj) {
    const size_t n = adj.size();
    std::vector<size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return adj[a].size() > adj[b].size(); });
    std::vector<int> colour(n, -1);
    for (size_t i : order) {
        std::vector<bool> used(adj[i].size() + 1, false);
        for (int j : adj[i]) {
            const int cj = colour[static_cast<size_t>(j)];
            if (cj >= 0 && static_cast<size_t>(cj) < used.size()) {
                used[static_cast<size_t>(cj)] = true;
            }
        }
        int c = 0;
        while (used[static_cast<size_t>(c)]) {
            ++c;
        }
        colour[i] = c;
    }
    return colour;
}

Stroke leaderStroke(const TextStyle &ts) {
    Stroke s;
    s.color = ts.color;
    s.width = std::max(0.5, ts.size / 14.0);
    return s;
}

} // namespace

namespace {

/// ΔE (CIE76, the worst of normal vision, deuteranopia, protanopia and tritanopia) above which two fills read as
/// different colours to every reader.
constexpr double kClearlyDifferent = 20.0;

} // namespace

std::vector<int> colourAreas(const AreaGraph &graph, const std::vector<Color> &palette) {
    return colourAreas(graph, findAreaNeighbours(graph), palette);
}

std::vector<int> colourAreas(const AreaGraph &graph, const AreaNeighbours &neighbours,
                             const std::vector<Color> &palette) {
    const size_t n = graph.areas.size();
    if (neighbours.joined.size() != n || neighbours.facing.size() != n) {
        // Not computed for this graph (a hand-made result): find them here.
        return colourAreas(graph, findAreaNeighbours(graph), palette);
    }
    // Hard constraint: areas joined by a passage (or listed as neighbours) never share a colour. Soft: areas
    // facing each other across a wall up to 0.5 m thick should look different too.
    const std::vector<std::vector<int32_t>> &adj = neighbours.joined;
    const std::vector<std::vector<int32_t>> &facing = neighbours.facing;
    std::vector<size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
        return adj[a].size() + facing[a].size() > adj[b].size() + facing[b].size();
    });
    const int paletteSize = static_cast<int>(palette.size());
    std::vector<std::vector<double>> distance(palette.size(), std::vector<double>(palette.size(), 0.0));
    for (size_t a = 0; a < palette.size(); ++a) {
        for (size_t b = 0; b < palette.size(); ++b) {
            distance[a][b] = worstDeltaE(palette[a], palette[b]);
        }
    }
    std::vector<int> colour(n, -1);
    std::vector<int> used(palette.size(), 0);
    for (size_t i : order) {
        auto takenByNeighbour = [&](int c) {
            return std::any_of(adj[i].begin(), adj[i].end(),
                               [&](int32_t j) { return colour[static_cast<size_t>(j)] == c; });
        };
        // Among palette colours no neighbour has, prefer those clearly different from every coloured neighbour
        // (facing ones included) and of these the least used, so the whole palette is used; if none is clearly
        // different, take the one farthest from the neighbours' colours.
        int best = -1;
        double bestScore = -1.0;
        bool bestGood = false;
        for (int c = 0; c < paletteSize; ++c) {
            if (takenByNeighbour(c)) {
                continue;
            }
            double score = 1e9;
            for (const std::vector<int32_t> *set : {&adj[i], &facing[i]}) {
                for (int32_t j : *set) {
                    const int cj = colour[static_cast<size_t>(j)];
                    if (cj >= 0 && cj < paletteSize) {
                        score = std::min(score, distance[static_cast<size_t>(c)][static_cast<size_t>(cj)]);
                    }
                }
            }
            const bool good = score >= kClearlyDifferent;
            bool better = false;
            if (best < 0) {
                better = true;
            } else if (good != bestGood) {
                better = good;
            } else if (good) {
                better = used[static_cast<size_t>(c)] < used[static_cast<size_t>(best)];
            } else {
                better = score > bestScore;
            }
            if (better) {
                best = c;
                bestScore = score;
                bestGood = good;
            }
        }
        if (best < 0) {
            // Palette exhausted by neighbours: an index past the palette (paletteColor makes a distinct shade).
            best = std::max(0, paletteSize);
            while (takenByNeighbour(best)) {
                ++best;
            }
        } else {
            ++used[static_cast<size_t>(best)];
        }
        colour[i] = best;
    }
    return colour;
}

Color mapClassColor(const Style &s, CellClass k) {
    switch (k) {
    case CellClass::kFree:
        return s.mapFree;
    case CellClass::kOccupied:
        return s.mapOccupied;
    case CellClass::kUnknown:
        return s.mapUnknown;
    case CellClass::kOutside:
        break;
    }
    // A translucent outside colour is laid over the unknown colour (one opaque colour for the class).
    return over(s.mapOutside, s.mapUnknown);
}

void drawMap(Canvas &c, const OccupancyGrid &grid, const CellClasses &classes, const Style &s) {
    const MapMeta &m = grid.meta;
    const size_t n = static_cast<size_t>(std::max(0, m.width)) * static_cast<size_t>(std::max(0, m.height));
    if (n == 0 || grid.cells.size() != n) {
        return;
    }
    // Each class in one colour. A style without an outside colour (alpha 0) shows the map's own cells there.
    const bool outsideShown = s.mapOutside.visible() && classes.cells.size() == n;
    Color lut[4];
    for (int k = 0; k < 4; ++k) {
        lut[k] = mapClassColor(s, static_cast<CellClass>(k));
    }
    // One palette index a cell: the class (or the map's own cell) names its colour; rows below the figure's map
    // frame stay transparent (an index past the palette).
    RasterImage img;
    img.width = m.width;
    img.height = m.height;
    img.palette.assign(lut, lut + 4);
    img.index.resize(n, 4);
    const size_t shown = static_cast<size_t>(visibleRows(c.view(), m.height)) * static_cast<size_t>(m.width);
    for (size_t i = 0; i < shown; ++i) {
        const auto k = outsideShown ? static_cast<uint8_t>(classes.cells[i]) : static_cast<uint8_t>(grid.cells[i]);
        img.index[i] = std::min<uint8_t>(3, k);
    }
    c.image(img, {0.0, 0.0}, 1.0);
}

void drawVoronoi(Canvas &c, const VoronoiResult &vor, const Style &s) {
    c.segments(vor.rawEdges, s.voronoi);
}

void drawTopology(Canvas &c, const TopologyGraph &graph, const Style &s) {
    // Junction edges first, dead ends above them (they are thinner and dashed).
    for (bool deadEnd : {false, true}) {
        for (const TopoEdge &e : graph.edges) {
            if (e.deadEnd == deadEnd) {
                c.polyline(e.polyline, deadEnd ? s.topoDeadEnd : s.topoJunction);
            }
        }
    }
    const std::vector<int> deg = vertexDegrees(graph);
    const Fill solid{s.topoVertexColor};
    Stroke ring;
    ring.color = s.topoVertexColor;
    ring.width = std::max(0.75, s.topoVertexRadius / 2.5);
    for (size_t i = 0; i < graph.vertices.size(); ++i) {
        if (deg[i] == 1) {
            // Dead-end vertices hollow, junctions solid (as in the paper's figure).
            c.circle(graph.vertices[i].p, s.topoVertexRadius, Fill{s.mapFree}, ring);
        } else if (deg[i] >= 3) {
            c.circle(graph.vertices[i].p, s.topoVertexRadius, solid, Stroke{});
        }
    }
}

void drawBoundary(Canvas &c, const std::vector<Ring> &boundary, const Style &s) {
    for (const Ring &r : boundary) {
        c.polyline(r, s.boundary, true);
    }
}

void drawAlphaRooms(Canvas &c, const RoomSet &rooms, const AreaGraph &graph, const Style &s,
                    const AreaNeighbours &neighbours) {
    // Each room in the colour of the area made from it (touching rooms make neighbouring areas, so they differ),
    // at the style's room-fill opacity; a room without an area keeps the style's fill.
    const std::vector<int> colour = colourAreas(graph, neighbours, shownFills(s));
    for (const AlphaRoom &room : rooms.rooms) {
        Fill fill = s.roomFill;
        for (size_t i = 0; i < graph.areas.size(); ++i) {
            if (graph.areas[i].roomId == room.id && fill.visible()) {
                const Color p = paletteColor(s, colour[i]);
                fill.color = Color{p.r, p.g, p.b, std::max<uint8_t>(s.roomFill.color.a, 110)};
                break;
            }
        }
        c.polygon(ringsAsPolygon(room.outlines), fill, s.roomOutline);
    }
}

void drawAreasUnmerged(Canvas &c, const AreaGraph &graph, const TopologyGraph &topo, const Style &s,
                       const AreaNeighbours &neighbours) {
    // Colour edge polygons so polygons of Topology Graph edges meeting at a vertex differ.
    const size_t n = graph.unmerged.size();
    std::vector<std::vector<int>> byVertex(topo.vertices.size());
    for (size_t i = 0; i < n; ++i) {
        const int32_t e = graph.unmerged[i].topoEdge;
        if (e < 0 || static_cast<size_t>(e) >= topo.edges.size()) {
            continue;
        }
        for (int32_t v : {topo.edges[static_cast<size_t>(e)].a, topo.edges[static_cast<size_t>(e)].b}) {
            if (v >= 0 && static_cast<size_t>(v) < byVertex.size()) {
                byVertex[static_cast<size_t>(v)].push_back(static_cast<int>(i));
            }
        }
    }
    std::vector<std::set<int>> adj(n);
    for (const auto &list : byVertex) {
        for (int a : list) {
            for (int b : list) {
                if (a != b) {
                    adj[static_cast<size_t>(a)].insert(b);
                }
            }
        }
    }
    // Each edge polygon takes the hue of the area it is merged into (as the areas layer colours it), so the merge
    // can be read; pieces meeting at a Topology Graph vertex alternate between that hue and a lighter tint, so the
    // pieces stay apart. An edge polygon of no area keeps a palette colour of its own.
    const std::vector<int> shade = greedyColour(adj);
    const std::vector<int> areaColour = colourAreas(graph, neighbours, shownFills(s));
    for (size_t i = 0; i < n; ++i) {
        const int32_t a = graph.unmerged[i].area;
        Color base = a >= 0 && static_cast<size_t>(a) < areaColour.size()
                         ? paletteColor(s, areaColour[static_cast<size_t>(a)])
                         : paletteColor(s, shade[i]);
        if (shade[i] % 2 == 1) {
            base = over(Color{base.r, base.g, base.b, 150}, Color{255, 255, 255, 255});
        }
        const Fill fill{withOpacity(base, s.unmergedFillOpacity)};
        for (const Polygon &p : graph.unmerged[i].polygons) {
            c.polygon(p, fill, s.unmergedOutline);
        }
    }
}

std::vector<Color> shownFills(const Style &s) {
    std::vector<Color> out;
    for (const Color &c : s.palette) {
        out.push_back(over(withOpacity(c, s.areaFillOpacity), s.mapFree));
    }
    return out;
}

void drawAreas(Canvas &c, const AreaGraph &graph, const Style &s, const AreaNeighbours &neighbours) {
    // Colours are chosen as they look: each fill over free space at the style's opacity.
    const std::vector<int> colour = colourAreas(graph, neighbours, shownFills(s));
    for (size_t i = 0; i < graph.areas.size(); ++i) {
        const Fill fill{withOpacity(paletteColor(s, colour[i]), s.areaFillOpacity)};
        const std::string id = "area-" + std::to_string(graph.areas[i].id);
        for (size_t k = 0; k < graph.areas[i].polygons.size(); ++k) {
            c.nameNext(k == 0 ? id : id + "-" + std::to_string(k + 1));
            c.polygon(graph.areas[i].polygons[k], fill, s.areaOutline);
        }
    }
}

void drawErrors(Canvas &c, const SegmentationErrors &errors, const Style &s) {
    if (errors.empty() || errors.pixels.size() != static_cast<size_t>(errors.width) * errors.height) {
        return;
    }
    RasterImage img;
    img.width = errors.width;
    img.height = errors.height;
    const Color none{0, 0, 0, 0};
    img.palette = {none, s.errorMerged, s.errorSplit, s.errorOutside, s.errorCorrect};
    img.index.assign(errors.pixels.size(), 0);
    const size_t shown = static_cast<size_t>(visibleRows(c.view(), errors.height)) * static_cast<size_t>(errors.width);
    for (size_t i = 0; i < shown; ++i) {
        img.index[i] = static_cast<uint8_t>(std::min<size_t>(4, errors.pixels[i]));
    }
    c.image(img, {0.0, 0.0}, 1.0);
    for (const std::vector<Ring> &room : errors.outlines) {
        for (const Ring &r : room) {
            c.polyline(r, s.gtOutline, true);
        }
    }
}

namespace {
/// Door passages: the ones figures draw as passage lines (a contact is a piece of border, not a line to draw).
size_t doorCount(const AreaGraph &graph) {
    return static_cast<size_t>(std::count_if(graph.passages.begin(), graph.passages.end(),
                                             [](const Passage &p) { return p.kind == PassageKind::kDoor; }));
}
} // namespace

void drawPassages(Canvas &c, const AreaGraph &graph, const Style &s) {
    std::vector<Segment> segs;
    segs.reserve(graph.passages.size());
    for (const Passage &p : graph.passages) {
        if (p.kind == PassageKind::kDoor) {
            segs.push_back(p.line);
        }
    }
    // All casings below all lines, so a casing never cuts through a neighbouring passage.
    c.segments(segs, s.passage.casing);
    c.segments(segs, s.passage.line);
    if (s.passageEndRadius > 0.0) {
        for (const Segment &g : segs) {
            c.circle(g.a, s.passageEndRadius, Fill{s.passage.line.color}, Stroke{});
            c.circle(g.b, s.passageEndRadius, Fill{s.passage.line.color}, Stroke{});
        }
    }
}

void drawPassageGraph(Canvas &c, const PlanOverlay &plan, const Style &s) {
    c.segments(plan.passageEdges, s.passageGraphEdge);
    Stroke outline;
    outline.color = Color{255, 255, 255, 255};
    outline.width = std::max(0.5, s.passageGraphVertexRadius / 3.0);
    for (const Point2 &p : plan.passageVertices) {
        c.circle(p, s.passageGraphVertexRadius, Fill{s.passageGraphVertexColor}, outline);
    }
}

namespace {

/// Path `i`'s line: its palette colour, and from the second path on a dash pattern and a thinner line, so paths
/// lying on top of each other stay told apart (the first, solid and widest, shows beneath the others).
Stroke pathStroke(const Style &s, size_t i) {
    Stroke line = s.path.line;
    if (!s.pathPalette.empty()) {
        line.color = s.pathPalette[i % s.pathPalette.size()];
    }
    const double w = line.width;
    switch (i % 3) {
    case 1:
        line.width = w * 0.8;
        line.dash = {w * 2.5, w * 1.2};
        break;
    case 2:
        line.width = w * 0.65;
        line.dash = {w * 0.9, w * 1.1};
        break;
    default:
        break;
    }
    return line;
}

/// A square of half side `r` [figure units] around `at` [map px].
Polygon squareAt(const View &v, Point2 at, double r) {
    const Point2 f = v.toFigure(at);
    Polygon p;
    p.outer = {v.fromFigure({f.x - r, f.y - r}), v.fromFigure({f.x + r, f.y - r}), v.fromFigure({f.x + r, f.y + r}),
               v.fromFigure({f.x - r, f.y + r})};
    return p;
}

Stroke endOutline(const Style &s) {
    Stroke ring;
    ring.color = s.path.casing.visible() ? s.path.casing.color : Color{255, 255, 255, 255};
    ring.width = std::max(0.75, s.path.line.width * 0.5);
    return ring;
}

} // namespace

void drawPaths(Canvas &c, const PlanOverlay &plan, const Style &s) {
    for (const auto &path : plan.paths) {
        c.polyline(path, s.path.casing);
    }
    for (size_t i = 0; i < plan.paths.size(); ++i) {
        if (!plan.paths[i].empty()) {
            c.polyline(plan.paths[i], pathStroke(s, i));
        }
    }
    if (s.pathEndRadius <= 0.0 || plan.paths.empty() || plan.paths.front().empty()) {
        return;
    }
    // One start (a disc) and one goal (a square), in black, whatever the number of paths.
    const Point2 start = plan.hasEnds ? plan.start : plan.paths.front().front();
    const Point2 goal = plan.hasEnds ? plan.goal : plan.paths.front().back();
    const Fill mark{s.label.color.visible() ? s.label.color : Color{0, 0, 0, 255}};
    c.circle(start, s.pathEndRadius, mark, endOutline(s));
    c.polygon(squareAt(c.view(), goal, s.pathEndRadius * 0.9), mark, endOutline(s));
}

void drawIds(Canvas &c, const PipelineResult &r, const PlanOverlay &plan, const std::vector<std::string> &shown,
             const Style &s) {
    // The ids of every shown layer that has them, placed together so they never overlap one another; each kind in
    // its layer's colour. Order: passages, rooms, Passage Graph, Topology Graph vertices, then edges.
    struct Item {
        Point2 at;
        std::string text;
        TextStyle style;
    };
    std::vector<Item> items;
    auto on = [&](const char *l) { return std::find(shown.begin(), shown.end(), l) != shown.end(); };
    const AreaGraph &graph = r.areaGraph;
    const TopologyGraph &topo = r.voronoi.graph;
    if (on("passages")) {
        TextStyle ts = s.idText;
        ts.color = s.passage.line.color;
        for (const Passage &p : graph.passages) {
            if (p.kind == PassageKind::kDoor) {
                items.push_back({p.center, prefixed('p', p.id), ts});
            }
        }
    }
    if (on("alpha-rooms")) {
        TextStyle ts = s.idText;
        ts.color = s.roomOutline.color;
        for (const AlphaRoom &room : r.rooms.rooms) {
            // The room's id goes at the label point of the area made from it (no centroid computed here).
            for (const Area &a : graph.areas) {
                if (a.roomId == room.id) {
                    items.push_back({a.labelPoint, prefixed('R', room.id), ts});
                    break;
                }
            }
        }
    }
    if (on("passage-graph")) {
        for (size_t i = 0; i < plan.passageVertices.size(); ++i) {
            items.push_back({plan.passageVertices[i], prefixed('n', static_cast<long long>(i)), s.idText});
        }
    }
    if (on("topology")) {
        for (size_t i = 0; i < topo.vertices.size(); ++i) {
            items.push_back({topo.vertices[i].p, prefixed('v', static_cast<long long>(i)), s.idText});
        }
    }
    if (on("topology") || on("areas-unmerged")) {
        for (size_t i = 0; i < topo.edges.size(); ++i) {
            if (!topo.edges[i].polyline.empty()) {
                items.push_back({midPoint(topo.edges[i].polyline), prefixed('e', static_cast<long long>(i)), s.idText});
            }
        }
    }
    // One placement per text style keeps each kind's colour; the boxes taken are shared by all.
    std::vector<std::pair<Point2, std::string>> batch;
    std::vector<Box> placed;
    for (size_t i = 0; i < items.size(); ++i) {
        batch.emplace_back(items[i].at, items[i].text);
        if (i + 1 == items.size() || !(items[i + 1].style == items[i].style)) {
            placeTexts(c, batch, items[i].style, leaderStroke(items[i].style), placed);
            batch.clear();
        }
    }
}

size_t drawLabels(Canvas &c, const AreaGraph &graph, const Style &s) {
    // Largest areas first: they get their own point, small ones move aside. Where numbers crowd (a column-wide
    // figure of a large map) a number with no free place nearby is set at 6 pt, the smallest print size, and
    // failing that left out: numbers never overlap (render_unit_tests). Every area keeps its id in the SVG
    // (area-N), GeoJSON and areagraph.json.
    std::vector<size_t> order(graph.areas.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return graph.areas[a].cells > graph.areas[b].cells; });
    std::vector<std::pair<Point2, std::string>> items;
    for (size_t i : order) {
        const Area &a = graph.areas[i];
        if (isNumberedKind(a.kind)) {
            items.emplace_back(a.labelPoint, std::to_string(a.id));
        }
    }
    std::vector<Box> placed;
    Crowding crowding;
    crowding.shrinkTo = kSmallestLabelPt * 96.0 / 72.0;
    crowding.dropCrowded = true;
    return placeTexts(c, items, s.label, leaderStroke(s.label), placed, crowding);
}

size_t labelsOmitted(const View &v, const AreaGraph &graph, const Style &s) {
    RecordingCanvas c(v);
    return drawLabels(c, graph, s);
}

namespace {

struct LegendEntry {
    enum class Symbol { kLine, kCasedLine, kSwatch, kSwatches, kDots, kDisc, kSquare } symbol = Symbol::kLine;
    std::string text;
    Stroke stroke;
    Stroke casing;
    Fill fill;
    std::vector<Color> colors;
};

Polygon rectPolygon(const View &v, double x0, double y0, double x1, double y1) {
    Polygon p;
    p.outer = {v.fromFigure({x0, y0}), v.fromFigure({x1, y0}), v.fromFigure({x1, y1}), v.fromFigure({x0, y1})};
    return p;
}

bool isShown(const std::vector<std::string> &shown, const std::string &n) {
    return std::find(shown.begin(), shown.end(), n) != shown.end();
}

std::vector<LegendEntry> legendEntries(const PipelineResult &r, const PlanOverlay &plan,
                                       const std::vector<std::string> &shown, const Style &s) {
    auto on = [&](const std::string &n) { return isShown(shown, n) && layerHasContent(n, r, plan); };
    using Sym = LegendEntry::Symbol;
    std::vector<LegendEntry> entries;
    const AreaGraph &g = r.areaGraph;
    if (on("map")) {
        // One swatch per cell class the figure shows (cell_classes.hpp), in the colour it is drawn in.
        const bool outsideShown = s.mapOutside.visible() && r.cells.cells.size() == r.grid.cells.size();
        long count[4] = {0, 0, 0, 0};
        if (outsideShown) {
            for (size_t k = 0; k < 4; ++k) {
                count[k] = r.cells.count[k];
            }
        } else {
            for (Cell cell : r.grid.cells) {
                ++count[std::min<size_t>(2, static_cast<size_t>(cell))];
            }
        }
        const Stroke frame = s.legendFrame;
        const std::pair<CellClass, const char *> names[] = {{CellClass::kOccupied, "occupied"},
                                                            {CellClass::kUnknown, "unknown"},
                                                            {CellClass::kOutside, "outside the building"}};
        for (const auto &[k, label] : names) {
            if (count[static_cast<size_t>(k)] > 0) {
                entries.push_back({Sym::kSwatch, label, frame, {}, Fill{mapClassColor(s, k)}, {}});
            }
        }
    }
    if (on("voronoi")) {
        entries.push_back({Sym::kLine, "Voronoi diagram", s.voronoi, {}, {}, {}});
    }
    if (on("topology")) {
        entries.push_back({Sym::kLine, "Topology Graph", s.topoJunction, {}, {}, {}});
        entries.push_back({Sym::kLine, "dead-end edges", s.topoDeadEnd, {}, {}, {}});
    }
    if (on("boundary")) {
        entries.push_back({Sym::kLine, "mapped region", s.boundary, {}, {}, {}});
    }
    if (on("alpha-rooms")) {
        LegendEntry e{Sym::kSwatch,  "alpha-shape rooms (" + std::to_string(r.rooms.rooms.size()) + ")",
                      s.roomOutline, {},
                      s.roomFill,    {}};
        if (s.roomFill.visible()) {
            e.symbol = Sym::kSwatches;
            for (int i = 0; i < 3; ++i) {
                const Color p = paletteColor(s, i);
                e.colors.push_back(Color{p.r, p.g, p.b, std::max<uint8_t>(s.roomFill.color.a, 110)});
            }
        }
        entries.push_back(e);
    }
    if (on("areas-unmerged")) {
        entries.push_back({Sym::kSwatch,
                           "edge polygons",
                           s.unmergedOutline,
                           {},
                           Fill{withOpacity(paletteColor(s, 0), s.unmergedFillOpacity)},
                           {}});
    }
    if (on("areas")) {
        // Counted by kind; pockets, slivers and unknown areas are drawn but not numbered.
        size_t rooms = 0;
        size_t corridors = 0;
        for (const Area &a : g.areas) {
            rooms += a.kind == AreaKind::kRoom ? 1 : 0;
            corridors += a.kind == AreaKind::kCorridor ? 1 : 0;
        }
        const size_t other = g.areas.size() - rooms - corridors;
        std::string label = "areas (" + std::to_string(rooms) + " rooms, " + std::to_string(corridors) + " corridors";
        label += other > 0 ? ", " + std::to_string(other) + " unnumbered)" : ")";
        LegendEntry e{Sym::kSwatches, label, s.areaOutline, {}, {}, {}};
        for (int i = 0; i < 3; ++i) {
            e.colors.push_back(withOpacity(paletteColor(s, i), s.areaFillOpacity));
        }
        entries.push_back(e);
    }
    if (on("errors")) {
        const SegmentationErrors &er = plan.errors;
        entries.push_back({Sym::kSwatch,
                           "ground-truth rooms (" + std::to_string(er.rooms.size()) + ")",
                           s.gtOutline,
                           {},
                           Fill{},
                           {}});
        entries.push_back({Sym::kSwatch,
                           "merged rooms (" + std::to_string(er.mergedRooms) + ")",
                           Stroke{},
                           {},
                           Fill{s.errorMerged},
                           {}});
        entries.push_back({Sym::kSwatch,
                           "split rooms (" + std::to_string(er.splitRooms) + ")",
                           Stroke{},
                           {},
                           Fill{s.errorSplit},
                           {}});
        entries.push_back({Sym::kSwatch, "segment outside rooms", Stroke{}, {}, Fill{s.errorOutside}, {}});
    }
    if (on("passages")) {
        entries.push_back({Sym::kCasedLine,
                           "passages (" + std::to_string(doorCount(g)) + ")",
                           s.passage.line,
                           s.passage.casing,
                           {},
                           {}});
    }
    if (on("passage-graph")) {
        entries.push_back({Sym::kDots, "Passage Graph", s.passageGraphEdge, {}, Fill{s.passageGraphVertexColor}, {}});
    }
    if (on("paths")) {
        for (size_t i = 0; i < plan.paths.size(); ++i) {
            const std::string name =
                i < plan.names.size() && !plan.names[i].empty() ? plan.names[i] : "path " + std::to_string(i + 1);
            entries.push_back({Sym::kCasedLine, name, pathStroke(s, i), s.path.casing, {}, {}});
        }
        if (s.pathEndRadius > 0.0 && !plan.paths.empty()) {
            const Fill mark{s.label.color.visible() ? s.label.color : Color{0, 0, 0, 255}};
            entries.push_back({Sym::kDisc, "start", endOutline(s), {}, mark, {}});
            entries.push_back({Sym::kSquare, "goal", endOutline(s), {}, mark, {}});
        }
    }
    if (on("labels") && plan.labelsOmitted > 0) {
        // Crowded numbers left out: say how many (no symbol; every area keeps its id in the SVG and the exports).
        const size_t k = plan.labelsOmitted;
        entries.push_back({Sym::kLine,
                           std::to_string(k) + (k == 1 ? " area number" : " area numbers") + " omitted (crowded)",
                           Stroke{Color{0, 0, 0, 0}, 0.0, {}},
                           {},
                           {},
                           {}});
    }
    return entries;
}

/// Legend metrics [figure units].
struct LegendMetrics {
    double rowH, symW, pad;
};

LegendMetrics legendMetrics(const Style &s) {
    const double size = s.legendText.size;
    return {std::max(size * 1.45, 8.0), size * 2.4, size * 0.6};
}

/// Where the legend entries and the scalebar go. "below" places them in a strip under the map, so they never
/// hide map content; the figure frame grows by `stripHeight`.
struct Layout {
    double stripHeight = 0.0;
    std::vector<Point2> entryOrigin;             ///< top-left of each entry's row cell
    std::vector<std::vector<std::string>> lines; ///< each entry's text, one line per row (wrapped to fit)
    double legendWidth = 0.0;                    ///< inside corner boxes
    double legendHeight = 0.0;
    double scalebarX = 0.0; ///< strip: left end of the bar
    bool barOnTop = false;  ///< strip: the entries are in rows under the bar (they do not fit beside it)
};

double scalebarBlockWidth(const Style &s, double figureWidth) {
    return s.scalebarFraction * figureWidth + s.scalebarText.size * 2.0;
}

double scalebarBlockHeight(const Style &s) {
    const double tick = std::max(4.0, s.scalebarText.size * 0.5);
    return s.scalebarText.size * 1.3 + tick + s.scalebar.width;
}

/// `text` broken at spaces into lines no wider than `maxW` (a word wider than that keeps a line of its own).
std::vector<std::string> wrapText(const std::string &text, const TextStyle &style, double maxW) {
    std::vector<std::string> lines;
    if (measureText(text, style).width <= maxW) {
        lines.push_back(text);
        return lines;
    }
    std::string line;
    size_t pos = 0;
    while (pos <= text.size()) {
        const size_t sp = std::min(text.find(' ', pos), text.size());
        const std::string word = text.substr(pos, sp - pos);
        const std::string joined = line.empty() ? word : line + " " + word;
        if (!line.empty() && measureText(joined, style).width > maxW) {
            lines.push_back(line);
            line = word;
        } else {
            line = joined;
        }
        pos = sp + 1;
    }
    if (!line.empty() || lines.empty()) {
        lines.push_back(line);
    }
    return lines;
}

double widestLine(const std::vector<std::string> &lines, const TextStyle &style) {
    double w = 0.0;
    for (const std::string &l : lines) {
        w = std::max(w, measureText(l, style).width);
    }
    return w;
}

Layout layout(const std::vector<LegendEntry> &entries, bool legendShown, bool scalebarShown, const Style &s,
              double figureWidth) {
    Layout L;
    const LegendMetrics m = legendMetrics(s);
    const bool legendBelow = legendShown && !entries.empty() && s.legendPosition == "below";
    const bool barBelow = scalebarShown && s.scalebarPosition == "below";
    double x0 = m.pad;
    if (barBelow) {
        L.scalebarX = m.pad * 1.5;
        x0 = L.scalebarX + scalebarBlockWidth(s, figureWidth);
    }
    if (legendBelow) {
        double y = m.pad;
        std::vector<double> widths;
        for (const LegendEntry &e : entries) {
            widths.push_back(m.symW + m.pad + measureText(e.text, s.legendText).width + m.pad * 2.5);
        }
        if (barBelow && x0 + *std::max_element(widths.begin(), widths.end()) > figureWidth) {
            // An entry does not fit beside the scale bar: the entries go in rows under it, full width.
            x0 = m.pad;
            y = scalebarBlockHeight(s) + 2.0 * m.pad;
            L.barOnTop = true;
        }
        // An entry wider than the figure (a fixed --width) wraps onto more rows instead of being cut.
        const double frame = m.symW + m.pad + m.pad * 2.5;
        double x = x0;
        double rowHeight = m.rowH;
        for (size_t i = 0; i < entries.size(); ++i) {
            std::vector<std::string> lines = {entries[i].text};
            double w = widths[i];
            if (x0 + w > figureWidth) {
                lines = wrapText(entries[i].text, s.legendText, std::max(1.0, figureWidth - x0 - frame));
                w = frame + widestLine(lines, s.legendText);
            }
            const double h = m.rowH * static_cast<double>(lines.size());
            if (x > x0 && x + w > figureWidth) {
                x = x0;
                y += rowHeight;
                rowHeight = m.rowH;
            }
            L.entryOrigin.push_back({x, y});
            L.lines.push_back(std::move(lines));
            rowHeight = std::max(rowHeight, h);
            x += w;
        }
        L.stripHeight = y + rowHeight + m.pad;
    } else if (legendShown && !entries.empty()) {
        // A corner box: entries wrap to the figure's width less the margins (a narrow fixed --width).
        const double maxText = std::max(1.0, figureWidth - 2.0 * std::max(6.0, m.pad) - m.pad * 3 - m.symW);
        double textW = 0.0;
        double y = m.pad;
        for (const LegendEntry &e : entries) {
            std::vector<std::string> lines = wrapText(e.text, s.legendText, maxText);
            textW = std::max(textW, widestLine(lines, s.legendText));
            L.entryOrigin.push_back({m.pad, y});
            y += m.rowH * static_cast<double>(lines.size());
            L.lines.push_back(std::move(lines));
        }
        L.legendWidth = m.pad * 3 + m.symW + textW;
        L.legendHeight = y + m.pad;
    }
    if (barBelow) {
        L.stripHeight = std::max(L.stripHeight, scalebarBlockHeight(s) + 2.0 * m.pad);
    }
    return L;
}

Point2 cornerOrigin(const std::string &pos, double w, double h, const View &v, double mapBottom, double margin) {
    const bool right = pos.find("right") != std::string::npos;
    const bool bottom = pos.find("bottom") != std::string::npos;
    return {right ? v.width - margin - w : margin, bottom ? mapBottom - margin - h : margin};
}

void drawLegendEntry(Canvas &c, const LegendEntry &e, const std::vector<std::string> &lines, Point2 o, const Style &s) {
    using Sym = LegendEntry::Symbol;
    const View &v = c.view();
    const LegendMetrics m = legendMetrics(s);
    const double cy = o.y + m.rowH * 0.5;
    const double x0 = o.x;
    const double x1 = x0 + m.symW;
    const double hh = m.rowH * 0.32;
    // Legend symbols are capped so a thick slide line still fits its row.
    auto capped = [&](Stroke st) {
        st.width = std::min(st.width, m.rowH * 0.5);
        return st;
    };
    switch (e.symbol) {
    case Sym::kLine:
        c.polyline({v.fromFigure({x0, cy}), v.fromFigure({x1, cy})}, capped(e.stroke));
        break;
    case Sym::kCasedLine: {
        Stroke casing = e.casing;
        casing.width = std::min(casing.width, m.rowH * 0.75);
        c.polyline({v.fromFigure({x0, cy}), v.fromFigure({x1, cy})}, casing);
        c.polyline({v.fromFigure({x0, cy}), v.fromFigure({x1, cy})}, capped(e.stroke));
        break;
    }
    case Sym::kSwatch:
        c.polygon(rectPolygon(v, x0, cy - hh, x1, cy + hh), e.fill, capped(e.stroke));
        break;
    case Sym::kSwatches: {
        const double sw = m.symW / static_cast<double>(e.colors.size());
        for (size_t k = 0; k < e.colors.size(); ++k) {
            c.polygon(rectPolygon(v, x0 + sw * static_cast<double>(k), cy - hh, x0 + sw * static_cast<double>(k + 1),
                                  cy + hh),
                      Fill{e.colors[k]}, capped(e.stroke));
        }
        break;
    }
    case Sym::kDisc:
        c.circle(v.fromFigure({(x0 + x1) / 2, cy}), std::min(hh * 1.3, s.pathEndRadius), e.fill, e.stroke);
        break;
    case Sym::kSquare:
        c.polygon(squareAt(v, v.fromFigure({(x0 + x1) / 2, cy}), std::min(hh * 1.2, s.pathEndRadius * 0.9)), e.fill,
                  e.stroke);
        break;
    case Sym::kDots:
        c.polyline({v.fromFigure({x0 + 3, cy}), v.fromFigure({x1 - 3, cy})}, capped(e.stroke));
        c.circle(v.fromFigure({x0 + 3, cy}), std::min(hh, s.passageGraphVertexRadius), e.fill, Stroke{});
        c.circle(v.fromFigure({x1 - 3, cy}), std::min(hh, s.passageGraphVertexRadius), e.fill, Stroke{});
        break;
    }
    TextStyle left = s.legendText;
    left.anchor = Anchor::kLeft;
    for (size_t k = 0; k < lines.size(); ++k) {
        c.text(v.fromFigure({x1 + m.pad, cy + m.rowH * static_cast<double>(k)}), lines[k], left);
    }
}

} // namespace

double legendMinWidth(const PipelineResult &r, const PlanOverlay &plan, const std::vector<std::string> &shown,
                      const Style &s) {
    const LegendMetrics m = legendMetrics(s);
    double w = 0.0;
    if (isShown(shown, "legend")) {
        for (const LegendEntry &e : legendEntries(r, plan, shown, s)) {
            w = std::max(w, m.pad + m.symW + m.pad + measureText(e.text, s.legendText).width + m.pad * 2.5);
        }
    }
    if (isShown(shown, "scalebar") && layerHasContent("scalebar", r, plan)) {
        // Room for a bar and its "50 cm" label.
        w = std::max(w, m.pad * 3.0 + measureText("500 cm", s.scalebarText).width * 1.5);
    }
    return w;
}

double legendRowWidth(const PipelineResult &r, const PlanOverlay &plan, const std::string &layer, const Style &s) {
    const LegendMetrics m = legendMetrics(s);
    double w = m.pad;
    for (const LegendEntry &e : legendEntries(r, plan, {layer}, s)) {
        w += m.symW + m.pad + measureText(e.text, s.legendText).width + m.pad * 2.5;
    }
    return w;
}

double belowStripHeight(const PipelineResult &r, const PlanOverlay &plan, const std::vector<std::string> &shown,
                        const Style &s, double figureWidth) {
    return layout(legendEntries(r, plan, shown, s), isShown(shown, "legend"), isShown(shown, "scalebar"), s,
                  figureWidth)
        .stripHeight;
}

void drawLegend(Canvas &c, const PipelineResult &r, const PlanOverlay &plan, const std::vector<std::string> &shown,
                const Style &s) {
    const std::vector<LegendEntry> entries = legendEntries(r, plan, shown, s);
    if (entries.empty()) {
        return;
    }
    const View &v = c.view();
    const Layout L = layout(entries, true, isShown(shown, "scalebar"), s, v.width);
    const double mapBottom = v.height - L.stripHeight;
    Point2 o{0.0, mapBottom};
    if (s.legendPosition != "below") {
        const LegendMetrics m = legendMetrics(s);
        o = cornerOrigin(s.legendPosition, L.legendWidth, L.legendHeight, v, mapBottom, std::max(6.0, m.pad));
        c.polygon(rectPolygon(v, o.x, o.y, o.x + L.legendWidth, o.y + L.legendHeight), s.legendBox, s.legendFrame);
    }
    for (size_t i = 0; i < entries.size(); ++i) {
        drawLegendEntry(c, entries[i], L.lines[i], {o.x + L.entryOrigin[i].x, o.y + L.entryOrigin[i].y}, s);
    }
}

void drawScalebar(Canvas &c, const MapMeta &meta, const PipelineResult &r, const PlanOverlay &plan,
                  const std::vector<std::string> &shown, const Style &s) {
    const View &v = c.view();
    if (meta.resolutionM <= 0.0 || v.width <= 0) {
        return;
    }
    const double unitsPerM = v.scale / meta.resolutionM;
    const double targetM = s.scalebarFraction * v.width / unitsPerM;
    if (!(targetM > 0.0) || !std::isfinite(targetM)) {
        return;
    }
    // Largest 1-2-5 step not longer than the target.
    const double decade = std::pow(10.0, std::floor(std::log10(targetM)));
    double lengthM = decade;
    for (double k : {2.0, 5.0, 10.0}) {
        if (k * decade <= targetM) {
            lengthM = k * decade;
        }
    }
    const double len = lengthM * unitsPerM;
    const TextStyle &ts = s.scalebarText;
    char buf[32];
    if (lengthM >= 1.0) {
        std::snprintf(buf, sizeof buf, "%g m", lengthM);
    } else {
        std::snprintf(buf, sizeof buf, "%g cm", lengthM * 100.0);
    }
    const double tick = std::max(4.0, ts.size * 0.5);
    const double h = scalebarBlockHeight(s);
    Point2 o;
    if (s.scalebarPosition == "below") {
        const Layout L = layout(legendEntries(r, plan, shown, s), isShown(shown, "legend"), true, s, v.width);
        const double mapBottom = v.height - L.stripHeight;
        o = {L.scalebarX, L.barOnTop ? mapBottom + legendMetrics(s).pad : mapBottom + (L.stripHeight - h) / 2.0};
    } else {
        const TextExtent te = measureText(buf, ts);
        const double margin = std::max(8.0, ts.size);
        const double mapBottom = v.height - belowStripHeight(r, plan, shown, s, v.width);
        o = cornerOrigin(s.scalebarPosition, std::max(len, te.width), h, v, mapBottom, margin);
    }
    const double y = o.y + h - s.scalebar.width / 2;
    const double x0 = o.x;
    const double x1 = o.x + len;
    std::vector<std::vector<Point2>> parts = {
        {v.fromFigure({x0, y - tick}), v.fromFigure({x0, y}), v.fromFigure({x1, y}), v.fromFigure({x1, y - tick})},
        {v.fromFigure({(x0 + x1) / 2, y}), v.fromFigure({(x0 + x1) / 2, y - tick * 0.6})}};
    // A casing keeps the bar readable on dark walls and grey unknown space alike.
    Stroke casing;
    casing.color = ts.halo;
    casing.width = s.scalebar.width + 2.5;
    for (const auto &p : parts) {
        c.polyline(p, casing);
    }
    for (const auto &p : parts) {
        c.polyline(p, s.scalebar);
    }
    TextStyle t = ts;
    t.anchor = Anchor::kBottomLeft;
    c.text(v.fromFigure({x0, y - tick - 1.0}), buf, t);
}

bool layerHasContent(const std::string &name, const PipelineResult &r, const PlanOverlay &plan) {
    const AreaGraph &g = r.areaGraph;
    if (name == "map") {
        return !r.grid.cells.empty();
    }
    if (name == "voronoi") {
        return !r.voronoi.rawEdges.empty();
    }
    if (name == "topology") {
        return !r.voronoi.graph.edges.empty() || !r.voronoi.graph.vertices.empty();
    }
    if (name == "boundary") {
        return !r.voronoi.boundary.empty();
    }
    if (name == "alpha-rooms") {
        return !r.rooms.rooms.empty();
    }
    if (name == "areas-unmerged") {
        return !g.unmerged.empty();
    }
    if (name == "areas" || name == "labels") {
        return !g.areas.empty();
    }
    if (name == "ids") {
        return !g.passages.empty() || !r.rooms.rooms.empty() || !r.voronoi.graph.vertices.empty() ||
               !plan.passageVertices.empty();
    }
    if (name == "passages") {
        return doorCount(g) > 0;
    }
    if (name == "errors") {
        return !plan.errors.empty();
    }
    if (name == "passage-graph") {
        return !plan.passageVertices.empty() || !plan.passageEdges.empty();
    }
    if (name == "paths") {
        return !plan.paths.empty();
    }
    if (name == "scalebar") {
        return r.grid.meta.resolutionM > 0.0;
    }
    if (name == "legend") {
        for (const char *n : {"map", "voronoi", "topology", "boundary", "alpha-rooms", "areas-unmerged", "areas",
                              "errors", "passages", "passage-graph", "paths"}) {
            if (layerHasContent(n, r, plan)) {
                return true;
            }
        }
        return false;
    }
    return false;
}

void drawLayer(Canvas &c, const std::string &name, const PipelineResult &r, const PlanOverlay &plan,
               const std::vector<std::string> &shown, const Style &s) {
    if (!isLayerName(name)) {
        throw UsageError("render: unknown layer '" + name + "'");
    }
    c.beginLayer(name);
    const AreaGraph &g = r.areaGraph;
    if (name == "map") {
        drawMap(c, r.grid, r.cells, s);
    } else if (name == "voronoi") {
        drawVoronoi(c, r.voronoi, s);
    } else if (name == "topology") {
        drawTopology(c, r.voronoi.graph, s);
    } else if (name == "boundary") {
        drawBoundary(c, r.voronoi.boundary, s);
    } else if (name == "alpha-rooms") {
        drawAlphaRooms(c, r.rooms, g, s, r.areaNeighbours);
    } else if (name == "areas-unmerged") {
        drawAreasUnmerged(c, g, r.voronoi.graph, s, r.areaNeighbours);
    } else if (name == "areas") {
        drawAreas(c, g, s, r.areaNeighbours);
    } else if (name == "errors") {
        drawErrors(c, plan.errors, s);
    } else if (name == "passages") {
        drawPassages(c, g, s);
    } else if (name == "passage-graph") {
        drawPassageGraph(c, plan, s);
    } else if (name == "paths") {
        drawPaths(c, plan, s);
    } else if (name == "labels") {
        drawLabels(c, g, s);
    } else if (name == "ids") {
        drawIds(c, r, plan, shown, s);
    } else if (name == "legend") {
        drawLegend(c, r, plan, shown, s);
    } else if (name == "scalebar") {
        drawScalebar(c, r.grid.meta, r, plan, shown, s);
    }
    c.endLayer();
}

} // namespace ag::render
