// Step 2: Voronoi diagram of obstacle pixels and its pruning to the Topology Graph (Hou et al. 2019, Sec. III-A).
#include "ag/voronoi.hpp"

#include "cgal_types.hpp"
#include "mesh_util.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>
#include <unordered_map>

namespace ag {

namespace mesh {

double edgeClearance(const DelaunayMesh &m, int32_t fi, int i) {
    const auto &f = m.faces[fi];
    const Point2 p = m.sites[f.v[(i + 1) % 3]];
    const Point2 q = m.sites[f.v[(i + 2) % 3]];
    const double half = 0.5 * dist(p, q);
    // The edge is Gabriel when both opposite vertices see it under an acute angle.
    auto acute = [&](Point2 o) { return (p.x - o.x) * (q.x - o.x) + (p.y - o.y) * (q.y - o.y) > 0.0; };
    bool gabriel = acute(m.sites[f.v[i]]);
    double rMin = f.radiusPx;
    const int32_t gi = f.nb[i];
    if (gi >= 0) {
        const auto &g = m.faces[gi];
        const int j = slotOf(g, fi);
        gabriel = gabriel && j >= 0 && acute(m.sites[g.v[j]]);
        rMin = std::min(rMin, g.radiusPx);
    }
    return gabriel ? half : rMin;
}

double ringArea2(const Ring &r) {
    double a = 0.0;
    for (size_t k = 0; k < r.size(); ++k) {
        const Point2 &u = r[k];
        const Point2 &v = r[(k + 1) % r.size()];
        a += u.x * v.y - v.x * u.y;
    }
    return a;
}

std::vector<std::vector<Ring>> traceLabelRings(const DelaunayMesh &m, const std::vector<int32_t> &faceLabel,
                                               int32_t nLabels) {
    // Directed boundary edges per label: (label, from) -> to.
    std::vector<std::unordered_multimap<int32_t, int32_t>> next(static_cast<size_t>(std::max(nLabels, 0)));
    for (int32_t fi = 0; fi < static_cast<int32_t>(m.faces.size()); ++fi) {
        const int32_t l = faceLabel[fi];
        if (l < 0 || l >= nLabels) {
            continue;
        }
        const auto &f = m.faces[fi];
        for (int i = 0; i < 3; ++i) {
            if (f.nb[i] < 0 || faceLabel[f.nb[i]] != l) {
                next[l].emplace(f.v[(i + 1) % 3], f.v[(i + 2) % 3]);
            }
        }
    }
    std::vector<std::vector<Ring>> out(next.size());
    for (size_t l = 0; l < next.size(); ++l) {
        auto &nx = next[l];
        auto &rings = out[l];
        while (!nx.empty()) {
            auto it = nx.begin();
            const int32_t start = it->first;
            int32_t cur = it->second;
            nx.erase(it);
            Ring ring{m.sites[start]};
            while (cur != start) {
                ring.push_back(m.sites[cur]);
                auto n = nx.find(cur);
                if (n == nx.end()) {
                    break; // open chain: cannot happen for a consistent face set; dropped below
                }
                const int32_t to = n->second;
                nx.erase(n);
                cur = to;
            }
            if (cur == start && ring.size() >= 3) {
                rings.push_back(std::move(ring));
            }
        }
        // Deterministic order: largest first, then by first point.
        std::sort(rings.begin(), rings.end(), [](const Ring &a, const Ring &b) {
            const double aa = std::abs(ringArea2(a));
            const double bb = std::abs(ringArea2(b));
            if (aa != bb) {
                return aa > bb;
            }
            return a.front().x != b.front().x ? a.front().x < b.front().x : a.front().y < b.front().y;
        });
    }
    return out;
}

std::vector<Ring> traceRings(const DelaunayMesh &m, const std::function<bool(int32_t)> &inside) {
    std::vector<int32_t> label(m.faces.size(), -1);
    for (int32_t fi = 0; fi < static_cast<int32_t>(m.faces.size()); ++fi) {
        label[fi] = inside(fi) ? 0 : -1;
    }
    return std::move(traceLabelRings(m, label, 1)[0]);
}

} // namespace mesh

namespace {

bool isFree(const OccupancyGrid &g, int c, int r) {
    return g.isFree(c, r);
}

/// Sites: obstacle cells touching free space (interior obstacle cells cannot be nearest to any free point),
/// plus virtual sites just outside the image next to free border cells, so the map edge acts as a wall.
std::vector<std::pair<cgal::CPoint, int32_t>> collectSites(const OccupancyGrid &g) {
    const int w = g.meta.width;
    const int h = g.meta.height;
    std::vector<std::pair<cgal::CPoint, int32_t>> pts;
    auto add = [&](double x, double y) { pts.emplace_back(cgal::CPoint(x, y), static_cast<int32_t>(pts.size())); };
    for (int r = 0; r < h; ++r) {
        for (int c = 0; c < w; ++c) {
            if (isFree(g, c, r)) {
                if (c == 0) {
                    add(-0.5, r + 0.5);
                }
                if (c == w - 1) {
                    add(w + 0.5, r + 0.5);
                }
                if (r == 0) {
                    add(c + 0.5, -0.5);
                }
                if (r == h - 1) {
                    add(c + 0.5, h + 0.5);
                }
                continue;
            }
            bool touches = false;
            for (int dr = -1; dr <= 1 && !touches; ++dr) {
                for (int dc = -1; dc <= 1; ++dc) {
                    if ((dr != 0 || dc != 0) && isFree(g, c + dc, r + dr)) {
                        touches = true;
                        break;
                    }
                }
            }
            if (touches) {
                add(c + 0.5, r + 0.5);
            }
        }
    }
    return pts;
}

DelaunayMesh buildMesh(const OccupancyGrid &g) {
    DelaunayMesh m;
    auto pts = collectSites(g);
    m.sites.resize(pts.size());
    for (const auto &[p, id] : pts) {
        m.sites[id] = {p.x(), p.y()};
    }
    if (pts.size() < 3) {
        return m;
    }
    cgal::Delaunay dt;
    dt.insert(pts.begin(), pts.end());
    if (dt.dimension() < 2) {
        return m;
    }
    // The alpha filtration is read off the triangulation itself: a face enters the alpha complex at its squared
    // circumradius (as in CGAL::Alpha_shape_2's GENERAL mode, computed with the same kernel functor), an edge at
    // mesh::edgeClearance squared. CGAL::Alpha_shape_2 would also sort every simplex into interval maps that no
    // stage reads (about a third of this stage's time on a 1 MP SLAM map).
    const auto squaredRadius = cgal::K().compute_squared_radius_2_object();
    int32_t nf = 0;
    for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
        f->info() = nf++;
    }
    m.faces.resize(static_cast<size_t>(nf));
    for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
        DelaunayMesh::Face &out = m.faces[static_cast<size_t>(f->info())];
        for (int i = 0; i < 3; ++i) {
            out.v[i] = f->vertex(i)->info();
            out.nb[i] = dt.is_infinite(f->neighbor(i)) ? -1 : f->neighbor(i)->info();
        }
        const cgal::CPoint c = dt.circumcenter(f);
        out.circumcenter = {c.x(), c.y()};
        out.alpha = CGAL::to_double(squaredRadius(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point()));
        out.radiusPx = std::sqrt(out.alpha);
        const int cc = static_cast<int>(std::floor(c.x()));
        const int cr = static_cast<int>(std::floor(c.y()));
        out.inFree = isFree(g, cc, cr);
    }
    for (int32_t fi = 0; fi < nf; ++fi) {
        for (int i = 0; i < 3; ++i) {
            const double e = mesh::edgeClearance(m, fi, i);
            m.faces[fi].edgeAlphaMin[i] = (std::abs(e - 0.5 * mesh::edgeLength(m, fi, i)) < 1e-9) ? e * e : -1.0;
        }
    }
    return m;
}

