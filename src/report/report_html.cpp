// report.html: the per-run page, generated from areagraph.json (+ the figure files next to it).
#include "ag/errors.hpp"
#include "ag/fs_util.hpp"
#include "ag/params.hpp"
#include "ag/report/report.hpp"
#include "html_util.hpp"
#include "template.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <utility>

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

/// A key/value row of a summary table (row.mustache).
json row(const std::string &k, const std::string &v, bool numeric = false) {
    return {{"k", k}, {"v", v}, {"numeric", numeric}};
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

json figuresView(const FigureFiles &figs) {
    json links = json::array();
    for (const auto &[label, file] :
         std::vector<std::pair<std::string, std::string>>{{"figure.png", figs.figurePng},
                                                          {"figure.svg (Inkscape layers)", figs.figureSvg},
                                                          {"figure.pdf", figs.figurePdf},
                                                          {"overview.png", figs.overviewPng}}) {
        if (!file.empty()) {
            links.push_back({{"label", label}, {"href", urlPath(file)}, {"first", links.empty()}});
        }
    }
    json v = {{"links", links.empty() ? json(false) : json{{"items", std::move(links)}}},
              {"layers", false},
              {"single", false}};
    if (!figs.layers.empty()) {
        // Per-layer legends (legend/NAME.png) replace the legend layer's single image, so switching a layer off
        // also drops its legend entries; the `legend` box shows or hides them all.
        const bool perLayerLegend = !figs.legends.empty();
        json boxes = json::array();
        json stack = json::array();
        for (const std::string &l : figs.layers) {
            const bool on = kDefaultOn.count(l) != 0;
            boxes.push_back({{"name", l}, {"on", on}});
            if (!(perLayerLegend && l == "legend")) {
                stack.push_back({{"name", l}, {"on", on}, {"src", imageSrc(figs, "layers/" + l + ".png")}});
            }
        }
        json legends = json::array();
        for (const std::string &l : figs.legends) {
            legends.push_back({{"name", l}, {"src", imageSrc(figs, "legend/" + l + ".png")}});
        }
        v["layers"] = {{"boxes", std::move(boxes)},
                       {"stack", std::move(stack)},
                       {"legends", legends.empty() ? json(false) : json{{"items", std::move(legends)}}}};
    } else if (!figs.figurePng.empty() || !figs.overviewPng.empty()) {
        const std::string f = figs.figurePng.empty() ? figs.overviewPng : figs.figurePng;
        v["single"] = {{"href", urlPath(f)}, {"src", imageSrc(figs, f)}};
    }
    return v;
}

json mapRows(const json &doc) {
    const json &m = field(doc, "map");
    const json &c = field(doc, "counts");
    json rows = json::array();
    rows.push_back(row("name", text(field(m, "name"))));
    rows.push_back(row("source", field(m, "source").is_string() && !field(m, "source").get<std::string>().empty()
                                     ? field(m, "source").get<std::string>()
                                     : "(embedded default map)"));
    const double w = numOr(field(m, "width"), 0.0);
    const double h = numOr(field(m, "height"), 0.0);
    const double res = numOr(field(m, "resolution"), 0.0);
    rows.push_back(row("size", num(w, 0) + " × " + num(h, 0) + " cells (" + num(w * h / 1e6, 2) + " MP)"));
    rows.push_back(row("resolution", num(res, 4) + " m/cell"));
    rows.push_back(row("extent", num(w * res, 2) + " × " + num(h * res, 2) + " m"));
    const json &org = field(m, "origin");
    if (org.is_array() && org.size() >= 2) {
        rows.push_back(row("origin", "(" + text(org[0]) + ", " + text(org[1]) + ") m" +
                                         (org.size() > 2 ? ", yaw " + text(org[2]) + " rad" : "")));
    }
    if (field(c, "free_cells").is_number()) {
        rows.push_back(row("free space", text(field(c, "free_cells")) + " cells (" +
                                             num(numOr(field(c, "free_cells"), 0.0) * res * res, 1) + " m²)"));
    }
    return rows;
}

json alphaRows(const json &doc) {
    const json &a = field(field(doc, "params"), "alpha");
    const double res = numOr(field(field(doc, "map"), "resolution"), 0.0);
    json rows = json::array();
    rows.push_back(row("R", metres(field(a, "radius_m"), 3, "m") + " = " + metres(field(a, "radius_px"), 2, "px")));
    rows.push_back(row("α = R²", metres(field(a, "alpha_px2"), 2, "px²")));
    rows.push_back(row("chosen by", text(field(a, "source"))));
    rows.push_back(row("why", text(field(a, "reason"))));
    const json &necks = field(a, "neck_clearances_px");
    if (necks.is_array() && !necks.empty()) {
        std::string s;
        for (size_t i = 0; i < necks.size() && i < 40; ++i) {
            s += (i ? ", " : "") + num(2.0 * numOr(necks[i], 0.0) * res, 2);
        }
        if (necks.size() > 40) {
            s += ", … (" + std::to_string(necks.size()) + " in all)";
        }
        rows.push_back(row("door-like necks (width, m)", s));
    }
    return rows;
}

json countsView(const json &doc) {
    const json &c = field(doc, "counts");
    json v = {{"voronoi_vertices",
               json::array({text(field(c, "voronoi_raw_vertices")), text(field(c, "voronoi_kept_vertices")),
                            text(field(c, "topology_vertices"))})},
              {"voronoi_edges", json::array({text(field(c, "voronoi_raw_edges")), text(field(c, "voronoi_kept_edges")),
                                             text(field(c, "topology_edges"))})},
              {"rows", json::array()}};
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
            v["rows"].push_back(row(label, text(c[k]), true));
            shown.insert(k);
        }
    }
    if (c.is_object()) {
        for (const auto &[k, val] : c.items()) {
            if (!shown.count(k)) {
                v["rows"].push_back(row(k, text(val), true));
            }
        }
    }
    return v;
}

