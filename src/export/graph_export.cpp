#include "ag/export/graph_export.hpp"

#include "ag/errors.hpp"
#include "geom.hpp"

#include <map>
#include <pugixml.hpp>
#include <sstream>

namespace ag {

namespace {

using exportdetail::numText;
using exportdetail::roundM;
using exportdetail::signedArea;

/// Centroid of a ring times its signed area (accumulated per polygon, shoelace form).
Point2 ringMoment(const Ring &r, double &areaOut) {
    double a = 0.0;
    double cx = 0.0;
    double cy = 0.0;
    for (size_t i = 0, n = r.size(); i < n; ++i) {
        const Point2 &p = r[i];
        const Point2 &q = r[(i + 1) % n];
        const double c = p.x * q.y - q.x * p.y;
        a += c;
        cx += (p.x + q.x) * c;
        cy += (p.y + q.y) * c;
    }
    areaOut = 0.5 * a;
    return {cx / 6.0, cy / 6.0};
}

/// "a3", "p7": built by appending, because `"a" + std::to_string(id)` trips GCC 12's false -Wrestrict (PR 105329).
std::string vertexKey(char prefix, int32_t id) {
    std::string s(1, prefix);
    s += std::to_string(id);
    return s;
}

std::string typeName(const GraphValue &v) {
    switch (v.index()) {
    case 0:
        return "long";
    case 1:
        return "double";
    default:
        return "string";
    }
}

std::string valueText(const GraphValue &v) {
    if (const auto *i = std::get_if<int64_t>(&v)) {
        return std::to_string(*i);
    }
    if (const auto *d = std::get_if<double>(&v)) {
        return numText(*d);
    }
    return std::get<std::string>(v);
}

/// Dot ID quoting (Graphviz language: a double-quoted string with \" escaped).
std::string dotQuote(const std::string &s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') {
            out += '\\';
        }
        out += c == '\n' ? ' ' : c;
    }
    return out + "\"";
}

std::string dotAttrs(const std::vector<GraphAttr> &attrs, const std::vector<GraphAttr> &extra) {
    std::string out;
    for (const auto *list : {&attrs, &extra}) {
        for (const GraphAttr &a : *list) {
            out += (out.empty() ? "" : ", ") + a.name + "=" + dotQuote(valueText(a.value));
        }
    }
    return out;
}

const GraphValue *findAttr(const std::vector<GraphAttr> &attrs, const std::string &name) {
    for (const GraphAttr &a : attrs) {
        if (a.name == name) {
            return &a.value;
        }
    }
    return nullptr;
}

double asDouble(const GraphValue *v) {
    if (v == nullptr) {
        return 0.0;
    }
    if (const auto *i = std::get_if<int64_t>(v)) {
        return static_cast<double>(*i);
    }
    if (const auto *d = std::get_if<double>(v)) {
        return *d;
    }
    return 0.0;
}

} // namespace

Point2 areaCentroidPx(const Area &a) {
    double total = 0.0;
    double mx = 0.0;
    double my = 0.0;
    for (const Polygon &poly : a.polygons) {
        // Orientation of the input is not trusted: the outer ring adds |area|, holes subtract it.
        double ao = 0.0;
        Point2 mo = ringMoment(poly.outer, ao);
        const double so = ao < 0.0 ? -1.0 : 1.0;
        total += so * ao;
        mx += so * mo.x;
        my += so * mo.y;
        for (const Ring &h : poly.holes) {
            double ah = 0.0;
            Point2 mh = ringMoment(h, ah);
            const double sh = ah < 0.0 ? -1.0 : 1.0;
            total -= sh * ah;
            mx -= sh * mh.x;
            my -= sh * mh.y;
        }
    }
    if (!(total > 1e-9)) {
        return a.labelPoint;
    }
    return {mx / total, my / total};
}

ExportGraph areaGraphExport(const AreaGraph &g) {
    ExportGraph out;
    out.name = "area_graph";
    std::map<int32_t, Point2> centroidM;
    for (const Area &a : g.areas) {
        const Point2 c = g.meta.toWorld(areaCentroidPx(a));
        centroidM[a.id] = c;
        out.vertices.push_back({vertexKey('a', a.id),
                                {{"id", int64_t{a.id}},
                                 {"kind", std::string(areaKindName(a.kind))},
                                 {"area_m2", roundM(a.areaM2)},
                                 {"cells", int64_t{a.cells}},
                                 {"x", roundM(c.x)},
                                 {"y", roundM(c.y)}}});
    }
    for (const Passage &p : g.passages) {
        const auto ia = centroidM.find(p.areaA);
        const auto ib = centroidM.find(p.areaB);
        if (ia == centroidM.end() || ib == centroidM.end()) {
            throw InternalError("export: passage " + std::to_string(p.id) + " refers to a missing area");
        }
        const Point2 c = g.meta.toWorld(p.center);
        const double w = dist(ia->second, c) + dist(c, ib->second);
        out.edges.push_back({vertexKey('a', p.areaA),
                             vertexKey('a', p.areaB),
                             {{"passage", int64_t{p.id}},
                              {"kind", std::string(passageKindName(p.kind))},
                              {"weight", roundM(w)},
                              {"width_m", roundM(p.widthM)}}});
    }
    return out;
}