/// Faces outside the mapped region: exterior faces of the alpha complex at the boundary radius that are
/// connected to the infinite face through exterior edges.
std::vector<char> outsideFaces(const DelaunayMesh &m, double radiusPx) {
    std::vector<char> out(m.faces.size(), 0);
    std::vector<int32_t> stack;
    for (int32_t fi = 0; fi < static_cast<int32_t>(m.faces.size()); ++fi) {
        const auto &f = m.faces[fi];
        if (f.radiusPx <= radiusPx) {
            continue;
        }
        for (int i = 0; i < 3; ++i) {
            if (f.nb[i] < 0 && mesh::edgeClearance(m, fi, i) > radiusPx) {
                out[fi] = 1;
                stack.push_back(fi);
                break;
            }
        }
    }
    while (!stack.empty()) {
        const int32_t fi = stack.back();
        stack.pop_back();
        const auto &f = m.faces[fi];
        for (int i = 0; i < 3; ++i) {
            const int32_t g = f.nb[i];
            if (g >= 0 && !out[g] && m.faces[g].radiusPx > radiusPx && mesh::edgeClearance(m, fi, i) > radiusPx) {
                out[g] = 1;
                stack.push_back(g);
            }
        }
    }
    return out;
}

// ---- Topology Graph as a mutable chain graph --------------------------------------------------------------

