// Seeded synthetic floor plans with room ground truth. Geometry is drawn in metres in building coordinates
// (x right, y down), then rasterised through a rotation and the map's resolution.
#include "floorgen.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

namespace floorgen {

const std::vector<std::string> &families() {
    static const std::vector<std::string> f = {"office_ring", "office_branch", "diagonal", "open_plan",
                                               "hospital",    "warehouse",     "cubicles", "halls"};
    return f;
}

namespace {

constexpr std::uint8_t kOcc = 0, kFree = 254, kUnknown = 205;

// splitmix64: the only source of randomness, so the output never depends on the standard library.
struct Rng {
    std::uint64_t s;
    explicit Rng(std::uint64_t seed) : s(seed) {}
    std::uint64_t next() {
        std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    double uni() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
    double uni(double a, double b) { return a + (b - a) * uni(); }
    int irange(int a, int b) { return a + static_cast<int>(next() % static_cast<std::uint64_t>(b - a + 1)); }
    bool chance(double p) { return uni() < p; }
};

Rng stream(std::uint64_t seed, int index, std::uint64_t which) {
    Rng a(seed ^ 0x5851F42D4C957F2Dull);
    const std::uint64_t h1 = a.next() ^ (static_cast<std::uint64_t>(index) * 0xD1B54A32D192ED03ull);
    Rng b(h1);
    const std::uint64_t h2 = b.next() ^ (which * 0x8CB92BA72F3D8DD7ull);
    Rng c(h2);
    c.next();
    return c;
}

// ---------------------------------------------------------------- geometry in metres

struct V2 {
    double x = 0, y = 0;
};
V2 operator+(V2 a, V2 b) {
    return {a.x + b.x, a.y + b.y};
}
V2 operator-(V2 a, V2 b) {
    return {a.x - b.x, a.y - b.y};
}
V2 operator*(V2 a, double k) {
    return {a.x * k, a.y * k};
}
double dot(V2 a, V2 b) {
    return a.x * b.x + a.y * b.y;
}
double cross(V2 a, V2 b) {
    return a.x * b.y - a.y * b.x;
}
double norm(V2 a) {
    return std::sqrt(dot(a, a));
}
V2 unit(V2 a) {
    return a * (1.0 / norm(a));
}
V2 perp(V2 a) {
    return {-a.y, a.x};
}

using Poly = std::vector<V2>;

Poly rect(double x0, double y0, double x1, double y1) {
    return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

double area(const Poly &p) {
    double a = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        a += cross(p[i], p[(i + 1) % p.size()]);
    return std::abs(a) / 2;
}

bool inside(const Poly &p, V2 q) {
    bool in = false;
    for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++) {
        if ((p[i].y > q.y) != (p[j].y > q.y) && q.x < (p[j].x - p[i].x) * (q.y - p[i].y) / (p[j].y - p[i].y) + p[i].x)
            in = !in;
    }
    return in;
}

double distSeg(V2 p, V2 a, V2 b) {
    const V2 d = b - a;
    const double l2 = dot(d, d);
    const double t = l2 > 0 ? std::clamp(dot(p - a, d) / l2, 0.0, 1.0) : 0.0;
    return norm(p - (a + d * t));
}

double distEdges(const Poly &p, V2 q) {
    double d = 1e18;
    for (std::size_t i = 0; i < p.size(); ++i)
        d = std::min(d, distSeg(q, p[i], p[(i + 1) % p.size()]));
    return d;
}

// Keeps the part of a convex polygon with dot(n, p) <= c.
Poly clip(const Poly &p, V2 n, double c) {
    Poly out;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const V2 a = p[i], b = p[(i + 1) % p.size()];
        const double da = dot(n, a) - c, db = dot(n, b) - c;
        if (da <= 0)
            out.push_back(a);
        if ((da < 0 && db > 0) || (da > 0 && db < 0))
            out.push_back(a + (b - a) * (da / (da - db)));
    }
    return out;
}

// An oriented rectangle: centre, unit axis u, half length along u, half width across.
struct Box {
    V2 c, u;
    double hl = 0, hw = 0;
    Poly poly() const {
        const V2 v = perp(u);
        return {c + u * hl + v * hw, c - u * hl + v * hw, c - u * hl - v * hw, c + u * hl - v * hw};
    }
    Box grown(double g) const { return {c, u, hl + g, hw + g}; }
};

bool overlap(const Box &a, const Box &b) {
    for (const V2 ax : {a.u, perp(a.u), b.u, perp(b.u)}) {
        const double ra = a.hl * std::abs(dot(a.u, ax)) + a.hw * std::abs(dot(perp(a.u), ax));
        const double rb = b.hl * std::abs(dot(b.u, ax)) + b.hw * std::abs(dot(perp(b.u), ax));
        if (std::abs(dot(b.c - a.c, ax)) > ra + rb)
            return false;
    }
    return true;
}

// ---------------------------------------------------------------- the plan

enum class Kind { Room, Corridor };
enum class DoorType { Door, Neighbour, OpenSide, Full, Junction, Exterior };

struct Cell {
    Poly poly;
    Kind kind = Kind::Room;
    int region = 0;
    bool hub = false;    // rooms open onto hubs (corridors, open areas, halls)
    bool furnish = true; // generic furniture allowed
};

struct Seg {
    V2 a, b;
};

struct Door {
    Seg seg;       // the shared boundary (wall centre line) the opening lies on
    double s0, s1; // the opening along seg, metres from seg.a
    int ca, cb;    // cells (cb = -1 for exterior)
    DoorType type;
};

struct Obstacle {
    Poly poly;         // filled polygon, or
    bool thin = false; // a partition drawn like a wall from a to b
    V2 a, b;
    double thick = 0;
};

struct Crack {
    Seg seg;
    double s, w;
};

struct Ray {
    V2 p0, p1;
    int thick;
};

struct DoorStyle {
    double dmin = 0.75, dmax = 1.1, pOpen = 0.1, pNeighbour = 0.15;
};

struct Plan {
    std::vector<Cell> cells;
    int regions = 0;
    std::vector<Door> doors;
    std::vector<Obstacle> obstacles;
    std::vector<Box> keep;  // no furniture, no noise: door and crack surroundings
    std::vector<Box> solid; // furniture placed so far (for clearances)
    std::vector<Crack> cracks;
    std::vector<Ray> rays;
    double t = 0.15, tOut = 0.2;
    std::vector<double> corridorWidths;
    int furniture = 0, racks = 0, partitions = 0, pillars = 0;
    nlohmann::json extra = nlohmann::json::object();
    std::vector<std::vector<std::optional<Seg>>> adj;

    int add(Poly p, Kind k, int region = -1, bool hub = false) {
        Cell c;
        c.poly = std::move(p);
        c.kind = k;
        c.region = region >= 0 ? region : regions++;
        c.hub = hub || k == Kind::Corridor;
        cells.push_back(std::move(c));
        return static_cast<int>(cells.size()) - 1;
    }
    int newRegion() { return regions++; }

    bool inAny(V2 p) const {
        return std::any_of(cells.begin(), cells.end(), [&](const Cell &c) { return inside(c.poly, p); });
    }

    // The longest collinear overlap of an edge of cell i with an edge of cell j.
    std::optional<Seg> sharedSeg(int i, int j) const {
        const Poly &A = cells[static_cast<std::size_t>(i)].poly, &B = cells[static_cast<std::size_t>(j)].poly;
        double best = 1e-6;
        std::optional<Seg> out;
        for (std::size_t e = 0; e < A.size(); ++e) {
            const V2 a0 = A[e], a1 = A[(e + 1) % A.size()];
            const double L = norm(a1 - a0);
            if (L < 1e-9)
                continue;
            const V2 u = (a1 - a0) * (1 / L), n = perp(u);
            for (std::size_t f = 0; f < B.size(); ++f) {
                const V2 b0 = B[f], b1 = B[(f + 1) % B.size()];
                const double Lb = norm(b1 - b0);
                if (Lb < 1e-9 || std::abs(cross(u, b1 - b0)) > 1e-7 * Lb || std::abs(dot(n, b0 - a0)) > 1e-7 ||
                    std::abs(dot(n, b1 - a0)) > 1e-7)
                    continue;
                const double t0 = dot(u, b0 - a0), t1 = dot(u, b1 - a0);
                const double lo = std::max(0.0, std::min(t0, t1)), hi = std::min(L, std::max(t0, t1));
                if (hi - lo > best) {
                    best = hi - lo;
                    out = Seg{a0 + u * lo, a0 + u * hi};
                }
            }
        }
        return out;
    }