namespace {
/// A Passage Graph vertex's `kind`: "passage" (a door line) or "contact" (a piece of border without one).
const char *vertexKind(const Passage &p) {
    return p.kind == PassageKind::kContact ? "contact" : "passage";
}
} // namespace

ExportGraph passageGraphExport(const AreaGraph &g) {
    ExportGraph out;
    out.name = "passage_graph";
    out.attrs = {{"planner", std::string("euclidean")}, {"missing_pairs", int64_t{0}}};
    std::map<int32_t, Point2> centreM;
    for (const Passage &p : g.passages) {
        const Point2 c = g.meta.toWorld(p.center);
        centreM[p.id] = c;
        out.vertices.push_back({vertexKey('p', p.id),
                                {{"id", int64_t{p.id}},
                                 {"kind", std::string(vertexKind(p))},
                                 {"area_a", int64_t{p.areaA}},
                                 {"area_b", int64_t{p.areaB}},
                                 {"width_m", roundM(p.widthM)},
                                 {"x", roundM(c.x)},
                                 {"y", roundM(c.y)}}});
    }
    for (const Area &a : g.areas) {
        for (size_t i = 0; i < a.passages.size(); ++i) {
            for (size_t j = i + 1; j < a.passages.size(); ++j) {
                const auto pi = centreM.find(a.passages[i]);
                const auto pj = centreM.find(a.passages[j]);
                if (pi == centreM.end() || pj == centreM.end()) {
                    throw InternalError("export: area " + std::to_string(a.id) + " refers to a missing passage");
                }
                out.edges.push_back({vertexKey('p', a.passages[i]),
                                     vertexKey('p', a.passages[j]),
                                     {{"area", int64_t{a.id}}, {"weight", roundM(dist(pi->second, pj->second))}}});
            }
        }
    }
    return out;
}

ExportGraph passageGraphExport(const AreaGraph &g, const PassageGraph &pg) {
    if (pg.nodes.size() != g.passages.size()) {
        throw InternalError("export: the Passage Graph has " + std::to_string(pg.nodes.size()) + " vertices for " +
                            std::to_string(g.passages.size()) + " passages");
    }
    ExportGraph out;
    out.name = "passage_graph";
    out.attrs = {{"planner", std::string(plannerName(pg.kind))}, {"missing_pairs", int64_t{pg.missingPairs}}};
    std::vector<Point2> posM(pg.nodes.size());
    std::vector<std::string> keys(pg.nodes.size());
    for (size_t i = 0; i < pg.nodes.size(); ++i) {
        const PassageNode &n = pg.nodes[i];
        const Passage &p = g.passages[i];
        if (n.passage != p.id) {
            throw InternalError("export: Passage Graph vertex " + std::to_string(i) + " is passage " +
                                std::to_string(n.passage) + ", expected " + std::to_string(p.id));
        }
        // Every vertex is a passage of the Area Graph (node id = passage id), a door line or a contact.
        keys[i] = vertexKey('p', n.passage);
        posM[i] = g.meta.toWorld(n.p);
        ExportVertex v{keys[i],
                       {{"id", int64_t{n.passage}},
                        {"kind", std::string(vertexKind(p))},
                        {"area_a", int64_t{n.areaA}},
                        {"area_b", int64_t{n.areaB}},
                        {"width_m", roundM(p.widthM)}}};
        v.attrs.push_back({"x", roundM(posM[i].x)});
        v.attrs.push_back({"y", roundM(posM[i].y)});
        v.attrs.push_back({"placed", int64_t{n.cell >= 0 ? 1 : 0}});
        out.vertices.push_back(std::move(v));
    }
    for (const PassageEdge &e : pg.edges) {
        if (e.a < 0 || e.b < 0 || static_cast<size_t>(e.a) >= pg.nodes.size() ||
            static_cast<size_t>(e.b) >= pg.nodes.size()) {
            throw InternalError("export: Passage Graph edge refers to a missing vertex");
        }
        const auto na = static_cast<size_t>(e.a);
        const auto nb = static_cast<size_t>(e.b);
        out.edges.push_back({keys[na],
                             keys[nb],
                             {{"area", int64_t{e.area}},
                              {"weight", roundM(e.lengthM)},
                              {"euclid_m", roundM(dist(posM[na], posM[nb]))}}});
    }
    return out;
}

