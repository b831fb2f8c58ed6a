// Contact passages: the pieces of border between two areas that no door line covers (addContactPassages in
// area_graph.hpp). They are
// passages of the Area Graph, so areagraph.json, the exports and the Passage Graph share their ids.
#include "ag/area_graph.hpp"

#include <algorithm>
#include <cmath>

namespace ag {

namespace {

Point2 centreOf(int32_t idx, int w) {
    return {idx % w + 0.5, idx / w + 0.5};
}

/// Distance from q to the segment a-b [px].
double segmentDistance(Point2 q, Point2 a, Point2 b) {
    const double dx = b.x - a.x;
    const double dy = b.y - a.y;
    const double l2 = dx * dx + dy * dy;
    const double t = l2 > 0.0 ? std::clamp(((q.x - a.x) * dx + (q.y - a.y) * dy) / l2, 0.0, 1.0) : 0.0;
    return dist(q, {a.x + t * dx, a.y + t * dy});
}

} // namespace

namespace {

std::vector<Passage> findContactPassages(const std::vector<int32_t> &labels, int w, int h, int32_t areaCount,
                                         const std::vector<Passage> &doors, const AreaParams &p, double resolutionM) {
    const size_t n = labels.size();
    std::vector<Passage> out;
    if (w <= 0 || h <= 0 || n != static_cast<size_t>(w) * static_cast<size_t>(h) || areaCount <= 1) {
        return out;
    }
    // pair code per border cell: a * areaCount + b with a < b; -1 = none (a cell on two borders keeps the first)
    std::vector<int64_t> code(n, -1);
    std::vector<int32_t> borderCells;
    const int64_t ac = areaCount;
    auto mark = [&](int32_t i, int32_t j) {
        const int32_t a = labels[i];
        const int32_t b = labels[j];
        if (a < 0 || b < 0 || a == b) {
            return;
        }
        const int64_t c = static_cast<int64_t>(std::min(a, b)) * ac + std::max(a, b);
        for (const int32_t k : {i, j}) {
            if (code[k] < 0) {
                code[k] = c;
                borderCells.push_back(k);
            }
        }
    };
    for (int r = 0; r < h; ++r) {
        for (int c = 0; c < w; ++c) {
            const int32_t i = r * w + c;
            if (labels[i] < 0) {
                continue;
            }
            if (c + 1 < w) {
                mark(i, i + 1);
            }
            if (r + 1 < h) {
                mark(i, i + w);
            }
        }
    }
    std::vector<uint8_t> done(n, 0);
    for (const int32_t k : borderCells) {
        const auto a = static_cast<int32_t>(code[k] / ac);
        const auto b = static_cast<int32_t>(code[k] % ac);
        const Point2 q = centreOf(k, w);
        for (const Passage &d : doors) {
            if (((d.areaA == a && d.areaB == b) || (d.areaA == b && d.areaB == a)) &&
                segmentDistance(q, d.line.a, d.line.b) <= p.contactCoveredPx &&
                (p.contactNodePx <= 0.0 || dist(q, d.center) <= p.contactNodePx)) {
                done[k] = 1; // covered: never a seed nor part of a stretch
                break;
            }
        }
    }
    std::vector<int32_t> cluster;
    std::vector<int32_t> stack;
    for (const int32_t seed : borderCells) {
        if (done[seed] != 0) {
            continue;
        }
        const int64_t pc = code[seed];
        cluster.clear();
        stack.assign(1, seed);
        done[seed] = 1;
        while (!stack.empty()) {
            const int32_t v = stack.back();
            stack.pop_back();
            cluster.push_back(v);
            const int r = v / w;
            const int c = v - r * w;
            for (int dr = -1; dr <= 1; ++dr) {
                for (int dc = -1; dc <= 1; ++dc) {
                    if (c + dc < 0 || c + dc >= w || r + dr < 0 || r + dr >= h) {
                        continue;
                    }
                    const int32_t u = v + dr * w + dc;
                    if (done[u] == 0 && code[u] == pc) {
                        done[u] = 1;
                        stack.push_back(u);
                    }
                }
            }
        }
        if (cluster.size() < 2) {
            continue;
        }
        const auto a = static_cast<int32_t>(pc / ac);
        const auto b = static_cast<int32_t>(pc % ac);
        // Along the stretch's longer axis of its box, in pieces of at most contactSpanPx.
        int x0 = w;
        int x1 = -1;
        int y0 = h;
        int y1 = -1;
        for (const int32_t v : cluster) {
            x0 = std::min(x0, v % w);
            x1 = std::max(x1, v % w);
            y0 = std::min(y0, v / w);
            y1 = std::max(y1, v / w);
        }
        const bool alongX = x1 - x0 >= y1 - y0;
        auto key = [&](int32_t v) { return alongX ? v % w : v / w; };
        std::stable_sort(cluster.begin(), cluster.end(), [&](int32_t u, int32_t v) { return key(u) < key(v); });
        const int span = (alongX ? x1 - x0 : y1 - y0) + 1;
        const int pieces = std::max(1, static_cast<int>(std::ceil(span / p.contactSpanPx)));
        const int lo = alongX ? x0 : y0;
        size_t i = 0;
        for (int piece = 0; piece < pieces; ++piece) {
            const int hi = lo + static_cast<int>(std::ceil(static_cast<double>(span) * (piece + 1) / pieces));
            const size_t begin = i;
            while (i < cluster.size() && key(cluster[i]) < hi) {
                ++i;
            }
            if (i - begin < 2) {
                continue;
            }
            Point2 mean{0.0, 0.0};
            for (size_t j = begin; j < i; ++j) {
                const Point2 q = centreOf(cluster[j], w);
                mean.x += q.x;
                mean.y += q.y;
            }
            mean.x /= static_cast<double>(i - begin);
            mean.y /= static_cast<double>(i - begin);
            int32_t best = cluster[begin];
            // The border edges of the piece (between a cell of it and a 4-neighbour of the other area): the line
            // joins the edge end points farthest apart along x or y, whichever spreads more.
            const int32_t other[2] = {a, b};
            Point2 ext[4]; // min x, max x, min y, max y
            bool haveEdge = false;
            auto addCorner = [&](Point2 q) {
                if (!haveEdge) {
                    ext[0] = ext[1] = ext[2] = ext[3] = q;
                    haveEdge = true;
                    return;
                }
                ext[0] = q.x < ext[0].x ? q : ext[0];
                ext[1] = q.x > ext[1].x ? q : ext[1];
                ext[2] = q.y < ext[2].y ? q : ext[2];
                ext[3] = q.y > ext[3].y ? q : ext[3];
            };
            for (size_t j = begin; j < i; ++j) {
                const int32_t v = cluster[j];
                if (dist(centreOf(v, w), mean) < dist(centreOf(best, w), mean)) {
                    best = v;
                }
                const int r = v / w;
                const int c = v - r * w;
                const int32_t want = labels[v] == other[0] ? other[1] : other[0];
                constexpr int kDc[4] = {1, -1, 0, 0};
                constexpr int kDr[4] = {0, 0, 1, -1};
                for (int d = 0; d < 4; ++d) {
                    const int cc = c + kDc[d];
                    const int rr = r + kDr[d];
                    if (cc < 0 || cc >= w || rr < 0 || rr >= h || labels[static_cast<size_t>(rr) * w + cc] != want) {
                        continue;
                    }
                    if (kDc[d] != 0) { // a vertical edge
                        const double x = c + (kDc[d] > 0 ? 1.0 : 0.0);
                        addCorner({x, static_cast<double>(r)});
                        addCorner({x, r + 1.0});
                    } else {
                        const double y = r + (kDr[d] > 0 ? 1.0 : 0.0);
                        addCorner({static_cast<double>(c), y});
                        addCorner({c + 1.0, y});
                    }
                }
            }
            Passage ps;
            ps.kind = PassageKind::kContact;
            ps.areaA = a;
            ps.areaB = b;
            ps.center = centreOf(best, w);
            const bool spreadX = ext[1].x - ext[0].x >= ext[3].y - ext[2].y;
            ps.line = !haveEdge ? Segment{ps.center, ps.center}
                      : spreadX ? Segment{ext[0], ext[1]}
                                : Segment{ext[2], ext[3]};
            ps.widthM = dist(ps.line.a, ps.line.b) * resolutionM;
            out.push_back(ps);
        }
    }
    return out;
}

} // namespace

void addContactPassages(AreaGraph &g, const AreaParams &p) {
    std::vector<Passage> doors;
    for (const Passage &d : g.passages) {
        if (d.kind == PassageKind::kDoor) {
            doors.push_back(d);
        }
    }
    for (Passage &ps : findContactPassages(g.labels, g.meta.width, g.meta.height, static_cast<int32_t>(g.areas.size()),
                                           doors, p, g.meta.resolutionM)) {
        ps.id = static_cast<int32_t>(g.passages.size());
        for (auto [x, y] : {std::pair{ps.areaA, ps.areaB}, std::pair{ps.areaB, ps.areaA}}) {
            Area &a = g.areas[static_cast<size_t>(x)];
            a.passages.push_back(ps.id);
            if (const auto it = std::lower_bound(a.neighbours.begin(), a.neighbours.end(), y);
                it == a.neighbours.end() || *it != y) {
                a.neighbours.insert(it, y);
            }
        }
        g.passages.push_back(ps);
    }
}

} // namespace ag