    void finalize() {
        const std::size_t n = cells.size();
        adj.assign(n, std::vector<std::optional<Seg>>(n));
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t j = i + 1; j < n; ++j) {
                adj[i][j] = sharedSeg(static_cast<int>(i), static_cast<int>(j));
                if (adj[i][j])
                    adj[j][i] = Seg{adj[i][j]->b, adj[i][j]->a};
            }
    }
    double sharedLen(int i, int j) const {
        const auto &s = adj[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
        return s ? norm(s->b - s->a) : 0.0;
    }
    double margin() const { return std::max(t, tOut) / 2 + 0.15; }

    bool freeInterval(const Seg &s, double s0, double s1) const {
        const V2 u = unit(s.b - s.a);
        for (const Door &d : doors) {
            const V2 du = unit(d.seg.b - d.seg.a);
            if (std::abs(cross(u, du)) > 1e-6 || std::abs(cross(u, d.seg.a - s.a)) > 1e-6)
                continue;
            const double a = dot(u, d.seg.a - s.a);
            const double lo = std::min(a + dot(u, du) * d.s0, a + dot(u, du) * d.s1);
            const double hi = std::max(a + dot(u, du) * d.s0, a + dot(u, du) * d.s1);
            if (s1 > lo - 0.3 && s0 < hi + 0.3)
                return false;
        }
        return true;
    }

    void addDoor(const Seg &s, double s0, double s1, int a, int b, DoorType type) {
        doors.push_back({s, s0, s1, a, b, type});
        const V2 u = unit(s.b - s.a);
        keep.push_back({s.a + u * ((s0 + s1) / 2), u, (s1 - s0) / 2 + 0.3, 1.1});
    }

    // A door between cells a and b of the given type; width is ignored for Full/Junction, a fraction for OpenSide.
    bool door(int a, int b, DoorType type, double width, Rng &rng) {
        const auto &sg = adj[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)];
        if (!sg)
            return false;
        const double S = norm(sg->b - sg->a);
        if (type == DoorType::Full || type == DoorType::Junction) {
            if (S < 0.6 + 2 * margin() - 0.3)
                return false;
            addDoor(*sg, 0.0, S, a, b, type);
            return true;
        }
        const double m = margin();
        double w = type == DoorType::OpenSide ? width * S : width;
        w = std::min(w, S - 2 * m);
        if (w < 0.6)
            return false;
        for (int tries = 0; tries < 8; ++tries) {
            const double c = rng.uni(m + w / 2, S - m - w / 2);
            if (freeInterval(*sg, c - w / 2, c + w / 2)) {
                addDoor(*sg, c - w / 2, c + w / 2, a, b, type);
                return true;
            }
        }
        return false;
    }

    // Outer edges of cell i: edges whose outside (at the middle and near both ends) is no cell.
    std::vector<std::pair<Seg, V2>> outerEdges(int i) const {
        std::vector<std::pair<Seg, V2>> out;
        const Poly &P = cells[static_cast<std::size_t>(i)].poly;
        for (std::size_t e = 0; e < P.size(); ++e) {
            const V2 a = P[e], b = P[(e + 1) % P.size()];
            const double L = norm(b - a);
            if (L < 1.5)
                continue;
            const V2 u = (b - a) * (1 / L);
            V2 n = perp(u);
            if (inside(P, (a + b) * 0.5 + n * 0.05))
                n = n * -1.0;
            bool ok = true;
            for (double f : {0.1, 0.5, 0.9})
                ok = ok && !inAny(a + u * (f * L) + n * 0.05);
            if (ok)
                out.push_back({{a, b}, n});
        }
        return out;
    }

    bool exteriorDoor(int i, double width, Rng &rng) {
        auto edges = outerEdges(i);
        if (edges.empty())
            return false;
        const auto &[s, n] = edges[static_cast<std::size_t>(rng.irange(0, static_cast<int>(edges.size()) - 1))];
        const double S = norm(s.b - s.a), m = margin();
        const double w = std::min(width, S - 2 * m);
        if (w < 0.6)
            return false;
        const double c = rng.uni(m + w / 2, S - m - w / 2);
        if (!freeInterval(s, c - w / 2, c + w / 2))
            return false;
        addDoor(s, c - w / 2, c + w / 2, i, -1, DoorType::Exterior);
        return true;
    }

    bool hasDoor(int i) const {
        return std::any_of(doors.begin(), doors.end(), [&](const Door &d) { return d.ca == i || d.cb == i; });
    }

    // Doors for rooms onto hubs, a few between neighbouring rooms, then doors until every cell is reachable.
    void assign(const DoorStyle &st, Rng &rng) {
        const int n = static_cast<int>(cells.size());
        auto width = [&] { return rng.chance(0.1) ? rng.uni(0.6, 0.75) : rng.uni(st.dmin, st.dmax); };
        for (int i = 0; i < n; ++i) {
            const Cell &c = cells[static_cast<std::size_t>(i)];
            if (c.hub || hasDoor(i))
                continue;
            int best = -1;
            for (int j = 0; j < n; ++j)
                if (j != i && cells[static_cast<std::size_t>(j)].hub && sharedLen(i, j) > 1.2 &&
                    (best < 0 || sharedLen(i, j) > sharedLen(i, best)))
                    best = j;
            if (best < 0)
                continue;
            const double S = sharedLen(i, best);
            if (rng.chance(st.pOpen) && S >= 2.0 && S <= 9.0)
                door(i, best, DoorType::OpenSide, rng.uni(0.4, 0.8), rng);
            else
                door(i, best, DoorType::Door, width(), rng);
            if (area(c.poly) > 60 && S > 7 && rng.chance(0.5))
                door(i, best, DoorType::Door, width(), rng);
        }
        for (int i = 0; i < n; ++i)
            for (int j = i + 1; j < n; ++j)
                if (!cells[static_cast<std::size_t>(i)].hub && !cells[static_cast<std::size_t>(j)].hub &&
                    sharedLen(i, j) >= 1.8 && rng.chance(st.pNeighbour))
                    door(i, j, DoorType::Neighbour, rng.uni(0.6, 0.95), rng);
        connect(rng, width);
    }

    template <class W> void connect(Rng &rng, W width) {
        const int n = static_cast<int>(cells.size());
        for (int round = 0; round < n; ++round) {
            std::vector<int> comp(static_cast<std::size_t>(n));
            for (int i = 0; i < n; ++i)
                comp[static_cast<std::size_t>(i)] = i;
            std::function<int(int)> find = [&](int x) {
                return comp[static_cast<std::size_t>(x)] == x
                           ? x
                           : comp[static_cast<std::size_t>(x)] = find(comp[static_cast<std::size_t>(x)]);
            };
            for (const Door &d : doors)
                if (d.cb >= 0)
                    comp[static_cast<std::size_t>(find(d.ca))] = find(d.cb);
            int root = 0;
            for (int i = 0; i < n; ++i)
                if (cells[static_cast<std::size_t>(i)].kind == Kind::Corridor ||
                    cells[static_cast<std::size_t>(i)].hub) {
                    root = i;
                    break;
                }
            root = find(root);
            bool changed = false, missing = false;
            for (int i = 0; i < n && !changed; ++i) {
                if (find(i) == root)
                    continue;
                missing = true;
                int best = -1;
                for (int j = 0; j < n; ++j)
                    if (find(j) == root && sharedLen(i, j) > 1.3 && (best < 0 || sharedLen(i, j) > sharedLen(i, best)))
                        best = j;
                if (best < 0)
                    continue;
                const bool rooms =
                    !cells[static_cast<std::size_t>(i)].hub && !cells[static_cast<std::size_t>(best)].hub;
                changed = door(i, best, rooms ? DoorType::Neighbour : DoorType::Door,
                               rooms ? rng.uni(0.6, 0.95) : width(), rng);
            }
            if (!missing || !changed)
                return;
        }
    }