json timingView(const json &doc) {
    const json &t = field(doc, "timings");
    if (!t.is_object() || t.empty()) {
        return false;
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
    json rows = json::array();
    for (const auto &[stage, ms] : stages) {
        const double share = total > 0.0 ? ms / total : 0.0;
        rows.push_back({{"stage", stage},
                        {"ms", num(ms, 1)},
                        {"bar_px", num(std::clamp(share, 0.0, 1.0) * 160.0, 0)},
                        {"percent", num(share * 100, 0)}});
    }
    return {{"stages", std::move(rows)}, {"total", num(total, 1)}};
}

json scoresView(const json &doc) {
    const json &s = field(doc, "scores");
    if (!s.is_object()) {
        return false;
    }
    auto score = [&](const char *key) { return num(numOr(field(s, key), NAN), 4); };
    // Room F1: one number for both sides, rooms and segments matched one to one (IoU > 0.5).
    const bool hasF1 = field(s, "room_f1").is_number();
    return {{"recall_per_room", score("recall_per_room")},
            {"precision_per_room", score("precision_per_room")},
            {"recall_pixel", score("recall_pixel")},
            {"precision_pixel", score("precision_pixel")},
            {"room_f1", hasF1 ? json(score("room_f1")) : json(false)},
            {"gt_rooms", text(field(s, "gt_rooms"))},
            {"segments", text(field(s, "segments"))},
            {"matched_rooms", text(field(s, "matched_rooms"))}};
}

// Where the segmentation is wrong (areagraph.json "room_errors", written by `run --gt`): one row per kept GT room,
// sortable by any column (the page's script); merged and split rooms are marked in the colours of the errors layer.
json roomErrorsView(const json &doc) {
    const json &e = field(doc, "room_errors");
    const json &rooms = field(e, "rooms");
    if (!rooms.is_array()) {
        return false;
    }
    json rows = json::array();
    for (const json &r : rooms) {
        const bool merged = field(r, "merged_with").is_array() && !field(r, "merged_with").empty();
        const bool split = field(r, "split_into").is_array() && !field(r, "split_into").empty();
        const double best = numOr(field(r, "best_area"), -1.0);
        rows.push_back(
            {{"class", std::string(merged ? "merged" : "") + (merged && split ? " " : "") + (split ? "split" : "")},
             {"room", text(field(r, "room"))},
             {"cells", text(field(r, "cells"))},
             {"best_area", best >= 0 ? num(best, 0) : ""},
             {"recall", num(numOr(field(r, "recall"), NAN), 3)},
             {"precision", num(numOr(field(r, "precision"), NAN), 3)},
             {"iou", num(numOr(field(r, "iou"), NAN), 3)},
             {"merged_with", idList(field(r, "merged_with"))},
             {"split_into", idList(field(r, "split_into"))}});
    }
    return {{"count", rooms.size()},
            {"merged_rooms", text(field(e, "merged_rooms"))},
            {"split_rooms", text(field(e, "split_rooms"))},
            {"outside_cells", text(field(e, "outside_cells"))},
            {"rooms", std::move(rows)}};
}

// Plans are added to the document by the planning step; their exact shape belongs to that step, so they are
// shown generically: an array of objects becomes a table of its scalar fields (object_table.mustache).
json objectTable(const json &arr) {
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
    json rows = json::array();
    for (const json &r : arr) {
        json cells = json::array();
        for (const std::string &c : cols) {
            const json &v = field(r, c);
            cells.push_back({{"v", v.is_array() ? idList(v) : text(v)}, {"numeric", v.is_number()}});
        }
        rows.push_back({{"cells", std::move(cells)}});
    }
    return {{"columns", std::move(cols)}, {"rows", std::move(rows)}};
}

// One planning document (plan.json of `areagraph plan`, bench_plan.json of `bench-plan`, or a "plans" object a
// step put into areagraph.json): arrays of objects and objects of objects become tables, scalars a key/value list.
json planDocument(const json &p) {
    constexpr size_t kMaxRows = 50;
    json blocks = json::array();
    json scalars = json::array();
    auto block = [&](const std::string &title, const std::string &note, const json &table) {
        blocks.push_back({{"title", title}, {"note", note}, {"table", objectTable(table)}});
    };
    if (p.is_array()) {
        block("", "", p);
    } else if (p.is_object()) {
        for (const auto &[k, v] : p.items()) {
            if (v.is_array() && !v.empty() && v[0].is_object()) {
                if (v.size() > kMaxRows) {
                    block(k, "First " + std::to_string(kMaxRows) + " of " + std::to_string(v.size()) + " rows.",
                          json(std::vector<json>(v.begin(), v.begin() + kMaxRows)));
                } else {
                    block(k, "", v);
                }
            } else if (v.is_object() && !v.empty() &&
                       std::all_of(v.begin(), v.end(), [](const json &e) { return e.is_object(); })) {
                json rows = json::array();
                for (const auto &[name, obj] : v.items()) {
                    json r = {{"", name}};
                    r.update(obj);
                    rows.push_back(r);
                }
                block(k, "", rows);
            } else if (v.is_primitive()) {
                scalars.push_back(row(k, text(v)));
            }
        }
    }
    return {{"blocks", std::move(blocks)},
            {"scalars", scalars.empty() ? json(false) : json{{"rows", std::move(scalars)}}}};
}

json plansView(const json &doc, const FigureFiles &figs) {
    const json &plans = field(doc, "plans");
    const json &bench = field(doc, "bench_plan");
    if (plans.is_null() && bench.is_null() && figs.planPng.empty()) {
        return false;
    }
    return {{"figure", figs.planPng.empty()
                           ? json(false)
                           : json{{"href", urlPath(figs.planPng)}, {"src", imageSrc(figs, figs.planPng)}}},
            {"plan_doc", plans.is_null() ? json(false) : planDocument(plans)},
            {"bench_doc", bench.is_null() ? json(false) : planDocument(bench)}};
}

json areasView(const json &doc) {
    const json &areas = field(doc, "areas");
    json rows = json::array();
    double sum = 0.0;
    for (const json &a : areas.is_array() ? areas : json::array()) {
        sum += numOr(field(a, "area_m2"), 0.0);
        rows.push_back({{"id", text(field(a, "id"))},
                        {"kind", text(field(a, "kind"))},
                        {"area_m2", num(numOr(field(a, "area_m2"), NAN), 2)},
                        {"cells", text(field(a, "cells"))},
                        {"neighbours", idList(field(a, "neighbours"))},
                        {"passages", idList(field(a, "passages"))}});
    }
    return {{"count", rows.size()},
            {"table", rows.empty() ? json(false) : json{{"rows", std::move(rows)}, {"total_m2", num(sum, 2)}}}};
}

json passagesView(const json &doc) {
    const json &passages = field(doc, "passages");
    json rows = json::array();
    for (const json &p : passages.is_array() ? passages : json::array()) {
        const json &c = field(p, "center_world");
        const json &kind = field(p, "kind");
        rows.push_back({{"id", text(field(p, "id"))},
                        {"kind", kind.is_string() ? kind.get<std::string>() : std::string("door")},
                        {"areas", idList(field(p, "areas"))},
                        {"width_m", num(numOr(field(p, "width_m"), NAN), 2)},
                        {"centre", c.is_array() && c.size() == 2
                                       ? "(" + num(numOr(c[0], NAN), 2) + ", " + num(numOr(c[1], NAN), 2) + ")"
                                       : ""}});
    }
    return {{"count", rows.size()}, {"table", rows.empty() ? json(false) : json{{"rows", std::move(rows)}}}};
}

json paramsView(const json &doc) {
    const json &p = field(doc, "params");
    if (!p.is_object()) {
        return false;
    }
    Params defaults;
    const std::vector<std::pair<std::string, std::string>> defValues = paramValues(defaults); // once, not per key
    std::map<std::string, std::string> defText;
    for (const auto &[k, v] : defValues) {
        defText[k] = v;
    }
    json rows = json::array();
    for (const auto &[k, v] : p.items()) {
        if (k == "alpha") {
            continue;
        }
        const auto it = defText.find(k);
        bool changed = false;
        std::string def;
        if (it != defText.end() && text(v) == it->second) {
            // The default's own text: it parses to the value that prints as that text again, so nothing differs
            // (the same answer as the comparison below, without a table built per key).
            def = it->second;
        } else if (it != defText.end()) {
            def = it->second;
            Params probe;
            // Compare as the table parses values, so 0.5 and 0.50 are the same value.
            try {
                setParam(probe, k, text(v));
                changed = paramValues(probe) != defValues;
            } catch (const Error &) {
                changed = true;
            }
        }
        rows.push_back({{"key", k}, {"value", text(v)}, {"default", def}, {"changed", changed}});
    }
    return {{"rows", std::move(rows)}};
}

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
    const json &c = field(doc, "counts");
    const json view = {{"name", text(field(field(doc, "map"), "name"))},
                       {"areas", text(field(c, "areas"))},
                       {"passages", text(field(c, "passages"))},
                       {"alpha_source", text(field(field(field(doc, "params"), "alpha"), "source"))},
                       {"nav_room_errors", !field(doc, "room_errors").is_null()},
                       {"figures", figuresView(figs)},
                       {"summary",
                        {{"map", mapRows(doc)},
                         {"alpha", alphaRows(doc)},
                         {"counts", countsView(doc)},
                         {"timings", timingView(doc)},
                         {"scores", scoresView(doc)}}},
                       {"room_errors", roomErrorsView(doc)},
                       {"plans", plansView(doc, figs)},
                       {"area_table", areasView(doc)},
                       {"passage_table", passagesView(doc)},
                       {"params", paramsView(doc)}};
    return detail::renderTemplate("report.html.mustache", view);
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