std::string graphMlText(const ExportGraph &g) {
    // Keys: one per (domain, attribute name), declared before the graph as GraphML requires.
    struct Key {
        std::string id;
        std::string type;
    };
    std::map<std::pair<std::string, std::string>, Key> keys;
    std::vector<std::pair<std::string, std::string>> keyOrder;
    auto declare = [&](const std::string &domain, const GraphAttr &a) {
        const auto k = std::make_pair(domain, a.name);
        const std::string type = typeName(a.value);
        auto it = keys.find(k);
        if (it == keys.end()) {
            keys[k] = {(domain == "node" ? "v_" : domain == "edge" ? "e_" : "g_") + a.name, type};
            keyOrder.push_back(k);
        } else if (it->second.type != type) {
            throw InternalError("export: graph " + g.name + ": attribute '" + a.name + "' has mixed types");
        }
    };
    for (const GraphAttr &a : g.attrs) {
        declare("graph", a);
    }
    for (const ExportVertex &v : g.vertices) {
        for (const GraphAttr &a : v.attrs) {
            declare("node", a);
        }
    }
    for (const ExportEdge &e : g.edges) {
        for (const GraphAttr &a : e.attrs) {
            declare("edge", a);
        }
    }

    pugi::xml_document doc;
    pugi::xml_node decl = doc.append_child(pugi::node_declaration);
    decl.append_attribute("version") = "1.0";
    decl.append_attribute("encoding") = "UTF-8";
    pugi::xml_node root = doc.append_child("graphml");
    root.append_attribute("xmlns") = "http://graphml.graphdrawing.org/xmlns";
    root.append_attribute("xmlns:xsi") = "http://www.w3.org/2001/XMLSchema-instance";
    root.append_attribute("xsi:schemaLocation") =
        "http://graphml.graphdrawing.org/xmlns http://graphml.graphdrawing.org/xmlns/1.0/graphml.xsd";
    for (const auto &k : keyOrder) {
        const Key &key = keys[k];
        pugi::xml_node kn = root.append_child("key");
        kn.append_attribute("id") = key.id.c_str();
        kn.append_attribute("for") = k.first.c_str();
        kn.append_attribute("attr.name") = k.second.c_str();
        kn.append_attribute("attr.type") = key.type.c_str();
    }
    pugi::xml_node graph = root.append_child("graph");
    graph.append_attribute("id") = g.name.c_str();
    graph.append_attribute("edgedefault") = "undirected";
    auto addData = [&](pugi::xml_node parent, const std::string &domain, const GraphAttr &a) {
        pugi::xml_node d = parent.append_child("data");
        d.append_attribute("key") = keys[{domain, a.name}].id.c_str();
        d.text() = valueText(a.value).c_str();
    };
    for (const GraphAttr &a : g.attrs) {
        addData(graph, "graph", a);
    }
    for (const ExportVertex &v : g.vertices) {
        pugi::xml_node n = graph.append_child("node");
        n.append_attribute("id") = v.key.c_str();
        for (const GraphAttr &a : v.attrs) {
            addData(n, "node", a);
        }
    }
    for (size_t i = 0; i < g.edges.size(); ++i) {
        const ExportEdge &e = g.edges[i];
        pugi::xml_node n = graph.append_child("edge");
        n.append_attribute("id") = vertexKey('e', static_cast<int32_t>(i)).c_str();
        n.append_attribute("source") = e.source.c_str();
        n.append_attribute("target") = e.target.c_str();
        for (const GraphAttr &a : e.attrs) {
            addData(n, "edge", a);
        }
    }
    std::ostringstream os;
    doc.save(os, "  ", pugi::format_default | pugi::format_no_declaration, pugi::encoding_utf8);
    return os.str();
}

std::string dotText(const ExportGraph &g) {
    // Graphviz positions are in points; 1 m = 72 pt (one inch) keeps the map's proportions.
    constexpr double kPtPerM = 72.0;
    std::string out = "graph " + g.name + " {\n";
    out +=
        "  graph [" + dotAttrs({{"overlap", std::string("false")}, {"splines", std::string("true")}}, g.attrs) + "];\n";
    out += "  node [shape=ellipse, fontsize=10];\n";
    for (const ExportVertex &v : g.vertices) {
        const double x = asDouble(findAttr(v.attrs, "x")) * kPtPerM;
        const double y = asDouble(findAttr(v.attrs, "y")) * kPtPerM;
        const GraphValue *kind = findAttr(v.attrs, "kind");
        std::string label = v.key;
        if (kind != nullptr) {
            label += " " + valueText(*kind);
        }
        const std::vector<GraphAttr> extra = {{"label", label},
                                              {"pos", numText(roundM(x)) + "," + numText(roundM(y)) + "!"}};
        out += "  " + v.key + " [" + dotAttrs(v.attrs, extra) + "];\n";
    }
    for (const ExportEdge &e : g.edges) {
        const GraphValue *w = findAttr(e.attrs, "weight");
        std::vector<GraphAttr> extra;
        if (w != nullptr) {
            extra.push_back({"label", exportdetail::fixedText(asDouble(w), 2)});
            extra.push_back({"len", *w});
        }
        out += "  " + e.source + " -- " + e.target + " [" + dotAttrs(e.attrs, extra) + "];\n";
    }
    out += "}\n";
    return out;
}

} // namespace ag