    bool keepClear(const Box &b) const {
        return std::none_of(keep.begin(), keep.end(), [&](const Box &k) { return overlap(k, b); });
    }
    bool solidClear(const Box &b, double gap) const {
        const Box g = b.grown(gap);
        return std::none_of(solid.begin(), solid.end(), [&](const Box &k) { return overlap(k, g); });
    }
    // All corners inside cell c and at least `clear` from its walls' centre lines (except `skipEdge`).
    bool fits(const Cell &c, const Box &b, double clear, int skipEdge = -1) const {
        const Poly q = b.poly();
        for (const V2 p : q) {
            if (!inside(c.poly, p))
                return false;
            for (std::size_t e = 0; e < c.poly.size(); ++e)
                if (static_cast<int>(e) != skipEdge &&
                    distSeg(p, c.poly[e], c.poly[(e + 1) % c.poly.size()]) < clear - 1e-9)
                    return false;
        }
        return true;
    }
    void addSolid(const Box &b) {
        solid.push_back(b);
        obstacles.push_back({b.poly(), false, {}, {}, 0});
    }
};

// Breakpoints a = p0 < p1 < ... < pk = b with pieces mostly in [wmin, wmax].
std::vector<double> split(double a, double b, double wmin, double wmax, Rng &rng) {
    std::vector<double> p{a};
    double x = a;
    while (b - x > wmax) {
        const double r = b - x;
        // two pieces of at least wmin each, else one piece (a little over wmax)
        if (r - wmin < wmin)
            break;
        x += rng.uni(wmin, std::min(wmax, r - wmin));
        p.push_back(x);
    }
    p.push_back(b);
    return p;
}

// ---------------------------------------------------------------- families

void officeRing(Plan &p, Rng &g) {
    const double d = g.uni(3.2, 6), c = g.uni(1.2, 2.4);
    const double mode = g.uni();
    const bool twoRows = mode >= 0.4, courtyard = mode < 0.2;
    const double hin = twoRows ? 2 * g.uni(3, 5.5) : g.uni(4, 8);
    const double W = g.uni(24, 42), H = 2 * d + 2 * c + hin;
    for (double y0 : {0.0, H - d}) {
        const auto xs = split(0, W, 3, 6, g);
        for (std::size_t k = 0; k + 1 < xs.size(); ++k)
            p.add(rect(xs[k], y0, xs[k + 1], y0 + d), Kind::Room);
    }
    for (double x0 : {0.0, W - d}) {
        const auto ys = split(d, H - d, 3, 6, g);
        for (std::size_t k = 0; k + 1 < ys.size(); ++k)
            p.add(rect(x0, ys[k], x0 + d, ys[k + 1]), Kind::Room);
    }
    const int ring = p.newRegion();
    const int top = p.add(rect(d, d, W - d, d + c), Kind::Corridor, ring);
    const int bot = p.add(rect(d, H - d - c, W - d, H - d), Kind::Corridor, ring);
    const int lef = p.add(rect(d, d + c, d + c, H - d - c), Kind::Corridor, ring);
    const int rig = p.add(rect(W - d - c, d + c, W - d, H - d - c), Kind::Corridor, ring);
    p.corridorWidths.push_back(c);
    const double x0 = d + c, x1 = W - d - c, y0 = d + c, y1 = H - d - c;
    if (twoRows) {
        const double ym = (y0 + y1) / 2;
        for (auto [ya, yb] : {std::pair{y0, ym}, std::pair{ym, y1}}) {
            const auto xs = split(x0, x1, 3, 6, g);
            for (std::size_t k = 0; k + 1 < xs.size(); ++k)
                p.add(rect(xs[k], ya, xs[k + 1], yb), Kind::Room);
        }
    } else if (!courtyard) {
        const auto xs = split(x0, x1, 6, 14, g);
        for (std::size_t k = 0; k + 1 < xs.size(); ++k)
            p.add(rect(xs[k], y0, xs[k + 1], y1), Kind::Room);
    }
    p.extra["inner"] = twoRows ? "two_rows" : courtyard ? "courtyard" : "large_rooms";
    p.finalize();
    for (auto [a, b] : {std::pair{top, lef}, std::pair{top, rig}, std::pair{bot, lef}, std::pair{bot, rig}})
        p.door(a, b, DoorType::Junction, 0, g);
    p.assign({0.75, 1.1, 0.1, 0.12}, g);
    if (g.chance(0.5))
        p.exteriorDoor(g.irange(0, 3), g.uni(0.9, 1.8), g);
}

void officeBranch(Plan &p, Rng &g) {
    const double c = g.uni(1.2, 2.5), du = g.uni(3.2, 6), dl = g.uni(3, 6), d2 = g.uni(3, 5);
    const int nb = g.irange(1, 3);
    const bool ell = g.chance(0.5);
    struct Branch {
        double x, w, len;
        bool endRoom;
    };
    std::vector<Branch> br;
    double x = g.uni(d2 + 3, d2 + 8);
    for (int k = 0; k < nb; ++k) {
        Branch b{x, g.uni(1.0, 2.2), g.uni(5, 13), g.chance(0.5)};
        br.push_back(b);
        x = b.x + b.w + 2 * d2 + g.uni(3, 10);
    }
    const double xend = ell ? br.back().x + br.back().w : br.back().x + br.back().w + g.uni(4, 12);
    const int mainReg = p.newRegion();
    const int main = p.add(rect(0, du, xend, du + c), Kind::Corridor, mainReg);
    p.corridorWidths.push_back(c);
    // upper row between branches
    double from = 0;
    for (std::size_t k = 0; k <= br.size(); ++k) {
        const double to = k < br.size() ? br[k].x : xend;
        if (to - from > 1.9) {
            const auto xs = split(from, to, 3, 6, g);
            for (std::size_t q = 0; q + 1 < xs.size(); ++q)
                p.add(rect(xs[q], 0, xs[q + 1], du), Kind::Room);
        }
        if (k < br.size())
            from = br[k].x + br[k].w;
    }
    const auto xs = split(0, xend, 3, 6, g);
    for (std::size_t q = 0; q + 1 < xs.size(); ++q)
        p.add(rect(xs[q], du + c, xs[q + 1], du + c + dl), Kind::Room);
    std::vector<std::pair<int, int>> fulls;
    std::vector<int> branches;
    for (std::size_t k = 0; k < br.size(); ++k) {
        const Branch &b = br[k];
        const bool last = k + 1 == br.size();
        const int bc = p.add(rect(b.x, -b.len, b.x + b.w, du), Kind::Corridor);
        branches.push_back(bc);
        p.corridorWidths.push_back(b.w);
        for (auto [xa, xb, yEnd] :
             {std::tuple{b.x - d2, b.x, 0.0}, std::tuple{b.x + b.w, b.x + b.w + d2, ell && last ? du + c : 0.0}}) {
            const auto ys = split(-b.len, yEnd, 3, 5, g);
            for (std::size_t q = 0; q + 1 < ys.size(); ++q)
                p.add(rect(xa, ys[q], xb, ys[q + 1]), Kind::Room);
        }
        if (b.endRoom)
            fulls.push_back({bc, p.add(rect(b.x - d2, -b.len - g.uni(3, 6), b.x + b.w + d2, -b.len), Kind::Room)});
    }
    p.extra["branches"] = nb;
    p.extra["l_junction"] = ell;
    p.finalize();
    for (int bc : branches)
        p.door(bc, main, DoorType::Junction, 0, g);
    for (auto [bc, r] : fulls)
        p.door(bc, r, DoorType::Full, 0, g);
    p.assign({0.75, 1.2, 0.1, 0.15}, g);
    if (g.chance(0.6))
        p.exteriorDoor(main, g.uni(0.9, c), g);
}

void diagonal(Plan &p, Rng &g) {
    const double alpha = g.uni(20, 70);
    const bool transpose = alpha > 45;
    const double a = (transpose ? 90 - alpha : alpha) * std::numbers::pi / 180;
    const double c = g.uni(1.3, 2.6), dA = g.uni(3, 5.5), dB = g.uni(3, 5.5), Wx = g.uni(18, 32);
    const V2 u{std::cos(a), std::sin(a)}, v = perp(u);
    const double hA = c / 2 + dA, hB = c / 2 + dB, hm = std::max(hA, hB);
    const double smin = -hm * std::tan(a) - 1, smax = (Wx + hm * std::sin(a)) / std::cos(a) + 1;
    auto piece = [&](double s0, double s1, double t0, double t1) {
        Poly q{u * s0 + v * t0, u * s1 + v * t0, u * s1 + v * t1, u * s0 + v * t1};
        q = clip(q, {-1, 0}, 0);
        return clip(q, {1, 0}, Wx);
    };
    const int corr = p.add(piece(smin, smax, -c / 2, c / 2), Kind::Corridor);
    p.corridorWidths.push_back(c);
    for (auto [t0, t1] : {std::pair{c / 2, hA}, std::pair{-hB, -c / 2}}) {
        auto bp = split(smin, smax, 3, 6, g);
        for (bool changed = true; changed;) {
            changed = false;
            std::vector<double> ar;
            for (std::size_t k = 0; k + 1 < bp.size(); ++k) {
                const Poly q = piece(bp[k], bp[k + 1], t0, t1);
                ar.push_back(q.size() >= 3 ? area(q) : 0.0);
            }
            for (std::size_t k = 0; k < ar.size() && !changed; ++k) {
                if (ar[k] < 1e-6 || ar[k] >= 7)
                    continue;
                if (k + 1 < ar.size() && ar[k + 1] > 1e-6) {
                    bp.erase(bp.begin() + static_cast<long>(k) + 1);
                    changed = true;
                } else if (k > 0 && ar[k - 1] > 1e-6) {
                    bp.erase(bp.begin() + static_cast<long>(k));
                    changed = true;
                }
            }
        }
        for (std::size_t k = 0; k + 1 < bp.size(); ++k) {
            const Poly q = piece(bp[k], bp[k + 1], t0, t1);
            if (q.size() >= 3 && area(q) > 1e-6)
                p.add(q, Kind::Room);
        }
    }
    const double ca = std::cos(a);
    const int h1 = p.add(rect(-g.uni(5, 10), -hB / ca - g.uni(0, 3), 0, hA / ca + g.uni(0, 3)), Kind::Room);
    int h2 = -1;
    if (g.chance(0.75)) {
        const double yc = Wx * std::tan(a);
        h2 = p.add(rect(Wx, yc - hB / ca - g.uni(0, 3), Wx + g.uni(5, 10), yc + hA / ca + g.uni(0, 3)), Kind::Room);
    }
    if (transpose)
        for (Cell &cl : p.cells)
            for (V2 &q : cl.poly)
                std::swap(q.x, q.y);
    p.extra["corridor_angle_deg"] = alpha;
    p.finalize();
    for (int h : {h1, h2}) {
        if (h < 0)
            continue;
        if (g.chance(0.5))
            p.door(corr, h, DoorType::Full, 0, g);
        else
            p.door(corr, h, DoorType::Door, g.uni(1.0, std::min(2.0, c - 0.2)), g);
    }
    p.assign({0.8, 1.2, 0.1, 0.15}, g);
    if (g.chance(0.5))
        p.exteriorDoor(h1, g.uni(1.0, 2.0), g);
}

// A partition (thin wall piece) of length len along axis u, free-standing inside cell c, or attached to a wall.
void partitions(Plan &p, int cell, int count, Rng &g) {
    const Cell &c = p.cells[static_cast<std::size_t>(cell)];
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (const V2 q : c.poly)
        x0 = std::min(x0, q.x), y0 = std::min(y0, q.y), x1 = std::max(x1, q.x), y1 = std::max(y1, q.y);
    for (int k = 0, tries = 0; k < count && tries < 200; ++tries) {
        const V2 u = g.chance(0.5) ? V2{1, 0} : V2{0, 1};
        const double len = g.uni(2, 5);
        const bool attached = g.chance(0.4);
        Box b{{g.uni(x0, x1), g.uni(y0, y1)}, u, len / 2, 0.06};
        int skip = -1;
        if (attached) {
            // snap one end to the nearest wall face along u
            double best = 1e9;
            for (std::size_t e = 0; e < c.poly.size(); ++e) {
                const V2 ea = c.poly[e], eb = c.poly[(e + 1) % c.poly.size()];
                if (std::abs(dot(unit(eb - ea), u)) > 1e-6)
                    continue; // wall must be perpendicular to u
                const double off = dot(ea - b.c, u);
                for (double sgn : {-1.0, 1.0}) {
                    if (off * sgn <= 0)
                        continue;
                    const V2 cen = b.c + u * (off - sgn * (p.t / 2 + len / 2));
                    const V2 ab = eb - ea;
                    const double tt = dot(cen - ea, ab) / dot(ab, ab);
                    if (tt > 0.1 && tt < 0.9 && std::abs(off) < best) {
                        best = std::abs(off);
                        b.c = cen;
                        skip = static_cast<int>(e);
                    }
                }
            }
            if (skip < 0)
                continue;
        }
        if (!p.fits(c, b, skip >= 0 ? 0.0 : p.t / 2 + 1.0, skip) || !p.keepClear(b.grown(0.3)) || !p.solidClear(b, 1.0))
            continue;
        if (skip >= 0) { // the free end must be 1 m from every other wall
            bool ok = true;
            for (const V2 q : b.poly())
                for (std::size_t e = 0; e < c.poly.size(); ++e)
                    if (static_cast<int>(e) != skip &&
                        distSeg(q, c.poly[e], c.poly[(e + 1) % c.poly.size()]) < p.t / 2 + 1.0)
                        ok = false;
            if (!ok)
                continue;
        }
        p.solid.push_back(b);
        p.obstacles.push_back({{}, true, b.c - u * b.hl, b.c + u * b.hl, 0.1});
        ++p.partitions;
        ++k;
    }
}

void openPlan(Plan &p, Rng &g) {
    const double W = g.uni(18, 30), H = g.uni(14, 22), dr = g.uni(3, 5);
    const auto xs = split(0, W, 3, 5.5, g);
    for (std::size_t k = 0; k + 1 < xs.size(); ++k)
        p.add(rect(xs[k], 0, xs[k + 1], dr), Kind::Room);
    double ox = 0;
    if (g.chance(0.5)) {
        ox = g.uni(3, 5);
        const auto ys = split(dr, H, 3, 5, g);
        for (std::size_t k = 0; k + 1 < ys.size(); ++k)
            p.add(rect(0, ys[k], ox, ys[k + 1]), Kind::Room);
    }
    Poly open = rect(ox, dr, W, H);
    if (g.chance(0.5)) { // an enclosed meeting room against the far wall
        const double w = g.uni(3, 4.5), h = g.uni(3, 4), x = g.uni(ox + 2, W - w - 2);
        open = {{ox, dr}, {W, dr}, {W, H}, {x + w, H}, {x + w, H - h}, {x, H - h}, {x, H}, {ox, H}};
        p.add(rect(x, H - h, x + w, H), Kind::Room);
    }
    const int hub = p.add(open, Kind::Room, -1, true);
    p.finalize();
    p.assign({0.8, 1.4, 0.15, 0.15}, g);
    if (g.chance(0.6))
        p.exteriorDoor(hub, g.uni(0.9, 2.0), g);
    partitions(p, hub, g.irange(2, 6), g);
}

void hospital(Plan &p, Rng &g) {
    const double c = g.uni(2.5, 4), Lc = g.uni(30, 56), dw = g.uni(5, 8), dw2 = g.uni(5, 8);
    const int corr = p.add(rect(0, dw, Lc, dw + c), Kind::Corridor);
    p.corridorWidths.push_back(c);
    std::vector<std::pair<int, int>> baths;
    for (int side = 0; side < 2; ++side) {
        const double yc = side == 0 ? dw : dw + c;        // the corridor wall
        const double yb = side == 0 ? 0.0 : dw + c + dw2; // the back wall
        const double sg = side == 0 ? 1.0 : -1.0;         // from the back towards the corridor
        const auto xs = split(0, Lc, 5, 8, g);
        for (std::size_t k = 0; k + 1 < xs.size(); ++k) {
            const double x0 = xs[k], x1 = xs[k + 1];
            if (x1 - x0 >= 5 && g.chance(0.5)) {
                const double bw = g.uni(2.0, 2.5), bh = g.uni(2.0, 2.6);
                const bool left = g.chance(0.5);
                const double bx0 = left ? x0 : x1 - bw, bx1 = left ? x0 + bw : x1;
                const double yi = yb + sg * bh;
                Poly ward = left ? Poly{{bx1, yb}, {x1, yb}, {x1, yc}, {x0, yc}, {x0, yi}, {bx1, yi}}
                                 : Poly{{x0, yb}, {bx0, yb}, {bx0, yi}, {x1, yi}, {x1, yc}, {x0, yc}};
                const int wd = p.add(ward, Kind::Room);
                const int bt = p.add(rect(bx0, std::min(yb, yi), bx1, std::max(yb, yi)), Kind::Room);
                baths.push_back({wd, bt});
            } else {
                p.add(rect(x0, std::min(yb, yc), x1, std::max(yb, yc)), Kind::Room);
            }
        }
    }
    int day = -1;
    if (g.chance(0.5))
        day = p.add(rect(Lc, dw - g.uni(0, 3), Lc + g.uni(5, 9), dw + c + g.uni(0, 3)), Kind::Room);
    p.extra["bathrooms"] = static_cast<int>(baths.size());
    p.finalize();
    if (day >= 0) {
        if (g.chance(0.5))
            p.door(corr, day, DoorType::Full, 0, g);
        else
            p.door(corr, day, DoorType::Door, g.uni(1.4, 2.0), g);
    }
    for (auto [wd, bt] : baths)
        p.door(bt, wd, DoorType::Neighbour, g.uni(0.7, 0.95), g);
    p.assign({1.2, 2.0, 0.05, 0.1}, g);
    p.exteriorDoor(corr, g.uni(1.4, 2.0), g);
}

void warehouse(Plan &p, Rng &g) {
    const double Wh = g.uni(25, 55), Hh = g.uni(18, 36);
    const int hall = p.add(rect(0, 0, Wh, Hh), Kind::Room, -1, true);
    p.cells[static_cast<std::size_t>(hall)].furnish = false;
    if (g.chance(0.8)) {
        const double d = g.uni(3, 5), w1 = g.uni(3, 6), x = g.uni(2, Wh - 2 * w1 - 2);
        p.add(rect(x, Hh, x + w1, Hh + d), Kind::Room);
        if (g.chance(0.6))
            p.add(rect(x + w1, Hh, x + w1 + g.uni(3, 6), Hh + d), Kind::Room);
    }
    p.finalize();
    p.assign({0.8, 1.2, 0.0, 0.3}, g);
    for (int k = g.irange(1, 2); k > 0; --k)
        p.exteriorDoor(hall, g.uni(1.5, 2.0), g);
    // racks: long rows with aisles, free end aisles so the hall stays one region
    const bool horiz = g.chance(0.5);
    const double along = horiz ? Wh : Hh, across = horiz ? Hh : Wh;
    const double e = g.uni(2, 4), m0 = g.uni(1.5, 3), rd = g.uni(0.9, 1.3) * (g.chance(0.5) ? 2 : 1);
    const double aisle = g.uni(1.5, 3);
    const bool cross = g.chance(0.5);
    const double gap = g.uni(2, 3.5);
    std::vector<std::pair<double, double>> spans;
    if (cross)
        spans = {{e, along / 2 - gap / 2}, {along / 2 + gap / 2, along - e}};
    else
        spans = {{e, along - e}};
    for (double v = m0; v + rd + m0 <= across; v += rd + aisle)
        for (auto [a0, a1] : spans) {
            const V2 cen = horiz ? V2{(a0 + a1) / 2, v + rd / 2} : V2{v + rd / 2, (a0 + a1) / 2};
            const Box b{cen, horiz ? V2{1, 0} : V2{0, 1}, (a1 - a0) / 2, rd / 2};
            if (!p.keepClear(b.grown(0.3)))
                continue;
            p.addSolid(b);
            ++p.racks;
        }
    p.extra["aisle_m"] = aisle;
    p.extra["rack_depth_m"] = rd;
}

void cubicles(Plan &p, Rng &g) {
    p.t = std::min(p.t, g.uni(0.1, 0.15));
    p.tOut = std::max(p.tOut, p.t);
    const double W = g.uni(14, 28), cv = g.uni(1.2, 2.2);
    const int nc = g.irange(1, 3);
    struct Row {
        double y0, y1;
        int corr; // index into corridors
        std::vector<double> xs;
    };
    std::vector<Row> rows;
    std::vector<std::pair<double, double>> corrs;
    double y = 0;
    std::vector<double> xs = split(cv, W, 2, 3, g);
    double cd = g.uni(2, 3);
    rows.push_back({y, y + cd, 0, xs});
    y += cd;
    for (int k = 0; k < nc; ++k) {
        const double ch = g.uni(1.0, 1.8);
        corrs.push_back({y, y + ch});
        y += ch;
        xs = split(cv, W, 2, 3, g);
        cd = g.uni(2, 3);
        rows.push_back({y, y + cd, k, xs});
        y += cd;
        if (k + 1 < nc) {
            cd = g.uni(2, 3);
            rows.push_back({y, y + cd, k + 1, xs});
            y += cd;
        }
    }
    const double Ht = y;
    const int vert = p.add(rect(0, 0, cv, Ht), Kind::Corridor);
    p.corridorWidths.push_back(cv);
    std::vector<int> hc;
    for (auto [a, b] : corrs) {
        hc.push_back(p.add(rect(cv, a, W, b), Kind::Corridor));
        p.corridorWidths.push_back(b - a);
    }
    std::vector<std::pair<int, int>> cub;
    for (const Row &r : rows)
        for (std::size_t k = 0; k + 1 < r.xs.size(); ++k)
            cub.push_back({p.add(rect(r.xs[k], r.y0, r.xs[k + 1], r.y1), Kind::Room), r.corr});
    if (g.chance(0.6)) {
        const double dm = g.uni(3, 5);
        const auto ys = split(0, Ht, 3, 5, g);
        for (std::size_t k = 0; k + 1 < ys.size(); ++k)
            p.add(rect(-dm, ys[k], 0, ys[k + 1]), Kind::Room);
    }
    p.extra["cubicle_corridors"] = nc;
    p.finalize();
    for (int h : hc)
        p.door(h, vert, DoorType::Junction, 0, g);
    for (auto [cell, k] : cub) {
        p.cells[static_cast<std::size_t>(cell)].furnish = g.chance(0.5);
        if (g.chance(0.75))
            p.door(cell, hc[static_cast<std::size_t>(k)], DoorType::OpenSide, g.uni(0.4, 0.8), g);
        else
            p.door(cell, hc[static_cast<std::size_t>(k)], DoorType::Door, g.uni(0.7, 1.0), g);
    }
    p.assign({0.8, 1.1, 0.1, 0.1}, g);
    p.exteriorDoor(vert, g.uni(0.9, 1.6), g);
}

void halls(Plan &p, Rng &g) {
    struct R {
        double x0, y0, x1, y1;
    };
    auto freeRect = [&](R r) {
        for (const Cell &c : p.cells) {
            double a0 = 1e9, b0 = 1e9, a1 = -1e9, b1 = -1e9;
            for (const V2 q : c.poly)
                a0 = std::min(a0, q.x), b0 = std::min(b0, q.y), a1 = std::max(a1, q.x), b1 = std::max(b1, q.y);
            if (r.x0 < a1 - 1e-6 && a0 < r.x1 - 1e-6 && r.y0 < b1 - 1e-6 && b0 < r.y1 - 1e-6)
                return false;
        }
        return true;
    };
    const int nh = g.irange(2, 4);
    std::vector<int> hallCells;
    std::vector<std::array<int, 2>> links; // corridor, hall
    R prev{0, 0, g.uni(8, 20), g.uni(8, 20)};
    hallCells.push_back(p.add(rect(prev.x0, prev.y0, prev.x1, prev.y1), Kind::Room));
    for (int k = 1; k < nh; ++k) {
        const double c = g.uni(1.5, 4), L = g.uni(3, 10), a = g.uni(8, 20), b = g.uni(8, 20);
        const bool right0 = g.chance(0.5);
        bool placed = false;
        for (int attempt = 0; attempt < 2 && !placed; ++attempt) {
            const bool right = attempt == 0 ? right0 : !right0;
            R corr{}, hall{}, side1{}, side2{};
            if (right) {
                const double yc = g.uni(prev.y0 + 0.5, prev.y1 - c - 0.5);
                corr = {prev.x1, yc, prev.x1 + L, yc + c};
                const double lo = std::max(prev.y0, yc + c + 0.5 - b);
                const double ny = g.uni(lo, yc - 0.5 > lo ? yc - 0.5 : lo);
                hall = {corr.x1, ny, corr.x1 + a, ny + b};
                const double dd = g.uni(3, 5);
                side1 = {corr.x0, yc - dd, corr.x1, yc};
                side2 = {corr.x0, yc + c, corr.x1, yc + c + dd};
            } else {
                const double xc = g.uni(prev.x0 + 0.5, prev.x1 - c - 0.5);
                corr = {xc, prev.y1, xc + c, prev.y1 + L};
                const double lo = std::max(prev.x0, xc + c + 0.5 - a);
                const double nx = g.uni(lo, xc - 0.5 > lo ? xc - 0.5 : lo);
                hall = {nx, corr.y1, nx + a, corr.y1 + b};
                const double dd = g.uni(3, 5);
                side1 = {xc - dd, corr.y0, xc, corr.y1};
                side2 = {xc + c, corr.y0, xc + c + dd, corr.y1};
            }
            if (!freeRect(corr) || !freeRect(hall))
                continue;
            const int ci = p.add(rect(corr.x0, corr.y0, corr.x1, corr.y1), Kind::Corridor);
            p.corridorWidths.push_back(c);
            links.push_back({ci, hallCells.back()});
            const int hi = p.add(rect(hall.x0, hall.y0, hall.x1, hall.y1), Kind::Room);
            links.push_back({ci, hi});
            hallCells.push_back(hi);
            if (L >= 3.5)
                for (R s : {side1, side2})
                    if (g.chance(0.5) && freeRect(s))
                        p.add(rect(s.x0, s.y0, s.x1, s.y1), Kind::Room);
            prev = hall;
            placed = true;
        }
        if (!placed)
            break;
    }
    p.extra["halls"] = static_cast<int>(hallCells.size());
    p.finalize();
    for (auto [ci, hi] : links) {
        const double r = g.uni();
        const double cw = p.sharedLen(ci, hi);
        if (r < 0.5)
            p.door(ci, hi, DoorType::Full, 0, g);
        else
            p.door(ci, hi, DoorType::Door, g.uni(std::min(1.2, cw - 0.5), std::min(2.0, cw - 0.4)), g);
    }
    p.assign({0.8, 1.6, 0.15, 0.1}, g);
    p.exteriorDoor(hallCells.front(), g.uni(1.0, 2.0), g);
    for (int h : hallCells) {
        const Cell &c = p.cells[static_cast<std::size_t>(h)];
        const V2 lo = c.poly[0], hi = c.poly[2];
        if (std::min(hi.x - lo.x, hi.y - lo.y) < 12 || !g.chance(0.6))
            continue;
        const double sp = g.uni(5, 7), s = g.uni(0.3, 0.5) / 2;
        for (double x = lo.x + g.uni(2.5, 4); x < hi.x - 2.5; x += sp)
            for (double y = lo.y + g.uni(2.5, 4); y < hi.y - 2.5; y += sp) {
                const Box b{{x, y}, {1, 0}, s, s};
                if (p.keepClear(b.grown(0.3)) && p.solidClear(b, 0.8)) {
                    p.addSolid(b);
                    ++p.pillars;
                }
            }
    }
}

// Shelves along walls, tables, small blobs; clear of doors, cracks and each other.
void furnish(Plan &p, Rng &g) {
    for (std::size_t ci = 0; ci < p.cells.size(); ++ci) {
        const Cell &c = p.cells[ci];
        if (c.kind != Kind::Room || !c.furnish)
            continue;
        const double A = area(c.poly);
        const int items = std::clamp(static_cast<int>(A / g.uni(6, 12)), 1, 16);
        // the longest edge gives the room's orientation
        V2 ax{1, 0};
        double longest = 0;
        for (std::size_t e = 0; e < c.poly.size(); ++e) {
            const V2 d = c.poly[(e + 1) % c.poly.size()] - c.poly[e];
            if (norm(d) > longest)
                longest = norm(d), ax = unit(d);
        }
        double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
        for (const V2 q : c.poly)
            x0 = std::min(x0, q.x), y0 = std::min(y0, q.y), x1 = std::max(x1, q.x), y1 = std::max(y1, q.y);
        for (int k = 0; k < items; ++k)
            for (int tries = 0; tries < 25; ++tries) {
                const double r = g.uni();
                if (r < 0.4) { // shelf flush against a wall
                    const int e = g.irange(0, static_cast<int>(c.poly.size()) - 1);
                    const V2 a = c.poly[static_cast<std::size_t>(e)],
                             b = c.poly[(static_cast<std::size_t>(e) + 1) % c.poly.size()];
                    const double L = norm(b - a);
                    if (L < 1.5)
                        continue;
                    const V2 u = unit(b - a);
                    V2 n = perp(u);
                    if (!inside(c.poly, (a + b) * 0.5 + n * 0.05))
                        n = n * -1.0;
                    const double len = std::min(4.0, g.uni(0.3, 0.7) * L), dep = g.uni(0.3, 0.6);
                    const double m = p.t + 0.3;
                    if (L - 2 * m < len)
                        continue;
                    const double s = g.uni(m + len / 2, L - m - len / 2);
                    const Box bx{a + u * s + n * (p.t / 2 + dep / 2), u, len / 2, dep / 2};
                    if (p.fits(c, bx, p.t / 2 + 0.3, e) && p.keepClear(bx) && p.solidClear(bx, 0.7)) {
                        p.addSolid(bx);
                        ++p.furniture;
                        break;
                    }
                } else if (r < 0.8) { // table
                    const Box bx{{g.uni(x0, x1), g.uni(y0, y1)},
                                 g.chance(0.8) ? ax : perp(ax),
                                 g.uni(0.4, 1.0),
                                 g.uni(0.3, 0.6)};
                    if (p.fits(c, bx, p.t / 2 + 0.7) && p.keepClear(bx) && p.solidClear(bx, 0.7)) {
                        p.addSolid(bx);
                        ++p.furniture;
                        break;
                    }
                } else { // blob: one or two discs
                    const V2 cen{g.uni(x0, x1), g.uni(y0, y1)};
                    const double rad = g.uni(0.15, 0.35);
                    const Box bx{cen, {1, 0}, rad * 1.6, rad * 1.6};
                    if (p.fits(c, bx, p.t / 2 + 0.5) && p.keepClear(bx) && p.solidClear(bx, 0.7)) {
                        p.solid.push_back(bx);
                        const int discs = g.irange(1, 2);
                        for (int dsc = 0; dsc < discs; ++dsc) {
                            const V2 dc = cen + V2{g.uni(-0.5, 0.5), g.uni(-0.5, 0.5)} * rad;
                            const double rr = dsc == 0 ? rad : rad * g.uni(0.5, 0.8);
                            Poly circ;
                            for (int q = 0; q < 16; ++q) {
                                const double an = q * std::numbers::pi / 8;
                                circ.push_back(dc + V2{std::cos(an), std::sin(an)} * rr);
                            }
                            p.obstacles.push_back({circ, false, {}, {}, 0});
                        }
                        ++p.furniture;
                        break;
                    }
                }
            }
    }
}

// Hairline cracks through walls between two different GT regions, away from doors and wall ends.
void addCracks(Plan &p, Rng &g) {
    std::vector<std::pair<int, int>> pairs;
    const int n = static_cast<int>(p.cells.size());
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j)
            if (p.cells[static_cast<std::size_t>(i)].region != p.cells[static_cast<std::size_t>(j)].region &&
                p.sharedLen(i, j) > 1.5)
                pairs.push_back({i, j});
    if (pairs.empty())
        return;
    const int want = g.irange(1, 4);
    for (int k = 0, tries = 0; k < want && tries < 40; ++tries) {
        const auto [i, j] = pairs[static_cast<std::size_t>(g.irange(0, static_cast<int>(pairs.size()) - 1))];
        const Seg s = *p.adj[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
        const double S = norm(s.b - s.a), m = p.margin() + 0.2;
        if (S < 2 * m + 0.3)
            continue;
        const double pos = g.uni(m, S - m), w = g.uni(0.02, 0.2);
        if (!p.freeInterval(s, pos - 0.3, pos + 0.3))
            continue;
        const V2 u = unit(s.b - s.a);
        const Box bx{s.a + u * pos, u, w / 2 + 0.1, 0.5};
        if (!p.solidClear(bx, 0.1) || !p.keepClear(bx))
            continue;
        p.cracks.push_back({s, pos, w});
        p.keep.push_back(bx);
        ++k;
    }
}

// Laser rays escaping through windows and exterior doors into the unknown outside.
void addRays(Plan &p, Rng &g) {
    std::vector<std::pair<Seg, V2>> out;
    for (int i = 0; i < static_cast<int>(p.cells.size()); ++i)
        for (const auto &e : p.outerEdges(i))
            out.push_back(e);
    if (out.empty())
        return;
    auto nearBuilding = [&](V2 q) {
        for (const Cell &c : p.cells)
            if (inside(c.poly, q) || distEdges(c.poly, q) < p.tOut + 0.1)
                return true;
        return false;
    };
    const int windows = g.irange(1, 4);
    for (int w = 0; w < windows; ++w) {
        V2 base, n;
        double hw = g.uni(0.3, 0.8);
        const Door *ext = nullptr;
        for (const Door &d : p.doors)
            if (d.type == DoorType::Exterior && g.chance(0.3))
                ext = &d;
        if (ext) {
            const V2 u = unit(ext->seg.b - ext->seg.a);
            base = ext->seg.a + u * ((ext->s0 + ext->s1) / 2);
            n = perp(u);
            if (p.inAny(base + n * 0.05))
                n = n * -1.0;
        } else {
            const auto &[s, nn] = out[static_cast<std::size_t>(g.irange(0, static_cast<int>(out.size()) - 1))];
            const double S = norm(s.b - s.a);
            hw = std::min(hw, (S - 0.8) / 2);
            base = s.a + unit(s.b - s.a) * g.uni(hw + 0.4, S - hw - 0.4);
            n = nn;
        }
        if (ext)
            hw = (ext->s1 - ext->s0) / 2;
        // a virtual scanner inside the room sees through a window (or the door) of half width hw
        const V2 scanner = base - n * g.uni(1.5, 4) + perp(n) * g.uni(-1.5, 1.5);
        const int fan = g.irange(2, 7);
        for (int r = 0; r < fan; ++r) {
            const V2 q = base + perp(n) * g.uni(-hw, hw);
            const V2 dir = unit(q - scanner);
            if (dot(dir, n) < 0.45)
                continue;
            const V2 p0 = q - dir * ((p.tOut / 2 + 0.03) / dot(dir, n));
            // the first metre leaves the own wall, then stop short of any cell
            double len = 1.0 + p.tOut / 2;
            const double maxLen = g.uni(2, 8);
            while (len < maxLen && !nearBuilding(p0 + dir * len))
                len += 0.05;
            if (len < 1.5)
                continue;
            p.rays.push_back({p0, p0 + dir * (len - 0.1), g.irange(1, 2)});
        }
    }
}

// ---------------------------------------------------------------- rasterisation

struct Raster {
    double res, cs, sn, ox, oy, margin;
    int W, H;
    cv::Point2d px(V2 p) const {
        const double x = p.x * cs - p.y * sn, y = p.x * sn + p.y * cs;
        return {(x - ox) / res, (y - oy) / res};
    }
    std::vector<cv::Point> pts(const Poly &p) const {
        std::vector<cv::Point> out;
        for (const V2 q : p) {
            const cv::Point2d c = px(q);
            out.push_back(
                {static_cast<int>(std::lround((c.x - 0.5) * 256)), static_cast<int>(std::lround((c.y - 0.5) * 256))});
        }
        return out;
    }
    void fill(cv::Mat &m, const Poly &p, double value) const {
        const std::vector<std::vector<cv::Point>> v{pts(p)};
        cv::fillPoly(m, v, cv::Scalar(value), cv::LINE_8, 8);
    }
    Poly band(V2 a, V2 b, double halfLen0, double halfLen1, double hw) const {
        const V2 u = unit(b - a), n = perp(u);
        return {a - u * halfLen0 + n * hw, b + u * halfLen1 + n * hw, b + u * halfLen1 - n * hw,
                a - u * halfLen0 - n * hw};
    }
};

template <class F> void forNeighbours8(int W, int H, int x, int y, F f) {
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
            if ((dx || dy) && x + dx >= 0 && y + dy >= 0 && x + dx < W && y + dy < H)
                f(x + dx, y + dy);
}

} // namespace

