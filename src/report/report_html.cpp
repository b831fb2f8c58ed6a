// report.html: the per-run page, generated from areagraph.json (+ the figure files next to it).
#include "ag/errors.hpp"
#include "ag/fs_util.hpp"
#include "ag/params.hpp"
#include "ag/report/report.hpp"
#include "html_util.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

namespace ag::report {

namespace {

namespace fs = std::filesystem;
using detail::esc;
using detail::field;
using detail::num;
using detail::text;
using detail::urlPath;
using nlohmann::json;

double numOr(const json &v, double fallback) {
    return v.is_number() ? v.get<double>() : fallback;
}

// Layers shown when the page opens; the rest are one click away. Chosen so the first view reads like the
// paper's figure (map, areas, passages) instead of every debug layer at once.
const std::set<std::string> kDefaultOn = {"map",           "topology", "areas",  "errors", "passages",
                                          "passage-graph", "paths",    "labels", "legend", "scalebar"};

// Stage order of the pipeline (timings are stored as an object, which sorts keys alphabetically).
int stageRank(const std::string &stage) {
    static const std::vector<std::string> kOrder = {"load_map", "load",  "preprocess", "voronoi", "topology",
                                                    "prune",    "rooms", "alpha",      "areas",   "area_graph",
                                                    "labels",   "plan",  "render",     "figures", "export"};
    const auto it = std::find(kOrder.begin(), kOrder.end(), stage);
    return it == kOrder.end() ? static_cast<int>(kOrder.size()) : static_cast<int>(it - kOrder.begin());
}

std::string idList(const json &arr) {
    std::string s;
    if (arr.is_array()) {
        for (size_t i = 0; i < arr.size(); ++i) {
            s += (i ? ", " : "") + text(arr[i]);
        }
    }
    return s;
}

void row(std::ostringstream &o, const std::string &k, const std::string &v, bool numeric = false) {
    o << "<tr><th>" << esc(k) << "</th><td" << (numeric ? " class=\"n\"" : "") << ">" << esc(v) << "</td></tr>\n";
}

std::string metres(const json &v, int decimals, const std::string &unit) {
    return v.is_number() ? num(v.get<double>(), decimals) + " " + unit : "";
}

/// An <img> src: the file embedded as a data: URI when the run folder is known (and the file readable), else its
/// relative path.
std::string imageSrc(const FigureFiles &figs, const std::string &rel) {
    if (!figs.dir.empty()) {
        try {
            return detail::dataUri("image/png", readFile(figs.dir + "/" + rel));
        } catch (const Error &) {
            // Listed but gone: fall back to the link (the browser shows it missing).
        }
    }
    return urlPath(rel);
}

void figuresSection(std::ostringstream &o, const FigureFiles &figs) {
    o << "<h2 id=\"figures\">Figures</h2>\n";
    std::vector<std::pair<std::string, std::string>> links; // (label, file)
    for (const auto &[label, file] :
         std::vector<std::pair<std::string, std::string>>{{"figure.png", figs.figurePng},
                                                          {"figure.svg (Inkscape layers)", figs.figureSvg},
                                                          {"figure.pdf", figs.figurePdf},
                                                          {"overview.png", figs.overviewPng}}) {
        if (!file.empty()) {
            links.emplace_back(label, file);
        }
    }
    if (!links.empty()) {
        o << "<p>Open: ";
        for (size_t i = 0; i < links.size(); ++i) {
            o << (i ? " · " : "") << "<a href=\"" << urlPath(links[i].second) << "\">" << esc(links[i].first) << "</a>";
        }
        o << "</p>\n";
    }
    if (!figs.layers.empty()) {
        // Per-layer legends (legend/NAME.png) replace the legend layer's single image, so switching a layer off
        // also drops its legend entries; the `legend` box shows or hides them all.
        const bool perLayerLegend = !figs.legends.empty();
        auto shown = [&](const std::string &l) { return !(perLayerLegend && l == "legend"); };
        o << "<div class=\"layerbar\" id=\"layer-controls\"><b>Layers:</b>\n";
        for (const std::string &l : figs.layers) {
            o << "<label><input type=\"checkbox\" value=\"" << esc(l) << "\"" << (kDefaultOn.count(l) ? " checked" : "")
              << "> " << esc(l) << "</label>\n";
        }
        o << "<button type=\"button\" id=\"layers-all\">all</button><button type=\"button\" id=\"layers-none\">none"
             "</button><span class=\"zoom\"><b>Zoom:</b><button type=\"button\" id=\"zoom-in\" title=\"zoom in\">+"
             "</button><button type=\"button\" id=\"zoom-out\" title=\"zoom out\">&minus;</button><button "
             "type=\"button\" id=\"zoom-fit\">fit</button> <span class=\"muted\">wheel to zoom, drag to pan</span>"
             "</span></div>\n<div class=\"viewport\" id=\"viewport\"><div class=\"stack\" id=\"layer-stack\">\n";
        for (const std::string &l : figs.layers) {
            if (!shown(l)) {
                continue;
            }
            o << "<img id=\"L-" << esc(l) << "\" src=\"" << imageSrc(figs, "layers/" + l + ".png") << "\" alt=\"layer "
              << esc(l) << "\" draggable=\"false\"" << (kDefaultOn.count(l) ? "" : " style=\"visibility:hidden\"")
              << ">\n";
        }
        o << "</div></div>\n";
        if (perLayerLegend) {
            o << "<div class=\"legend\" id=\"legend\">\n";
            for (const std::string &l : figs.legends) {
                o << "<img id=\"G-" << esc(l) << "\" src=\"" << imageSrc(figs, "legend/" + l + ".png")
                  << "\" alt=\"legend of " << esc(l) << "\">\n";
            }
            o << "</div>\n";
        }
    } else if (!figs.figurePng.empty() || !figs.overviewPng.empty()) {
        const std::string f = figs.figurePng.empty() ? figs.overviewPng : figs.figurePng;
        o << "<p class=\"muted\">No per-layer images (layers/NAME.png) in this folder.</p>\n<a href=\"" << urlPath(f)
          << "\"><img class=\"fig\" src=\"" << imageSrc(figs, f) << "\" alt=\"figure\"></a>\n";
    } else {
        o << "<p class=\"muted\">No figures were written for this run.</p>\n";
    }
}

void mapSection(std::ostringstream &o, const json &doc) {
    const json &m = field(doc, "map");
    const json &c = field(doc, "counts");
    o << "<div><h3>Map</h3><table class=\"t\">\n";
    row(o, "name", text(field(m, "name")));
    row(o, "source",
        field(m, "source").is_string() && !field(m, "source").get<std::string>().empty()
            ? field(m, "source").get<std::string>()
            : "(embedded default map)");
    const double w = numOr(field(m, "width"), 0.0);
    const double h = numOr(field(m, "height"), 0.0);
    const double res = numOr(field(m, "resolution"), 0.0);
    row(o, "size", num(w, 0) + " × " + num(h, 0) + " cells (" + num(w * h / 1e6, 2) + " MP)");
    row(o, "resolution", num(res, 4) + " m/cell");
    row(o, "extent", num(w * res, 2) + " × " + num(h * res, 2) + " m");
    const json &org = field(m, "origin");
    if (org.is_array() && org.size() >= 2) {
        row(o, "origin",
            "(" + text(org[0]) + ", " + text(org[1]) + ") m" +
                (org.size() > 2 ? ", yaw " + text(org[2]) + " rad" : ""));
    }
    if (field(c, "free_cells").is_number()) {
        row(o, "free space",
            text(field(c, "free_cells")) + " cells (" + num(numOr(field(c, "free_cells"), 0.0) * res * res, 1) +
                " m²)");
    }
    o << "</table></div>\n";
}

void alphaSection(std::ostringstream &o, const json &doc) {
    const json &a = field(field(doc, "params"), "alpha");
    const double res = numOr(field(field(doc, "map"), "resolution"), 0.0);
    o << "<div><h3>α (room alpha shapes)</h3><table class=\"t\">\n";
    row(o, "R", metres(field(a, "radius_m"), 3, "m") + " = " + metres(field(a, "radius_px"), 2, "px"));
    row(o, "α = R²", metres(field(a, "alpha_px2"), 2, "px²"));
    row(o, "chosen by", text(field(a, "source")));
    row(o, "why", text(field(a, "reason")));
    const json &necks = field(a, "neck_clearances_px");
    if (necks.is_array() && !necks.empty()) {
        std::string s;
        for (size_t i = 0; i < necks.size() && i < 40; ++i) {
            s += (i ? ", " : "") + num(2.0 * numOr(necks[i], 0.0) * res, 2);
        }
        if (necks.size() > 40) {
            s += ", … (" + std::to_string(necks.size()) + " in all)";
        }
        row(o, "door-like necks (width, m)", s);
    }
    o << "</table></div>\n";
}

void countsSection(std::ostringstream &o, const json &doc) {
    const json &c = field(doc, "counts");
    o << "<div><h3>Counts</h3><table class=\"t\">\n<tr><th></th><th>before pruning</th><th>after pruning</th>"
         "<th>Topology Graph</th></tr>\n";
    o << "<tr><th>Voronoi vertices</th><td class=\"n\">" << text(field(c, "voronoi_raw_vertices"))
      << "</td><td class=\"n\">" << text(field(c, "voronoi_kept_vertices")) << "</td><td class=\"n\">"
      << text(field(c, "topology_vertices")) << "</td></tr>\n";
    o << "<tr><th>Voronoi edges</th><td class=\"n\">" << text(field(c, "voronoi_raw_edges")) << "</td><td class=\"n\">"
      << text(field(c, "voronoi_kept_edges")) << "</td><td class=\"n\">" << text(field(c, "topology_edges"))
      << "</td></tr>\n</table>\n<table class=\"t\">\n";
    const std::vector<std::pair<std::string, std::string>> keys = {{"voronoi_sites", "obstacle sites"},
                                                                   {"dead_ends_removed", "dead ends removed"},
                                                                   {"vertices_merged", "vertices merged"},
                                                                   {"specks_removed", "noise specks removed"},
                                                                   {"rooms", "alpha-shape rooms"},
                                                                   {"areas", "areas"},
                                                                   {"room_areas", "room areas"},
                                                                   {"corridor_areas", "corridor areas"},
                                                                   {"passages", "passages"}};
    std::set<std::string> shown = {"voronoi_raw_vertices", "voronoi_kept_vertices", "topology_vertices",
                                   "voronoi_raw_edges",    "voronoi_kept_edges",    "topology_edges",
                                   "free_cells",           "obstacle_cells",        "cells_cleared"};
    for (const auto &[k, label] : keys) {
        if (c.contains(k)) {
            row(o, label, text(c[k]), true);
            shown.insert(k);
        }
    }
    if (c.is_object()) {
        for (const auto &[k, v] : c.items()) {
            if (!shown.count(k)) {
                row(o, k, text(v), true);
            }
        }
    }
    o << "</table></div>\n";
}

void timingSection(std::ostringstream &o, const json &doc) {
    const json &t = field(doc, "timings");
    if (!t.is_object() || t.empty()) {
        return;
    }
    std::vector<std::pair<std::string, double>> stages;
    for (const auto &[k, v] : t.items()) {
        if (k != "total" && v.is_number()) {
            stages.emplace_back(k, v.get<double>());
        }
    }
    std::stable_sort(stages.begin(), stages.end(),
                     [](const auto &a, const auto &b) { return stageRank(a.first) < stageRank(b.first); });
    double total = numOr(field(t, "total"), 0.0);
    if (total <= 0.0) {
        for (const auto &s : stages) {
            total += s.second;
        }
    }
    o << "<div><h3>Stage timings</h3><table class=\"t\" id=\"timings\">\n<tr><th>stage</th><th>ms</th><th>share"
         "</th></tr>\n";
    for (const auto &[stage, ms] : stages) {
        const double share = total > 0.0 ? ms / total : 0.0;
        o << "<tr><td>" << esc(stage) << "</td><td class=\"n\">" << num(ms, 1) << "</td><td><span class=\"bar\" "
          << "style=\"width:" << num(std::clamp(share, 0.0, 1.0) * 160.0, 0) << "px\"></span> " << num(share * 100, 0)
          << " %</td></tr>\n";
    }
    o << "<tr><th>total</th><th class=\"n\">" << num(total, 1) << "</th><th></th></tr>\n</table></div>\n";
}

void scoresSection(std::ostringstream &o, const json &doc) {
    const json &s = field(doc, "scores");
    if (!s.is_object()) {
        return;
    }
    o << "<div><h3>Ground-truth scores</h3><table class=\"t\" id=\"scores\">\n<tr><th></th><th>recall</th>"
         "<th>precision</th></tr>\n";
    o << "<tr><th>per room</th><td class=\"n\">" << num(numOr(field(s, "recall_per_room"), NAN), 4)
      << "</td><td class=\"n\">" << num(numOr(field(s, "precision_per_room"), NAN), 4) << "</td></tr>\n";
    o << "<tr><th>pixel-weighted</th><td class=\"n\">" << num(numOr(field(s, "recall_pixel"), NAN), 4)
      << "</td><td class=\"n\">" << num(numOr(field(s, "precision_pixel"), NAN), 4) << "</td></tr>\n";
    const bool hasF1 = field(s, "room_f1").is_number();
    if (hasF1) {
        // One number for both sides: rooms and segments matched one to one (IoU > 0.5).
        o << "<tr><th>room F1</th><td class=\"n\" colspan=\"2\" id=\"room-f1\">"
          << num(numOr(field(s, "room_f1"), NAN), 4) << "</td></tr>\n";
    }
    o << "</table>\n";
    o << "<p class=\"muted\">" << text(field(s, "gt_rooms")) << " ground-truth rooms, " << text(field(s, "segments"))
      << " segments";
    if (hasF1) {
        o << ", " << text(field(s, "matched_rooms")) << " matched one to one (IoU &gt; 0.5)";
    }
    o << ".</p></div>\n";
}

// Where the segmentation is wrong (areagraph.json "room_errors", written by `run --gt`): one row per kept GT room,
// sortable by any column (the page's script); merged and split rooms are marked in the colours of the errors layer.
void roomErrorsSection(std::ostringstream &o, const json &doc) {
    const json &e = field(doc, "room_errors");
    const json &rooms = field(e, "rooms");
    if (!rooms.is_array()) {
        return;
    }
    o << "<h2 id=\"room-errors\">Ground-truth rooms (" << rooms.size() << ")</h2>\n<p>"
      << "<span class=\"key merged\"></span> " << text(field(e, "merged_rooms")) << " of " << rooms.size()
      << " rooms are merged with another room into one area, <span class=\"key split\"></span> "
      << text(field(e, "split_rooms")) << " are split over several areas, <span class=\"key outside\"></span> "
      << text(field(e, "outside_cells"))
      << " labelled cells lie in no ground-truth room (layer <code>errors</code>). Best area: the area "
         "overlapping the room most; recall, precision and IoU are of that pair. Click a column to sort.</p>\n";
    o << "<table class=\"t sortable\" id=\"room-error-table\">\n<thead><tr><th data-type=\"n\">room</th>"
         "<th data-type=\"n\">cells</th><th data-type=\"n\">best area</th><th data-type=\"n\">recall</th>"
         "<th data-type=\"n\">precision</th><th data-type=\"n\">IoU</th><th data-type=\"s\">merged with (rooms)"
         "</th><th data-type=\"s\">split into (areas)</th></tr></thead>\n<tbody>\n";
    for (const json &r : rooms) {
        const bool merged = field(r, "merged_with").is_array() && !field(r, "merged_with").empty();
        const bool split = field(r, "split_into").is_array() && !field(r, "split_into").empty();
        const double best = numOr(field(r, "best_area"), -1.0);
        o << "<tr class=\"" << (merged ? "merged" : "") << (merged && split ? " " : "") << (split ? "split" : "")
          << "\"><td class=\"n\">" << text(field(r, "room")) << "</td><td class=\"n\">" << text(field(r, "cells"))
          << "</td><td class=\"n\">" << (best >= 0 ? num(best, 0) : "") << "</td><td class=\"n\">"
          << num(numOr(field(r, "recall"), NAN), 3) << "</td><td class=\"n\">"
          << num(numOr(field(r, "precision"), NAN), 3) << "</td><td class=\"n\">" << num(numOr(field(r, "iou"), NAN), 3)
          << "</td><td>" << esc(idList(field(r, "merged_with"))) << "</td><td>" << esc(idList(field(r, "split_into")))
          << "</td></tr>\n";
    }
    o << "</tbody></table>\n";
}

// Plans are added to the document by the planning step; their exact shape belongs to that step, so they are
// shown generically: an array of objects becomes a table of its scalar fields.
void objectTable(std::ostringstream &o, const json &arr) {
    std::vector<std::string> cols;
    for (const json &r : arr) {
        if (!r.is_object()) {
            continue;
        }
        for (const auto &[k, v] : r.items()) {
            if ((v.is_primitive() ||
                 (v.is_array() && v.size() <= 8 &&
                  std::all_of(v.begin(), v.end(), [](const json &e) { return e.is_primitive(); }))) &&
                std::find(cols.begin(), cols.end(), k) == cols.end()) {
                cols.push_back(k);
            }
        }
    }
    // Identifying columns first (keys are stored sorted, which would put "name" in the middle).
    std::stable_partition(cols.begin(), cols.end(), [](const std::string &c) { return c.empty() || c == "name"; });
    o << "<table class=\"t\">\n<tr>";
    for (const std::string &c : cols) {
        o << "<th>" << esc(c) << "</th>";
    }
    o << "</tr>\n";
    for (const json &r : arr) {
        o << "<tr>";
        for (const std::string &c : cols) {
            const json &v = field(r, c);
            if (v.is_array()) {
                std::string s;
                for (size_t i = 0; i < v.size(); ++i) {
                    s += (i ? ", " : "") + text(v[i]);
                }
                o << "<td>" << esc(s) << "</td>";
            } else {
                o << "<td" << (v.is_number() ? " class=\"n\"" : "") << ">" << esc(text(v)) << "</td>";
            }
        }
        o << "</tr>\n";
    }
    o << "</table>\n";
}

// One planning document (plan.json of `areagraph plan`, bench_plan.json of `bench-plan`, or a "plans" object a
// step put into areagraph.json): arrays of objects and objects of objects become tables, scalars a key/value list.
void planDocument(std::ostringstream &o, const json &p) {
    constexpr size_t kMaxRows = 50;
    if (p.is_array()) {
        objectTable(o, p);
        return;
    }
    if (!p.is_object()) {
        return;
    }
    std::vector<std::pair<std::string, const json *>> scalars;
    for (const auto &[k, v] : p.items()) {
        if (v.is_array() && !v.empty() && v[0].is_object()) {
            o << "<h3>" << esc(k) << "</h3>\n";
            if (v.size() > kMaxRows) {
                o << "<p class=\"muted\">First " << kMaxRows << " of " << v.size() << " rows.</p>\n";
                objectTable(o, json(std::vector<json>(v.begin(), v.begin() + kMaxRows)));
            } else {
                objectTable(o, v);
            }
        } else if (v.is_object() && !v.empty() &&
                   std::all_of(v.begin(), v.end(), [](const json &e) { return e.is_object(); })) {
            json rows = json::array();
            for (const auto &[name, obj] : v.items()) {
                json r = {{"", name}};
                r.update(obj);
                rows.push_back(r);
            }
            o << "<h3>" << esc(k) << "</h3>\n";
            objectTable(o, rows);
        } else if (v.is_primitive()) {
            scalars.emplace_back(k, &v);
        }
    }
    if (!scalars.empty()) {
        o << "<table class=\"t\">\n";
        for (const auto &[k, v] : scalars) {
            row(o, k, text(*v));
        }
        o << "</table>\n";
    }
}

void plansSection(std::ostringstream &o, const json &doc, const FigureFiles &figs) {
    const json &plans = field(doc, "plans");
    const json &bench = field(doc, "bench_plan");
    if (plans.is_null() && bench.is_null() && figs.planPng.empty()) {
        return;
    }
    o << "<h2 id=\"plans\">Plans</h2>\n";
    if (!figs.planPng.empty()) {
        o << "<a href=\"" << urlPath(figs.planPng) << "\"><img class=\"fig plan\" src=\""
          << imageSrc(figs, figs.planPng) << "\" alt=\"planned paths\"></a>\n";
    }
    if (!plans.is_null()) {
        planDocument(o, plans);
    }
    if (!bench.is_null()) {
        o << "<h3>Planner benchmark (bench-plan)</h3>\n";
        planDocument(o, bench);
    }
}

void areasSection(std::ostringstream &o, const json &doc) {
    const json &areas = field(doc, "areas");
    const json &passages = field(doc, "passages");
    o << "<h2 id=\"areas\">Areas (" << (areas.is_array() ? areas.size() : 0) << ")</h2>\n";
    if (!areas.is_array() || areas.empty()) {
        o << "<p class=\"muted\">No areas.</p>\n";
    } else {
        double sum = 0.0;
        o << "<table class=\"t\" id=\"area-table\">\n<tr><th>id</th><th>kind</th><th>area m²</th><th>cells</th>"
             "<th>neighbours</th><th>passages</th></tr>\n";
        for (const json &a : areas) {
            sum += numOr(field(a, "area_m2"), 0.0);
            o << "<tr><td class=\"n\">" << text(field(a, "id")) << "</td><td>" << esc(text(field(a, "kind")))
              << "</td><td class=\"n\">" << num(numOr(field(a, "area_m2"), NAN), 2) << "</td><td class=\"n\">"
              << text(field(a, "cells")) << "</td><td>" << esc(idList(field(a, "neighbours"))) << "</td><td>"
              << esc(idList(field(a, "passages"))) << "</td></tr>\n";
        }
        o << "<tr><th colspan=\"2\">total</th><th class=\"n\">" << num(sum, 2) << "</th><th colspan=\"3\"></th></tr>\n"
          << "</table>\n";
    }
    o << "<h2 id=\"passages\">Passages (" << (passages.is_array() ? passages.size() : 0) << ")</h2>\n";
    if (!passages.is_array() || passages.empty()) {
        o << "<p class=\"muted\">No passages.</p>\n";
        return;
    }
    o << "<table class=\"t\">\n<tr><th>id</th><th>areas</th><th>width m</th><th>centre (world, m)</th></tr>\n";
    for (const json &p : passages) {
        const json &c = field(p, "center_world");
        o << "<tr><td class=\"n\">" << text(field(p, "id")) << "</td><td>" << esc(idList(field(p, "areas")))
          << "</td><td class=\"n\">" << num(numOr(field(p, "width_m"), NAN), 2) << "</td><td>"
          << (c.is_array() && c.size() == 2 ? "(" + num(numOr(c[0], NAN), 2) + ", " + num(numOr(c[1], NAN), 2) + ")"
                                            : "")
          << "</td></tr>\n";
    }
    o << "</table>\n";
}

void paramsSection(std::ostringstream &o, const json &doc) {
    const json &p = field(doc, "params");
    if (!p.is_object()) {
        return;
    }
    Params defaults;
    std::map<std::string, std::string> defText;
    for (const auto &[k, v] : paramValues(defaults)) {
        defText[k] = v;
    }
    o << "<h2 id=\"params\">Effective parameters</h2>\n<p class=\"muted\">Values that differ from the defaults are "
         "<b>bold</b>.</p>\n<table class=\"t\" id=\"param-table\">\n<tr><th>key</th><th>value</th><th>default</th>"
         "</tr>\n";
    for (const auto &[k, v] : p.items()) {
        if (k == "alpha") {
            continue;
        }
        const auto it = defText.find(k);
        bool changed = false;
        std::string def;
        if (it != defText.end()) {
            def = it->second;
            Params probe;
            // Compare as the table parses values, so 0.5 and 0.50 are the same value.
            try {
                setParam(probe, k, text(v));
                changed = paramValues(probe) != paramValues(defaults);
            } catch (const Error &) {
                changed = true;
            }
        }
        o << "<tr" << (changed ? " class=\"changed\"" : "") << "><td><code>" << esc(k) << "</code></td><td class=\"n\">"
          << esc(text(v)) << "</td><td class=\"n muted\">" << esc(def) << "</td></tr>\n";
    }
    o << "</table>\n";
}

const char *kReportCss = R"CSS(
.layerbar { display: flex; flex-wrap: wrap; gap: 4px 14px; align-items: center; margin: 6px 0 8px;
            padding: 6px 10px; background: var(--panel); border: 1px solid var(--line); border-radius: 6px; }
.layerbar label { white-space: nowrap; cursor: pointer; }
.layerbar button { font: inherit; padding: 0 8px; }
.viewport { overflow: hidden; border: 1px solid var(--line); background: #fff; max-width: 100%; width: fit-content;
            max-height: 85vh; cursor: grab; touch-action: none; }
.viewport.dragging { cursor: grabbing; }
.stack { display: inline-grid; max-width: 100%; transform-origin: 0 0; }
.stack img { grid-area: 1 / 1; max-width: 100%; height: auto; display: block; user-select: none; }
.legend { display: flex; flex-wrap: wrap; gap: 2px 10px; margin: 4px 0 8px; }
.legend img { display: block; }
.zoom { margin-left: 12px; }
img.fig { max-width: 100%; border: 1px solid var(--line); }
tr.changed td { font-weight: 700; }
.cols table.t td { max-width: 560px; }
.bar { display: inline-block; height: 10px; background: var(--accent); vertical-align: middle; border-radius: 2px; }
nav a { margin-right: 12px; }
table.sortable th { cursor: pointer; user-select: none; }
table.sortable th.asc::after { content: " \\25B2"; } table.sortable th.desc::after { content: " \\25BC"; }
.key { display: inline-block; width: 12px; height: 12px; border: 1px solid #555; vertical-align: -1px; }
.key.merged, tr.merged td:first-child { background: #EE7733; }
.key.split, tr.split td:nth-child(8) { background: #0077BB; color: #fff; }
.key.outside { background: #882255; }
)CSS";

const char *kReportJs = R"JS(
(function () {
  var bar = document.getElementById('layer-controls');
  if (!bar) { return; }
  var boxes = bar.querySelectorAll('input[type=checkbox]');
  var legendBox = bar.querySelector('input[value=legend]');
  function apply() {
    var legendOn = !legendBox || legendBox.checked;
    boxes.forEach(function (cb) {
      var img = document.getElementById('L-' + cb.value);
      if (img) { img.style.visibility = cb.checked ? 'visible' : 'hidden'; }
      var key = document.getElementById('G-' + cb.value);
      if (key) { key.style.display = cb.checked && legendOn ? '' : 'none'; }
    });
  }
  boxes.forEach(function (cb) { cb.addEventListener('change', apply); });
  function setAll(on) { boxes.forEach(function (cb) { cb.checked = on; }); apply(); }
  document.getElementById('layers-all').addEventListener('click', function () { setAll(true); });
  document.getElementById('layers-none').addEventListener('click', function () { setAll(false); });
  apply();
})();
(function () {
  // Zoom (wheel, buttons) and pan (drag) of the layer stack; the state is on window.agZoom for tests.
  var vp = document.getElementById('viewport');
  var stack = document.getElementById('layer-stack');
  if (!vp || !stack) { return; }
  var z = {scale: 1, x: 0, y: 0};
  window.agZoom = z;
  function clampPan() {
    var w = vp.clientWidth, h = vp.clientHeight;
    var sw = stack.offsetWidth * z.scale, sh = stack.offsetHeight * z.scale;
    z.x = Math.min(0, Math.max(w - sw, z.x));
    z.y = Math.min(0, Math.max(h - sh, z.y));
  }
  function show() {
    clampPan();
    stack.style.transform = 'translate(' + z.x + 'px,' + z.y + 'px) scale(' + z.scale + ')';
  }
  function zoomAt(factor, cx, cy) {
    var s = Math.min(32, Math.max(1, z.scale * factor));
    z.x = cx - (cx - z.x) * s / z.scale;
    z.y = cy - (cy - z.y) * s / z.scale;
    z.scale = s;
    show();
  }
  vp.addEventListener('wheel', function (e) {
    e.preventDefault();
    var r = vp.getBoundingClientRect();
    zoomAt(e.deltaY < 0 ? 1.25 : 0.8, e.clientX - r.left, e.clientY - r.top);
  }, {passive: false});
  var drag = null;
  vp.addEventListener('mousedown', function (e) {
    drag = {x: e.clientX, y: e.clientY, ox: z.x, oy: z.y};
    vp.classList.add('dragging');
    e.preventDefault();
  });
  window.addEventListener('mousemove', function (e) {
    if (!drag) { return; }
    z.x = drag.ox + e.clientX - drag.x;
    z.y = drag.oy + e.clientY - drag.y;
    show();
  });
  window.addEventListener('mouseup', function () { drag = null; vp.classList.remove('dragging'); });
  document.getElementById('zoom-in').addEventListener('click', function () {
    zoomAt(1.5, vp.clientWidth / 2, vp.clientHeight / 2);
  });
  document.getElementById('zoom-out').addEventListener('click', function () {
    zoomAt(1 / 1.5, vp.clientWidth / 2, vp.clientHeight / 2);
  });
  document.getElementById('zoom-fit').addEventListener('click', function () {
    z.scale = 1; z.x = 0; z.y = 0; show();
  });
})();
(function () {
  // Sortable tables: click a header to sort by it, again to reverse.
  document.querySelectorAll('table.sortable').forEach(function (table) {
    var heads = table.querySelectorAll('thead th');
    heads.forEach(function (th, col) {
      th.addEventListener('click', function () {
        var asc = !th.classList.contains('asc');
        heads.forEach(function (h) { h.classList.remove('asc', 'desc'); });
        th.classList.add(asc ? 'asc' : 'desc');
        var numeric = th.getAttribute('data-type') === 'n';
        var body = table.tBodies[0];
        var rows = Array.prototype.slice.call(body.rows);
        rows.sort(function (a, b) {
          var x = a.cells[col].textContent, y = b.cells[col].textContent;
          var c;
          if (numeric) {
            var fx = x === '' ? -Infinity : parseFloat(x), fy = y === '' ? -Infinity : parseFloat(y);
            c = fx - fy;
          } else {
            c = x.localeCompare(y);
          }
          return asc ? c : -c;
        });
        rows.forEach(function (r) { body.appendChild(r); });
      });
    });
  });
})();
)JS";

} // namespace

const std::vector<std::string> &layerOrder() {
    static const std::vector<std::string> kLayers = {
        "map",      "voronoi",       "topology", "boundary", "alpha-rooms", "areas-unmerged", "areas",   "errors",
        "passages", "passage-graph", "paths",    "labels",   "ids",         "legend",         "scalebar"};
    return kLayers;
}

FigureFiles scanFigures(const std::string &runDir) {
    FigureFiles f;
    std::error_code ec;
    auto has = [&](const std::string &name) { return fs::is_regular_file(fs::path(runDir) / name, ec); };
    f.figurePng = has("figure.png") ? "figure.png" : "";
    f.figureSvg = has("figure.svg") ? "figure.svg" : "";
    f.figurePdf = has("figure.pdf") ? "figure.pdf" : "";
    f.overviewPng = has("overview.png") ? "overview.png" : "";
    f.planPng = has("plan.png") ? "plan.png" : "";
    std::set<std::string> found;
    const fs::path layers = fs::path(runDir) / "layers";
    if (fs::is_directory(layers, ec)) {
        for (const auto &e : fs::directory_iterator(layers, ec)) {
            if (e.is_regular_file(ec) && e.path().extension() == ".png") {
                found.insert(e.path().stem().string());
            }
        }
    }
    for (const std::string &l : layerOrder()) {
        if (found.erase(l)) {
            f.layers.push_back(l);
        }
    }
    f.layers.insert(f.layers.end(), found.begin(), found.end());
    const fs::path legend = fs::path(runDir) / "legend";
    for (const std::string &l : f.layers) {
        if (fs::is_regular_file(legend / (l + ".png"), ec)) {
            f.legends.push_back(l);
        }
    }
    f.dir = runDir;
    return f;
}

std::string runReportHtml(const json &doc, const FigureFiles &figs) {
    std::ostringstream o;
    const std::string name = text(field(field(doc, "map"), "name"));
    o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>areagraph report: "
      << esc(name) << "</title>\n<style>" << detail::baseCss() << kReportCss << "</style>\n</head>\n<body>\n";
    o << "<h1>Area Graph report: " << esc(name) << "</h1>\n";
    const json &c = field(doc, "counts");
    o << "<p class=\"muted\">" << text(field(c, "areas")) << " areas, " << text(field(c, "passages"))
      << " passages, α chosen by " << esc(text(field(field(field(doc, "params"), "alpha"), "source")))
      << ". Generated from <a href=\"areagraph.json\">areagraph.json</a>.</p>\n";
    o << "<nav><a href=\"#figures\">figures</a><a href=\"#summary\">summary</a>"
      << (field(doc, "room_errors").is_null() ? "" : "<a href=\"#room-errors\">ground-truth rooms</a>")
      << (field(doc, "plans").is_null() && field(doc, "bench_plan").is_null() && figs.planPng.empty()
              ? ""
              : "<a href=\"#plans\">plans</a>")
      << "<a href=\"#areas\">areas</a><a href=\"#passages\">passages</a><a href=\"#params\">parameters</a></nav>\n";
    figuresSection(o, figs);
    o << "<h2 id=\"summary\">Summary</h2>\n<div class=\"cols\">\n";
    mapSection(o, doc);
    alphaSection(o, doc);
    countsSection(o, doc);
    timingSection(o, doc);
    scoresSection(o, doc);
    o << "</div>\n";
    roomErrorsSection(o, doc);
    plansSection(o, doc, figs);
    areasSection(o, doc);
    paramsSection(o, doc);
    o << "<script>" << kReportJs << "</script>\n</body>\n</html>\n";
    return o.str();
}

json loadRunDocument(const std::string &runDir) {
    const std::string path = runDir + "/areagraph.json";
    json doc;
    try {
        doc = json::parse(readFile(path));
    } catch (const json::exception &e) {
        throw InputError("report: " + path + ": not valid JSON (" + e.what() + ")");
    }
    // Planning output of `areagraph plan -o DIR` / `bench-plan -o DIR` in the same folder, unless it is older
    // than the run (then it belongs to an earlier Area Graph and would describe other areas).
    std::error_code ec;
    const auto runTime = fs::last_write_time(path, ec);
    for (const auto &[file, key] :
         std::vector<std::pair<std::string, std::string>>{{"plan.json", "plans"}, {"bench_plan.json", "bench_plan"}}) {
        const fs::path f = fs::path(runDir) / file;
        std::error_code fec;
        if (doc.contains(key) || !fs::is_regular_file(f, fec) || fs::last_write_time(f, fec) < runTime) {
            continue;
        }
        try {
            doc[key] = json::parse(readFile(f.string()));
        } catch (const json::exception &) {
            // Not ours to validate; the report just leaves it out.
        }
    }
    return doc;
}

void writeRunReport(const std::string &runDir) {
    json doc = loadRunDocument(runDir);
    FigureFiles figs = scanFigures(runDir);
    if (!doc.contains("plans") && !doc.contains("bench_plan")) {
        figs.planPng.clear(); // a stale plan figure from an earlier run
    }
    writeFileAtomic(runDir + "/report.html", runReportHtml(doc, figs));
}

} // namespace ag::report