struct ChainEdge {
    int32_t a = -1;
    int32_t b = -1;
    std::vector<int32_t> faces; // Voronoi vertices (mesh faces) from a to b, inclusive
    bool alive = true;
};

struct ChainNode {
    Point2 p;
    double clearance = 0.0;
    std::vector<int32_t> edges;
    bool alive = true;
};

struct ChainGraph {
    std::vector<ChainNode> nodes;
    std::vector<ChainEdge> edges;

    [[nodiscard]] int degree(int32_t n) const {
        int d = 0;
        for (int32_t e : nodes[n].edges) {
            if (edges[e].alive) {
                d += (edges[e].a == edges[e].b) ? 2 : 1;
            }
        }
        return d;
    }
    void compactAdjacency(int32_t n) {
        auto &adj = nodes[n].edges;
        adj.erase(std::remove_if(adj.begin(), adj.end(), [&](int32_t e) { return !edges[e].alive; }), adj.end());
    }
};

double chainLength(const DelaunayMesh &m, const ChainEdge &e) {
    double len = 0.0;
    for (size_t k = 1; k < e.faces.size(); ++k) {
        len += dist(m.faces[e.faces[k - 1]].circumcenter, m.faces[e.faces[k]].circumcenter);
    }
    return len;
}

/// Joins the two edges at every live degree-2 node into one edge.
void joinDegreeTwo(ChainGraph &g) {
    for (int32_t n = 0; n < static_cast<int32_t>(g.nodes.size()); ++n) {
        if (!g.nodes[n].alive) {
            continue;
        }
        g.compactAdjacency(n);
        auto &adj = g.nodes[n].edges;
        if (adj.size() != 2 || adj[0] == adj[1]) {
            continue;
        }
        ChainEdge &e1 = g.edges[adj[0]];
        ChainEdge &e2 = g.edges[adj[1]];
        if (e1.a == e1.b || e2.a == e2.b) {
            continue;
        }
        // Orient e1 to end at n and e2 to start at n.
        if (e1.b != n) {
            std::reverse(e1.faces.begin(), e1.faces.end());
            std::swap(e1.a, e1.b);
        }
        if (e2.a != n) {
            std::reverse(e2.faces.begin(), e2.faces.end());
            std::swap(e2.a, e2.b);
        }
        e1.faces.insert(e1.faces.end(), e2.faces.begin() + 1, e2.faces.end());
        const int32_t other = e2.b;
        const int32_t e1id = adj[0];
        const int32_t e2id = adj[1];
        e1.b = other;
        e2.alive = false;
        auto &oadj = g.nodes[other].edges;
        for (int32_t &x : oadj) {
            if (x == e2id) {
                x = e1id;
            }
        }
        g.nodes[n].alive = false;
        adj.clear();
    }
}

} // namespace