GeneratedMap generate(std::uint64_t seed, int index, const std::string &familyIn, double max_mp) {
    if (!(max_mp > 0))
        throw std::invalid_argument("--max-mp must be > 0");
    const auto &fams = families();
    const std::string family = familyIn.empty() ? fams[static_cast<std::size_t>(index) % fams.size()] : familyIn;
    if (std::find(fams.begin(), fams.end(), family) == fams.end())
        throw std::invalid_argument("unknown family '" + family + "'");

    Rng g = stream(seed, index, 1), f = stream(seed, index, 2), nz = stream(seed, index, 3);
    Plan p;
    p.t = g.uni(0.1, 0.3);
    p.tOut = std::min(0.3, p.t + g.uni(0, 0.1));
    const bool rotated = f.chance(0.35);
    const double theta = rotated ? f.uni(0, 360) : (f.chance(0.2) ? 90.0 * f.irange(1, 3) : 0.0);
    const bool noise = f.chance(0.45), cracksOn = f.chance(0.35), raysOn = f.chance(0.45), furnOn = f.chance(0.75);
    static const double kRes[] = {0.02, 0.025, 0.03, 0.04, 0.05, 0.05, 0.05, 0.07, 0.1};
    const int resPick = f.irange(0, 8);

    if (family == "office_ring")
        officeRing(p, g);
    else if (family == "office_branch")
        officeBranch(p, g);
    else if (family == "diagonal")
        diagonal(p, g);
    else if (family == "open_plan")
        openPlan(p, g);
    else if (family == "hospital")
        hospital(p, g);
    else if (family == "warehouse")
        warehouse(p, g);
    else if (family == "cubicles")
        cubicles(p, g);
    else
        halls(p, g);
    if (cracksOn)
        addCracks(p, g);
    if (furnOn)
        furnish(p, g);
    if (raysOn)
        addRays(p, g);

    // ---- frame, resolution, size
    Raster rs{};
    const double th = theta * std::numbers::pi / 180;
    rs.cs = std::cos(th);
    rs.sn = std::sin(th);
    double bx0 = 1e18, by0 = 1e18, bx1 = -1e18, by1 = -1e18;
    for (const Cell &c : p.cells)
        for (const V2 q : c.poly) {
            const double x = q.x * rs.cs - q.y * rs.sn, y = q.x * rs.sn + q.y * rs.cs;
            bx0 = std::min(bx0, x), by0 = std::min(by0, y), bx1 = std::max(bx1, x), by1 = std::max(by1, y);
        }
    rs.margin = (raysOn ? 3.0 : 1.0) + p.tOut;
    const double Wm = bx1 - bx0 + 2 * rs.margin, Hm = by1 - by0 + 2 * rs.margin;
    auto fitsMp = [&](double r) { return std::ceil(Wm / r) * std::ceil(Hm / r) <= max_mp * 1e6; };
    double res = kRes[resPick];
    for (double r : kRes)
        if (r >= res && !fitsMp(res))
            res = r;
    if (!fitsMp(res)) {
        res = std::ceil(std::sqrt(Wm * Hm / (max_mp * 1e6)) * 1000) / 1000;
        while (!fitsMp(res))
            res = std::round(res * 1000 + 1) / 1000;
    }
    rs.res = res;
    rs.W = static_cast<int>(std::ceil(Wm / res));
    rs.H = static_cast<int>(std::ceil(Hm / res));
    rs.ox = bx0 - rs.margin;
    rs.oy = by0 - rs.margin;
    const int W = rs.W, H = rs.H;
    const double tw = std::max(p.t, 2.2 * res), twOut = std::max(p.tOut, 2.2 * res), twMax = std::max(tw, twOut);

    cv::Mat pgm(H, W, CV_8U, cv::Scalar(kUnknown));
    cv::Mat lab(H, W, CV_32S, cv::Scalar(0));
    cv::Mat protect(H, W, CV_8U, cv::Scalar(0));
    for (const Cell &c : p.cells) {
        rs.fill(pgm, c.poly, kFree);
        rs.fill(lab, c.poly, c.region + 1);
    }
    for (const Cell &c : p.cells)
        for (std::size_t e = 0; e < c.poly.size(); ++e) {
            const V2 a = c.poly[e], b = c.poly[(e + 1) % c.poly.size()];
            if (norm(b - a) < 1e-9)
                continue;
            const V2 n = perp(unit(b - a)), mid = (a + b) * 0.5;
            const bool outer = !p.inAny(mid + n * 0.05) || !p.inAny(mid - n * 0.05);
            const double h = (outer ? twOut : tw) / 2;
            rs.fill(pgm, rs.band(a, b, h, h, h), kOcc);
        }
    nlohmann::json doorWidths = nlohmann::json::array(), openWidths = doorWidths, fullWidths = doorWidths;
    int openSides = 0, fullDoors = 0, neighbourDoors = 0, exteriorDoors = 0, junctions = 0;
    for (const Door &d : p.doors) {
        const double S = norm(d.seg.b - d.seg.a);
        const V2 u = unit(d.seg.b - d.seg.a);
        // keep the cut off every wall meeting an end of the segment, also where it meets at a slant
        const double h = twMax / 2, depth = twMax / 2 + 2 * res;
        auto clearance = [&](V2 e) {
            double need = h;
            for (const Cell &c : p.cells)
                for (std::size_t k = 0; k < c.poly.size(); ++k) {
                    const V2 a = c.poly[k], b = c.poly[(k + 1) % c.poly.size()];
                    if (norm(b - a) < 1e-9 || distSeg(e, a, b) > 1e-6)
                        continue;
                    const double sn = std::abs(cross(u, unit(b - a))), cs = std::abs(dot(u, unit(b - a)));
                    if (sn > 1e-6)
                        need = std::max(need, (h + depth * cs) / sn);
                }
            return need;
        };
        const double s0 = std::max(d.s0, clearance(d.seg.a) + 0.6 * res);
        const double s1 = std::min(d.s1, S - clearance(d.seg.b) - 0.6 * res);
        if (s1 - s0 < 2 * res)
            continue;
        const V2 a = d.seg.a + u * s0, b = d.seg.a + u * s1;
        rs.fill(pgm, rs.band(a, b, 0, 0, depth), kFree);
        rs.fill(protect, rs.band(a, b, 3 * res, 3 * res, twMax / 2 + 0.3), 1);
        switch (d.type) {
        case DoorType::Junction:
            ++junctions;
            break;
        case DoorType::OpenSide:
            ++openSides;
            break;
        case DoorType::Full:
            ++fullDoors;
            break;
        case DoorType::Neighbour:
            ++neighbourDoors;
            break;
        case DoorType::Exterior:
            ++exteriorDoors;
            break;
        case DoorType::Door:
            break;
        }
        const double wr = std::round((s1 - s0) * 1000) / 1000;
        if (d.type == DoorType::OpenSide)
            openWidths.push_back(wr);
        else if (d.type == DoorType::Full)
            fullWidths.push_back(wr);
        else if (d.type != DoorType::Junction)
            doorWidths.push_back(wr);
    }
    for (const Obstacle &o : p.obstacles) {
        if (o.thin) {
            const double h = std::max(o.thick, 2.2 * res) / 2;
            rs.fill(pgm, rs.band(o.a, o.b, h, h, h), kOcc);
        } else {
            rs.fill(pgm, o.poly, kOcc);
        }
    }
    for (const Crack &c : p.cracks) {
        const V2 u = unit(c.seg.b - c.seg.a), m = c.seg.a + u * c.s;
        rs.fill(protect, rs.band(m - u * 0.2, m + u * 0.2, 0, 0, twMax / 2 + 0.2), 1);
    }

    // Pairs of GT regions whose free cells touch (8-neighbours): only doors may join rooms, never walls or noise.
    auto touchingPairs = [&]() {
        std::set<std::pair<int, int>> ps;
        for (int y = 0; y + 1 < H; ++y)
            for (int x = 1; x + 1 < W; ++x) {
                const int l = lab.at<int>(y, x);
                if (!l || pgm.at<std::uint8_t>(y, x) != kFree)
                    continue;
                for (auto [dx, dy] : {std::pair{1, 0}, std::pair{-1, 1}, std::pair{0, 1}, std::pair{1, 1}}) {
                    const int m = lab.at<int>(y + dy, x + dx);
                    if (m && m != l && pgm.at<std::uint8_t>(y + dy, x + dx) == kFree)
                        ps.insert({std::min(l, m), std::max(l, m)});
                }
            }
        return ps;
    };
    const auto planned = touchingPairs();
    int sealed = 0;
    {
        std::vector<int> comp(p.cells.size());
        for (std::size_t i = 0; i < comp.size(); ++i)
            comp[i] = static_cast<int>(i);
        std::function<int(int)> find = [&](int x) {
            return comp[static_cast<std::size_t>(x)] == x
                       ? x
                       : comp[static_cast<std::size_t>(x)] = find(comp[static_cast<std::size_t>(x)]);
        };
        for (const Door &d : p.doors)
            if (d.cb >= 0)
                comp[static_cast<std::size_t>(find(d.ca))] = find(d.cb);
        std::set<int> parts;
        for (std::size_t i = 0; i < comp.size(); ++i)
            parts.insert(find(static_cast<int>(i)));
        sealed = static_cast<int>(parts.size()) - 1;
    }
    int unplanned = 0;
    {
        std::set<std::pair<int, int>> doorPairs;
        for (const Door &d : p.doors)
            if (d.cb >= 0) {
                const int ra = p.cells[static_cast<std::size_t>(d.ca)].region + 1;
                const int rb = p.cells[static_cast<std::size_t>(d.cb)].region + 1;
                doorPairs.insert({std::min(ra, rb), std::max(ra, rb)});
            }
        for (const auto &pr : planned)
            unplanned += !doorPairs.count(pr);
    }

    // ---- laser noise
    int specks = 0, patches = 0;
    bool jagged = false;
    if (noise) {
        jagged = nz.chance(0.7);
        const bool doSpecks = nz.chance(0.7), doPatches = nz.chance(0.6) || (!jagged && !doSpecks);
        auto at = [&](int x, int y) -> std::uint8_t & { return pgm.at<std::uint8_t>(y, x); };
        auto isOcc = [&](const cv::Mat &m, int x, int y) {
            return x >= 0 && y >= 0 && x < W && y < H && m.at<std::uint8_t>(y, x) == kOcc;
        };
        // a dent must not bring two rooms' free space together: no free cell of another label within 3 px
        auto otherRoomNear = [&](const cv::Mat &snap, int x, int y) {
            const int l = lab.at<int>(y, x);
            for (int yy = std::max(0, y - 3); yy <= std::min(H - 1, y + 3); ++yy)
                for (int xx = std::max(0, x - 3); xx <= std::min(W - 1, x + 3); ++xx)
                    if (snap.at<std::uint8_t>(yy, xx) == kFree && lab.at<int>(yy, xx) != l)
                        return true;
            return false;
        };
        if (jagged) {
            const int passes = nz.irange(1, 2);
            const double bump = nz.uni(0.08, 0.3), dent = nz.uni(0.05, 0.25);
            for (int pass = 0; pass < passes; ++pass) {
                const cv::Mat snap = pgm.clone();
                static const int dx4[] = {1, -1, 0, 0}, dy4[] = {0, 0, 1, -1};
                for (int y = 1; y < H - 1; ++y)
                    for (int x = 1; x < W - 1; ++x) {
                        if (protect.at<std::uint8_t>(y, x))
                            continue;
                        const std::uint8_t v = snap.at<std::uint8_t>(y, x);
                        if (v == kFree) {
                            bool occN = false;
                            for (int k = 0; k < 4; ++k)
                                occN = occN || snap.at<std::uint8_t>(y + dy4[k], x + dx4[k]) == kOcc;
                            if (occN && nz.chance(bump))
                                at(x, y) = kOcc;
                        } else if (v == kOcc) {
                            for (int k = 0; k < 4; ++k) {
                                const int fx = x - dx4[k], fy = y - dy4[k]; // free side
                                if (snap.at<std::uint8_t>(fy, fx) != kFree)
                                    continue;
                                const int px1 = dy4[k], py1 = dx4[k];
                                if (isOcc(snap, x + dx4[k], y + dy4[k]) &&
                                    isOcc(snap, x + 2 * dx4[k], y + 2 * dy4[k]) &&
                                    isOcc(snap, x + dx4[k] + px1, y + dy4[k] + py1) &&
                                    isOcc(snap, x + dx4[k] - px1, y + dy4[k] - py1) && nz.chance(dent) &&
                                    !otherRoomNear(snap, x, y))
                                    at(x, y) = kFree;
                                break;
                            }
                        }
                    }
            }
        }
        long freeCells = cv::countNonZero(pgm == kFree);
        if (doSpecks) {
            const int want = std::max(5, static_cast<int>(freeCells * res * res * nz.uni(0.03, 0.25)));
            for (int k = 0, tries = 0; k < want && tries < want * 20; ++tries) {
                const int x = nz.irange(1, W - 3), y = nz.irange(1, H - 3);
                if (at(x, y) != kFree || protect.at<std::uint8_t>(y, x))
                    continue;
                const int sz = nz.chance(0.7) ? 1 : 2;
                for (int yy = y; yy < y + sz; ++yy)
                    for (int xx = x; xx < x + sz; ++xx)
                        if (at(xx, yy) == kFree)
                            at(xx, yy) = kOcc;
                ++specks;
                ++k;
            }
        }
        if (doPatches) {
            const int want = nz.irange(5, 30);
            for (int k = 0, tries = 0; k < want && tries < 20000; ++tries) {
                const int x = nz.irange(1, W - 2), y = nz.irange(1, H - 2);
                if (at(x, y) != kOcc || protect.at<std::uint8_t>(y, x))
                    continue;
                bool face = false;
                forNeighbours8(W, H, x, y, [&](int xx, int yy) { face = face || at(xx, yy) == kFree; });
                if (!face)
                    continue;
                const double rad = nz.uni(0.08, 0.4) / res, rx = rad * nz.uni(0.6, 1.6);
                const int R = static_cast<int>(std::ceil(std::max(rad, rx)));
                for (int yy = std::max(0, y - R); yy <= std::min(H - 1, y + R); ++yy)
                    for (int xx = std::max(0, x - R); xx <= std::min(W - 1, x + R); ++xx) {
                        const double q = (xx - x) * (xx - x) / (rx * rx) + (yy - y) * (yy - y) / (rad * rad);
                        if (protect.at<std::uint8_t>(yy, xx))
                            continue;
                        std::uint8_t &v = at(xx, yy);
                        if (v == kOcc && q <= 1.0)
                            v = kUnknown;
                        else if (v == kFree && q <= 0.2)
                            v = kUnknown;
                    }
                ++patches;
                ++k;
            }
        }
    }

    for (const auto &pr : touchingPairs())
        unplanned += !planned.count(pr);

    // ---- cracks and rays: free cells that belong to no room
    cv::Mat cut(H, W, CV_8U, cv::Scalar(0));
    nlohmann::json cracks = nlohmann::json::array();
    const double minCrack = (std::fmod(theta, 90.0) == 0.0 ? 1.0 : 1.6) * res;
    for (const Crack &c : p.cracks) {
        const V2 u = unit(c.seg.b - c.seg.a), m = c.seg.a + u * c.s;
        const double w = std::max(c.w, minCrack);
        rs.fill(cut, rs.band(m - u * (w / 2), m + u * (w / 2), 0, 0, twMax / 2 + 2 * res), 1);
        const cv::Point2d q = rs.px(m);
        cracks.push_back({{"point_px", {static_cast<int>(std::floor(q.x)), static_cast<int>(std::floor(q.y))}},
                          {"width_m", std::round(c.w * 1000) / 1000},
                          {"drawn_width_m", std::round(w * 1000) / 1000}});
    }
    for (const Ray &r : p.rays) {
        const cv::Point2d a = rs.px(r.p0), b = rs.px(r.p1);
        cv::line(cut,
                 {static_cast<int>(std::lround((a.x - 0.5) * 256)), static_cast<int>(std::lround((a.y - 0.5) * 256))},
                 {static_cast<int>(std::lround((b.x - 0.5) * 256)), static_cast<int>(std::lround((b.y - 0.5) * 256))},
                 cv::Scalar(1), r.thick, cv::LINE_8, 8);
    }
    pgm.setTo(kFree, cut);
    lab.setTo(0, cut);
    // a crack cell must always be free: re-check its centre pixel after noise
    for (auto &c : cracks) {
        const int x = c["point_px"][0], y = c["point_px"][1];
        if (x >= 0 && y >= 0 && x < W && y < H)
            pgm.at<std::uint8_t>(y, x) = kFree, lab.at<int>(y, x) = 0;
    }

    // ---- ground truth: free cells of a region not touching another region; one component per region
    cv::Mat white(H, W, CV_8U, cv::Scalar(0));
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const int l = lab.at<int>(y, x);
            if (l == 0 || pgm.at<std::uint8_t>(y, x) != kFree)
                continue;
            bool ok = true;
            forNeighbours8(W, H, x, y, [&](int xx, int yy) {
                const int m = lab.at<int>(yy, xx);
                ok = ok && (m == 0 || m == l);
            });
            if (ok)
                white.at<std::uint8_t>(y, x) = 255;
        }
    cv::Mat comp, stats, cents;
    const int nComp = cv::connectedComponentsWithStats(white, comp, stats, cents, 8, CV_32S);
    std::vector<int> compRegion(static_cast<std::size_t>(nComp), -1);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const int k = comp.at<int>(y, x);
            if (k > 0 && compRegion[static_cast<std::size_t>(k)] < 0)
                compRegion[static_cast<std::size_t>(k)] = lab.at<int>(y, x) - 1;
        }
    const int minPx = std::max(101, static_cast<int>(0.5 / (res * res)));
    std::vector<int> best(static_cast<std::size_t>(p.regions), -1);
    for (int k = 1; k < nComp; ++k) {
        const int r = compRegion[static_cast<std::size_t>(k)];
        const int a = stats.at<int>(k, cv::CC_STAT_AREA);
        if (a >= minPx && (best[static_cast<std::size_t>(r)] < 0 ||
                           a > stats.at<int>(best[static_cast<std::size_t>(r)], cv::CC_STAT_AREA)))
            best[static_cast<std::size_t>(r)] = k;
    }
    std::vector<char> keepComp(static_cast<std::size_t>(nComp), 0);
    for (int b : best)
        if (b > 0)
            keepComp[static_cast<std::size_t>(b)] = 1;
    cv::Mat gt(H, W, CV_8U, cv::Scalar(0));
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            if (keepComp[static_cast<std::size_t>(comp.at<int>(y, x))])
                gt.at<std::uint8_t>(y, x) = 255;
    cv::Mat dist;
    cv::distanceTransform(gt, dist, cv::DIST_L2, cv::DIST_MASK_5);
    std::vector<float> bestD(static_cast<std::size_t>(nComp), -1.f);
    std::vector<cv::Point> bestP(static_cast<std::size_t>(nComp));
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const int k = comp.at<int>(y, x);
            if (keepComp[static_cast<std::size_t>(k)] && dist.at<float>(y, x) > bestD[static_cast<std::size_t>(k)]) {
                bestD[static_cast<std::size_t>(k)] = dist.at<float>(y, x);
                bestP[static_cast<std::size_t>(k)] = {x, y};
            }
        }
    std::vector<Kind> regionKind(static_cast<std::size_t>(p.regions), Kind::Room);
    for (const Cell &c : p.cells)
        regionKind[static_cast<std::size_t>(c.region)] = c.kind;

    GeneratedMap out;
    out.family = family;
    out.resolution = res;
    char nm[128];
    std::snprintf(nm, sizeof nm, "gen_s%llu_%04d_%s", static_cast<unsigned long long>(seed), index, family.c_str());
    out.name = nm;
    nlohmann::json rooms = nlohmann::json::array();
    int id = 0;
    double minSide = 1e9, maxSide = 0;
    for (int r = 0; r < p.regions; ++r) {
        const int k = best[static_cast<std::size_t>(r)];
        if (k <= 0)
            continue;
        const int a = stats.at<int>(k, cv::CC_STAT_AREA);
        rooms.push_back({{"id", ++id},
                         {"kind", regionKind[static_cast<std::size_t>(r)] == Kind::Corridor ? "corridor" : "room"},
                         {"point_px", {bestP[static_cast<std::size_t>(k)].x, bestP[static_cast<std::size_t>(k)].y}},
                         {"area_m2", std::round(a * res * res * 1000) / 1000}});
    }
    for (const Cell &c : p.cells) {
        if (c.kind != Kind::Room || c.poly.size() != 4 ||
            std::abs(dot(c.poly[1] - c.poly[0], c.poly[2] - c.poly[1])) > 1e-9 ||
            std::abs(dot(c.poly[2] - c.poly[1], c.poly[3] - c.poly[2])) > 1e-9)
            continue; // rectangles only
        const double w = norm(c.poly[1] - c.poly[0]), h = norm(c.poly[2] - c.poly[1]);
        minSide = std::min({minSide, w, h});
        maxSide = std::max({maxSide, w, h});
    }
    nlohmann::json cw = nlohmann::json::array();
    for (double c : p.corridorWidths)
        cw.push_back(std::round(c * 1000) / 1000);
    nlohmann::json feat = {
        {"rotation_deg", std::round(theta * 1000) / 1000},
        {"wall_thickness_m", std::round(tw * 1000) / 1000},
        {"outer_wall_thickness_m", std::round(twOut * 1000) / 1000},
        {"door_widths_m", doorWidths},
        {"open_side_widths_m", openWidths},
        {"full_width_door_widths_m", fullWidths},
        {"open_sides", openSides},
        {"full_width_doors", fullDoors},
        {"neighbour_doors", neighbourDoors},
        {"exterior_doors", exteriorDoors},
        {"corridor_junctions", junctions},
        {"corridor_widths_m", cw},
        {"cracks", cracks},
        {"rays", static_cast<int>(p.rays.size())},
        {"noise", {{"jagged", jagged}, {"specks", specks}, {"unknown_patches", patches}}},
        {"furniture", p.furniture},
        {"racks", p.racks},
        {"partitions", p.partitions},
        {"pillars", p.pillars},
        {"rect_room_side_m", {std::round(minSide * 1000) / 1000, std::round(maxSide * 1000) / 1000}},
        {"layout", p.extra},
    };
    out.meta = {{"format", "areagraph-floorgen"},
                {"version", 1},
                {"seed", seed},
                {"index", index},
                {"family", family},
                {"resolution", res},
                {"width", W},
                {"height", H},
                {"rooms", rooms},
                {"features", feat},
                {"checks", {{"unplanned_room_contacts", unplanned}, {"disconnected_parts", sealed}}}};
    out.rooms = id;
    out.pgm = pgm;
    out.gt = gt;
    return out;
}

std::string pgmBytes(const cv::Mat &pgm) {
    std::string s = "P5\n" + std::to_string(pgm.cols) + " " + std::to_string(pgm.rows) + "\n255\n";
    for (int y = 0; y < pgm.rows; ++y)
        s.append(reinterpret_cast<const char *>(pgm.ptr<std::uint8_t>(y)), static_cast<std::size_t>(pgm.cols));
    return s;
}

std::string yamlText(const GeneratedMap &m) {
    std::ostringstream o;
    char r[32];
    std::snprintf(r, sizeof r, "%.6g", m.resolution);
    o << "image: " << m.name << ".pgm\nresolution: " << r
      << "\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n";
    return o.str();
}

void write(const GeneratedMap &m, const std::filesystem::path &dir) {
    auto put = [&](const std::string &file, const std::string &bytes) {
        std::ofstream f(dir / file, std::ios::binary);
        f << bytes;
        if (!f)
            throw std::runtime_error("cannot write " + (dir / file).string());
    };
    put(m.name + ".pgm", pgmBytes(m.pgm));
    put(m.name + ".yaml", yamlText(m));
    put(m.name + "_gt.json", m.meta.dump(1) + "\n");
    if (!cv::imwrite((dir / (m.name + "_gt.png")).string(), m.gt))
        throw std::runtime_error("cannot write " + (dir / (m.name + "_gt.png")).string());
}

} // namespace floorgen