DelaunayMesh buildDelaunay(const OccupancyGrid &grid, double boundaryRadiusPx, std::vector<Ring> *boundary) {
    DelaunayMesh m = buildMesh(grid);
    const auto outside = outsideFaces(m, boundaryRadiusPx);
    if (boundary != nullptr) {
        *boundary = mesh::traceRings(m, [&](int32_t f) { return !outside[f]; });
    }
    for (size_t fi = 0; fi < m.faces.size(); ++fi) {
        m.faces[fi].inFree = m.faces[fi].inFree && !outside[fi];
    }
    return m;
}

VoronoiResult buildTopology(const CleanGrid &clean, const VoronoiParams &p) {
    VoronoiResult res;
    const OccupancyGrid &grid = clean.grid;
    res.graph.meta = grid.meta;
    const double pxPerM = 1.0 / grid.meta.resolutionM;
    res.mesh = buildDelaunay(grid, p.boundaryAlphaM * pxPerM, &res.boundary);
    DelaunayMesh &m = res.mesh;
    res.stats.sites = static_cast<long>(m.sites.size());
    const auto nf = static_cast<int32_t>(m.faces.size());
    res.faceEdge.assign(m.faces.size(), -1);
    res.stats.rawVertices = nf;
    if (nf == 0) {
        return res;
    }

    // Voronoi edges; keep those with enough clearance between kept vertices.
    const double clearPx = p.clearanceM * pxPerM;
    std::vector<std::array<int32_t, 3>> keptNb(m.faces.size(), {-1, -1, -1});
    for (int32_t fi = 0; fi < nf; ++fi) {
        const auto &f = m.faces[fi];
        for (int i = 0; i < 3; ++i) {
            const int32_t gi = f.nb[i];
            if (gi < 0) {
                continue;
            }
            if (gi > fi) {
                ++res.stats.rawEdges;
            }
            if (!f.inFree || !m.faces[gi].inFree) {
                continue;
            }
            if (gi > fi) {
                res.rawEdges.push_back({f.circumcenter, m.faces[gi].circumcenter});
            }
            if (mesh::edgeClearance(m, fi, i) >= clearPx) {
                keptNb[fi][i] = gi;
            }
        }
    }

    // Connected parts by total edge length; keep the largest and any part at least 5% of it (several
    // buildings in one map), drop small pockets (inside furniture, noise).
    std::vector<int32_t> comp(m.faces.size(), -1);
    std::vector<double> compLen;
    std::vector<int32_t> stack;
    for (int32_t fi = 0; fi < nf; ++fi) {
        const auto &kn = keptNb[fi];
        if (comp[fi] >= 0 || (kn[0] < 0 && kn[1] < 0 && kn[2] < 0)) {
            continue;
        }
        const auto id = static_cast<int32_t>(compLen.size());
        compLen.push_back(0.0);
        comp[fi] = id;
        stack.push_back(fi);
        while (!stack.empty()) {
            const int32_t x = stack.back();
            stack.pop_back();
            for (int32_t y : keptNb[x]) {
                if (y < 0) {
                    continue;
                }
                if (y > x) {
                    compLen[id] += dist(m.faces[x].circumcenter, m.faces[y].circumcenter);
                }
                if (comp[y] < 0) {
                    comp[y] = id;
                    stack.push_back(y);
                }
            }
        }
    }
    if (compLen.empty()) {
        return res;
    }
    const double maxLen = *std::max_element(compLen.begin(), compLen.end());
    const double minKeep = std::max(0.05 * maxLen, 2.0 * pxPerM);
    std::vector<char> keep(m.faces.size(), 0);
    for (int32_t fi = 0; fi < nf; ++fi) {
        keep[fi] = comp[fi] >= 0 && (compLen[comp[fi]] >= minKeep || compLen[comp[fi]] == maxLen);
    }
    std::vector<int> deg(m.faces.size(), 0);
    for (int32_t fi = 0; fi < nf; ++fi) {
        if (!keep[fi]) {
            keptNb[fi] = {-1, -1, -1};
            continue;
        }
        for (int32_t y : keptNb[fi]) {
            deg[fi] += y >= 0 ? 1 : 0;
        }
        ++res.stats.keptVertices;
        res.stats.keptEdges += deg[fi];
    }
    res.stats.keptEdges /= 2;

    // Chains between vertices of degree != 2 (join degree-2 vertices).
    ChainGraph cg;
    std::vector<int32_t> nodeOf(m.faces.size(), -1);
    auto makeNode = [&](int32_t fi) {
        nodeOf[fi] = static_cast<int32_t>(cg.nodes.size());
        cg.nodes.push_back({m.faces[fi].circumcenter, m.faces[fi].radiusPx, {}, true});
        return nodeOf[fi];
    };
    for (int32_t fi = 0; fi < nf; ++fi) {
        if (keep[fi] && deg[fi] != 2) {
            makeNode(fi);
        }
    }
    std::vector<uint8_t> usedSlot(m.faces.size(), 0); // bit i: slot i walked
    auto markSlot = [&](int32_t x, int32_t y) {
        for (int i = 0; i < 3; ++i) {
            if (keptNb[x][i] == y) {
                usedSlot[x] |= static_cast<uint8_t>(1u << i);
            }
        }
    };
    auto walk = [&](int32_t startFace, int slot) {
        ChainEdge e;
        e.a = nodeOf[startFace];
        e.faces.push_back(startFace);
        int32_t prev = startFace;
        int32_t cur = keptNb[startFace][slot];
        usedSlot[startFace] |= static_cast<uint8_t>(1u << slot);
        while (true) {
            e.faces.push_back(cur);
            markSlot(cur, prev);
            if (nodeOf[cur] >= 0) {
                break;
            }
            int32_t nxt = -1;
            for (int i = 0; i < 3; ++i) {
                const int32_t y = keptNb[cur][i];
                if (y >= 0 && !(usedSlot[cur] & (1u << i))) {
                    nxt = y;
                    usedSlot[cur] |= static_cast<uint8_t>(1u << i);
                    break;
                }
            }
            if (nxt < 0) {
                break;
            }
            prev = cur;
            cur = nxt;
        }
        e.b = nodeOf[cur] >= 0 ? nodeOf[cur] : makeNode(cur);
        const auto id = static_cast<int32_t>(cg.edges.size());
        cg.nodes[e.a].edges.push_back(id);
        cg.nodes[e.b].edges.push_back(id);
        cg.edges.push_back(std::move(e));
    };
    for (int32_t fi = 0; fi < nf; ++fi) {
        if (nodeOf[fi] < 0) {
            continue;
        }
        for (int i = 0; i < 3; ++i) {
            if (keptNb[fi][i] >= 0 && !(usedSlot[fi] & (1u << i))) {
                walk(fi, i);
            }
        }
    }
    for (int32_t fi = 0; fi < nf; ++fi) { // pure cycles
        if (keep[fi] && deg[fi] == 2 && usedSlot[fi] == 0) {
            makeNode(fi);
            for (int i = 0; i < 3; ++i) {
                if (keptNb[fi][i] >= 0 && !(usedSlot[fi] & (1u << i))) {
                    walk(fi, i);
                }
            }
        }
    }

    // Remove short dead ends in rounds, re-joining degree-2 vertices after each round.
    const double deadPx = p.deadEndMaxLengthM * pxPerM;
    for (int round = 0; round < p.deadEndRounds; ++round) {
        std::vector<int32_t> drop;
        for (int32_t e = 0; e < static_cast<int32_t>(cg.edges.size()); ++e) {
            const ChainEdge &ce = cg.edges[e];
            if (!ce.alive || ce.a == ce.b) {
                continue;
            }
            const int da = cg.degree(ce.a);
            const int db = cg.degree(ce.b);
            if ((da == 1) != (db == 1) && chainLength(m, ce) < deadPx) {
                drop.push_back(e);
            }
        }
        if (drop.empty()) {
            break;
        }
        for (int32_t e : drop) {
            ChainEdge &ce = cg.edges[e];
            ce.alive = false;
            const int32_t leaf = cg.degree(ce.a) == 0 ? ce.a : ce.b;
            cg.nodes[leaf].alive = cg.degree(leaf) > 0;
            ++res.stats.deadEndsRemoved;
        }
        for (int32_t n = 0; n < static_cast<int32_t>(cg.nodes.size()); ++n) {
            if (cg.nodes[n].alive && cg.degree(n) == 0) {
                cg.nodes[n].alive = false;
            }
        }
        joinDegreeTwo(cg);
    }

    // Merge junctions closer than mergeVerticesM (contract the short edge between them).
    const double mergePx = p.mergeVerticesM * pxPerM;
    if (mergePx > 0) {
        for (int32_t e = 0; e < static_cast<int32_t>(cg.edges.size()); ++e) {
            ChainEdge &ce = cg.edges[e];
            if (!ce.alive || ce.a == ce.b || cg.degree(ce.a) < 3 || cg.degree(ce.b) < 3 ||
                chainLength(m, ce) >= mergePx) {
                continue;
            }
            const int32_t keepN = ce.a;
            const int32_t gone = ce.b;
            ce.alive = false;
            ChainNode &kn = cg.nodes[keepN];
            const ChainNode &gn = cg.nodes[gone];
            kn.p = {(kn.p.x + gn.p.x) / 2, (kn.p.y + gn.p.y) / 2};
            kn.clearance = std::max(kn.clearance, gn.clearance);
            for (int32_t oe : gn.edges) {
                ChainEdge &o = cg.edges[oe];
                if (!o.alive) {
                    continue;
                }
                if (o.a == gone) {
                    o.a = keepN;
                }
                if (o.b == gone) {
                    o.b = keepN;
                }
                kn.edges.push_back(oe);
            }
            cg.nodes[gone].alive = false;
            cg.nodes[gone].edges.clear();
            cg.compactAdjacency(keepN);
            ++res.stats.verticesMerged;
        }
        joinDegreeTwo(cg);
    }

    // Export as plain data.
    std::vector<int32_t> newId(cg.nodes.size(), -1);
    for (int32_t n = 0; n < static_cast<int32_t>(cg.nodes.size()); ++n) {
        if (cg.nodes[n].alive && cg.degree(n) > 0) {
            newId[n] = static_cast<int32_t>(res.graph.vertices.size());
            res.graph.vertices.push_back({cg.nodes[n].p, cg.nodes[n].clearance});
        }
    }
    for (const ChainEdge &ce : cg.edges) {
        if (!ce.alive || newId[ce.a] < 0 || newId[ce.b] < 0) {
            continue;
        }
        TopoEdge te;
        te.a = newId[ce.a];
        te.b = newId[ce.b];
        const auto id = static_cast<int32_t>(res.graph.edges.size());
        for (size_t k = 0; k < ce.faces.size(); ++k) {
            const int32_t fi = ce.faces[k];
            Point2 pt = m.faces[fi].circumcenter;
            if (k == 0) {
                pt = cg.nodes[ce.a].p;
            } else if (k + 1 == ce.faces.size()) {
                pt = cg.nodes[ce.b].p;
            }
            te.polyline.push_back(pt);
            te.clearancePx.push_back(m.faces[fi].radiusPx);
            te.faces.push_back(fi);
            if (res.faceEdge[fi] < 0 || (k > 0 && k + 1 < ce.faces.size())) {
                res.faceEdge[fi] = id;
            }
        }
        for (size_t k = 1; k < te.polyline.size(); ++k) {
            te.lengthPx += dist(te.polyline[k - 1], te.polyline[k]);
        }
        te.deadEnd = cg.degree(ce.a) == 1 || cg.degree(ce.b) == 1;
        res.graph.edges.push_back(std::move(te));
    }
    return res;
}

} // namespace ag
