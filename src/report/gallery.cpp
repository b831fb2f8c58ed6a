// results.csv and index.html of a sweep, both generated from the results.json document; shard merging.
#include "ag/report/gallery.hpp"

#include "ag/errors.hpp"
#include "ag/fs_util.hpp"
#include "ag/report/slurm.hpp"
#include "html_util.hpp"
#include "template.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <utility>

namespace ag::report {

namespace {

namespace fs = std::filesystem;
using detail::field;
using detail::num;
using detail::text;
using detail::urlPath;
using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Above this many cells thumbnails load lazily; small galleries load everything at once (and can be checked).
constexpr size_t kLazyThreshold = 60;
// Above this many jobs the gallery is paged (issue 17: a 10,000-job sweep must open in seconds): each map's grid
// is an inert <template> until its page is shown (about kCellsPerPage thumbnails at a time), the jobs table shows
// kRowsPerPage rows at a time, and the failed list names the first kFailedListed.
constexpr size_t kPagedThreshold = 500;
constexpr size_t kCellsPerPage = 200;
constexpr size_t kRowsPerPage = 100;
constexpr size_t kFailedListed = 100;

/// The best ok job of every map by `metric` (as bestJob), in one pass over the jobs.
std::map<std::string, int> bestJobs(const json &results, const std::string &metric) {
    std::map<std::string, int> best;
    if (metric.empty()) {
        return best;
    }
    const auto &ms = galleryMetrics();
    const auto it = std::find_if(ms.begin(), ms.end(), [&](const Metric &m) { return m.key == metric; });
    const bool higher = it == ms.end() || it->higherIsBetter;
    std::map<std::string, double> bestV;
    const json &jobs = field(results, "jobs");
    for (size_t i = 0; i < jobs.size(); ++i) {
        if (text(field(jobs[i], "status")) != "ok") {
            continue;
        }
        const double v = metricValue(jobs[i], metric);
        const std::string map = text(field(jobs[i], "map"));
        const auto b = bestV.find(map);
        if (std::isfinite(v) && (b == bestV.end() || (higher ? v > b->second : v < b->second))) {
            best[map] = static_cast<int>(i);
            bestV[map] = v;
        }
    }
    return best;
}

double numField(const json &j, const std::string &key) {
    const json &v = field(j, key);
    return v.is_number() ? v.get<double>() : kNaN;
}

bool isScoreMetric(const std::string &k) {
    return k == "recall_per_room" || k == "precision_per_room" || k == "recall_pixel" || k == "precision_pixel" ||
           k == "room_f1";
}

std::string shortKey(const std::string &key) {
    const auto dot = key.rfind('.');
    return dot == std::string::npos ? key : key.substr(dot + 1);
}

std::string jobPath(const json &row, const std::string &fileKey) {
    const json &f = field(field(row, "files"), fileKey);
    if (!f.is_string()) {
        return "";
    }
    const std::string dir = field(row, "dir").is_string() ? field(row, "dir").get<std::string>() : "";
    return dir.empty() ? f.get<std::string>() : dir + "/" + f.get<std::string>();
}

/// Parameter keys of the document (its params list, plus any key only rows have).
std::vector<std::string> paramKeys(const json &results) {
    std::vector<std::string> keys;
    for (const json &p : field(results, "params")) {
        if (p.contains("key")) {
            keys.push_back(text(p["key"]));
        }
    }
    for (const json &row : field(results, "jobs")) {
        for (const auto &[k, v] : field(row, "params").items()) {
            if (std::find(keys.begin(), keys.end(), k) == keys.end()) {
                keys.push_back(k);
            }
        }
    }
    return keys;
}

std::vector<std::vector<std::string>> paramValuesOf(const json &results, const std::vector<std::string> &keys) {
    std::vector<std::vector<std::string>> vals(keys.size());
    for (size_t i = 0; i < keys.size(); ++i) {
        for (const json &p : field(results, "params")) {
            if (text(field(p, "key")) == keys[i]) {
                for (const json &v : field(p, "values")) {
                    vals[i].push_back(text(v));
                }
            }
        }
        for (const json &row : field(results, "jobs")) {
            const std::string v = text(field(field(row, "params"), keys[i]));
            if (!v.empty() && std::find(vals[i].begin(), vals[i].end(), v) == vals[i].end()) {
                vals[i].push_back(v);
            }
        }
    }
    return vals;
}

std::vector<std::string> mapsOf(const json &results) {
    std::vector<std::string> maps;
    for (const json &m : field(results, "maps")) {
        if (std::find(maps.begin(), maps.end(), text(m)) == maps.end()) {
            maps.push_back(text(m));
        }
    }
    for (const json &row : field(results, "jobs")) {
        const std::string m = text(field(row, "map"));
        if (std::find(maps.begin(), maps.end(), m) == maps.end()) {
            maps.push_back(m);
        }
    }
    return maps;
}

std::string defaultMetric(const json &results) {
    for (const json &row : field(results, "jobs")) {
        if (field(row, "scores").is_object()) {
            return "f1_per_room";
        }
    }
    return "";
}

std::string csvField(const std::string &s) {
    if (s.find_first_of(",\"\n\r") == std::string::npos) {
        return s;
    }
    std::string out = "\"";
    for (const char c : s) {
        out += c == '"' ? std::string("\"\"") : std::string(1, c);
    }
    return out + "\"";
}

std::string fmtMetric(double v) {
    if (!std::isfinite(v)) {
        return "–";
    }
    const double a = std::fabs(v);
    if (v == std::round(v) && a < 1e9) {
        return num(v, 0); // counts
    }
    return num(v, a >= 100 ? 0 : a >= 10 ? 1 : 3);
}

std::string valuesCaption(const json &row, const std::vector<std::string> &keys) {
    std::string s;
    for (const std::string &k : keys) {
        s += (s.empty() ? "" : ", ") + shortKey(k) + "=" + text(field(field(row, "params"), k));
    }
    return s;
}

/// A status as the pages' badges show it: the text and its class (ok, failed or pending).
json badge(const std::string &status) {
    return {{"status", status}, {"class", status == "ok" ? "ok" : status == "failed" ? "failed" : "pending"}};
}

std::string scoreLine(const json &row) {
    const json &s = field(row, "scores");
    if (!s.is_object()) {
        return "";
    }
    std::string line = "room R " + fmtMetric(numField(s, "recall_per_room")) + " / P " +
                       fmtMetric(numField(s, "precision_per_room")) + " · F1 " +
                       fmtMetric(metricValue(row, "f1_per_room"));
    if (std::isfinite(numField(s, "room_f1"))) {
        line += " · matched F1 " + fmtMetric(numField(s, "room_f1"));
    }
    return line;
}

/// Links to the job's files that exist, in the order of `keys` (labelled by key).
json fileLinks(const json &row, const std::vector<std::string> &keys) {
    json links = json::array();
    for (const std::string &key : keys) {
        const std::string p = jobPath(row, key);
        if (!p.empty()) {
            links.push_back({{"label", key}, {"href", urlPath(p)}, {"first", links.empty()}});
        }
    }
    return links;
}

/// One cell of a map grid (gallery_cell.mustache).
json cellView(const json &row, int index, const std::vector<std::string> &keys, bool best) {
    const std::string status = text(field(row, "status"));
    const bool ok = status == "ok";
    const std::string cmp = jobPath(row, "cmp");
    json picture = false;
    if (ok && !cmp.empty()) {
        // Stable colours (compare.hpp): the same room has the same colour in every cell of a map. A click zooms.
        picture = {{"cmp", urlPath(cmp)}, {"cmp_ref", text(field(row, "cmp_ref"))}, {"thumb", false}};
    } else if (ok) {
        std::string thumb = jobPath(row, "thumb");
        const std::string fig = jobPath(row, "figure");
        if (thumb.empty()) {
            thumb = fig;
        }
        picture = {{"cmp", false},
                   {"thumb", thumb.empty() ? json(false) : json(urlPath(thumb))},
                   {"href", urlPath(fig.empty() ? thumb : fig)}};
    }
    const json &c = field(row, "counts");
    return {{"missing", false},
            {"status", status},
            {"best", best},
            {"job", index},
            {"id", text(field(row, "id"))},
            {"picture", std::move(picture)},
            {"failbox", ok ? json(false)
                           : json{{"badge", badge(status)},
                                  {"failed", status == "failed"},
                                  {"exit_code", text(field(row, "exit_code"))},
                                  {"error", text(field(row, "error"))}}},
            {"values", valuesCaption(row, keys)},
            {"score_line", scoreLine(row)},
            {"counts", ok ? json{{"areas", text(field(c, "areas"))},
                                 {"passages", text(field(c, "passages"))},
                                 {"alpha", fmtMetric(metricValue(row, "alpha_radius_m"))}}
                          : json(false)},
            {"pick", ok && !cmp.empty()},
            {"links", fileLinks(row, {"figure", "svg", "report", "log"})}};
}

/// One map's grid (gallery_grid.mustache): rows are the values of the first parameter, columns the combinations
/// of the others (one row when there is one parameter).
json gridView(const json &results, const std::string &map, const std::vector<size_t> &mapJobs,
              const std::vector<std::string> &keys, const std::vector<std::vector<std::string>> &vals,
              const std::string &metric, int best) {
    const json &jobs = field(results, "jobs");
    std::map<std::string, int> byValues; // "v1\x1fv2..." -> job index
    for (const size_t i : mapJobs) {
        std::string k;
        for (const std::string &key : keys) {
            k += text(field(field(jobs[i], "params"), key)) + '\x1f';
        }
        byValues.emplace(k, static_cast<int>(i));
    }
    const size_t nRowKeys = keys.size() >= 2 ? 1 : 0;
    std::vector<std::vector<std::string>> rowCombos = {{}};
    std::vector<std::vector<std::string>> colCombos = {{}};
    for (size_t i = 0; i < keys.size(); ++i) {
        auto &combos = i < nRowKeys ? rowCombos : colCombos;
        std::vector<std::vector<std::string>> grown;
        for (const auto &c : combos) {
            for (const std::string &v : vals[i]) {
                auto n = c;
                n.push_back(v);
                grown.push_back(std::move(n));
            }
        }
        combos = std::move(grown);
    }
    json bestLine = false;
    if (best >= 0) {
        const auto &ms = galleryMetrics();
        const auto it = std::find_if(ms.begin(), ms.end(), [&](const Metric &m) { return m.key == metric; });
        bestLine = {{"metric", it == ms.end() ? metric : it->label},
                    {"values", valuesCaption(jobs[static_cast<size_t>(best)], keys)},
                    {"value", fmtMetric(metricValue(jobs[static_cast<size_t>(best)], metric))}};
    }
    std::string colKeys;
    for (size_t i = nRowKeys; i < keys.size(); ++i) {
        colKeys += (i > nRowKeys ? ", " : "") + keys[i];
    }
    json columns = json::array();
    for (const auto &cc : colCombos) {
        json parts = json::array();
        for (size_t i = 0; i < cc.size(); ++i) {
            parts.push_back({{"key", shortKey(keys[nRowKeys + i])}, {"value", cc[i]}, {"first", i == 0}});
        }
        columns.push_back({{"parts", std::move(parts)}});
    }
    json rows = json::array();
    for (const auto &rc : rowCombos) {
        json cells = json::array();
        for (const auto &cc : colCombos) {
            std::string k;
            for (const std::string &v : rc) {
                k += v + '\x1f';
            }
            for (const std::string &v : cc) {
                k += v + '\x1f';
            }
            const auto it = byValues.find(k);
            cells.push_back(it == byValues.end() ? json{{"missing", true}}
                                                 : cellView(jobs[static_cast<size_t>(it->second)], it->second, keys,
                                                            it->second == best));
        }
        rows.push_back({{"label", rc.empty() ? "" : shortKey(keys[0]) + " = " + rc[0]}, {"cells", std::move(cells)}});
    }
    return {{"map", map},
            {"best_line", std::move(bestLine)},
            {"row_key", nRowKeys ? json(keys[0]) : json(false)},
            {"both_keys", nRowKeys && keys.size() > nRowKeys},
            {"col_keys", keys.size() > nRowKeys ? json(colKeys) : json(false)},
            {"columns", std::move(columns)},
            {"rows", std::move(rows)}};
}

/// The columns of the jobs table after the parameters and the status: (metric, header).
const std::vector<std::pair<std::string, std::string>> &jobColumns() {
    static const std::vector<std::pair<std::string, std::string>> kCols = {{"f1_per_room", "F1 room"},
                                                                           {"recall_per_room", "R room"},
                                                                           {"precision_per_room", "P room"},
                                                                           {"recall_pixel", "R px"},
                                                                           {"precision_pixel", "P px"},
                                                                           {"room_f1", "F1 matched"},
                                                                           {"areas", "areas"},
                                                                           {"passages", "passages"},
                                                                           {"alpha_radius_m", "α m"},
                                                                           {"time_total_ms", "pipeline ms"},
                                                                           {"elapsed_s", "job s"}};
    return kCols;
}

/// One row of the jobs table (gallery_job_rows.mustache).
json jobRow(const json &r, size_t i, const std::vector<std::string> &keys, const std::map<std::string, int> &best) {
    const std::string map = text(field(r, "map"));
    const auto bi = best.find(map);
    json params = json::array();
    for (const std::string &k : keys) {
        params.push_back(text(field(field(r, "params"), k)));
    }
    json metrics = json::array();
    for (const auto &c : jobColumns()) {
        const double v = metricValue(r, c.first);
        metrics.push_back({{"sort", std::isfinite(v) ? num(v, 6) : ""}, {"text", fmtMetric(v)}});
    }
    return {{"job", i},
            {"best", bi != best.end() && bi->second == static_cast<int>(i)},
            {"index", text(field(r, "index"))},
            {"map", map},
            {"params", std::move(params)},
            {"badge", badge(text(field(r, "status")))},
            {"metrics", std::move(metrics)},
            {"links", fileLinks(r, {"figure", "report", "log"})},
            {"error", text(field(r, "error"))}};
}

/// The jobs table (gallery_jobs.mustache); its rows are rendered kRowsPerRender at a time, so a large sweep's
/// page is never held as one view.
json jobsView(const json &results, const std::vector<std::string> &keys, const std::map<std::string, int> &best) {
    constexpr size_t kRowsPerRender = 500;
    const json &jobs = field(results, "jobs");
    json paramHeads = json::array();
    for (const std::string &k : keys) {
        paramHeads.push_back(shortKey(k));
    }
    json metricHeads = json::array();
    for (const auto &c : jobColumns()) {
        metricHeads.push_back(c.second);
    }
    std::string rowsHtml;
    for (size_t first = 0; first < jobs.size(); first += kRowsPerRender) {
        json rows = json::array();
        for (size_t i = first; i < std::min(jobs.size(), first + kRowsPerRender); ++i) {
            rows.push_back(jobRow(jobs[i], i, keys, best));
        }
        rowsHtml += detail::renderTemplate("gallery_job_rows.mustache", {{"rows", std::move(rows)}});
    }
    return {{"count", jobs.size()},
            {"param_heads", std::move(paramHeads)},
            {"metric_heads", std::move(metricHeads)},
            {"rows", std::move(rowsHtml)}};
}

json failedView(const json &results, const std::vector<std::string> &keys) {
    const json &jobs = field(results, "jobs");
    std::vector<size_t> failed;
    for (size_t i = 0; i < jobs.size(); ++i) {
        if (text(field(jobs[i], "status")) == "failed") {
            failed.push_back(i);
        }
    }
    const size_t listed = jobs.size() > kPagedThreshold ? std::min(failed.size(), kFailedListed) : failed.size();
    json rows = json::array();
    for (size_t n = 0; n < listed; ++n) {
        const json &r = jobs[failed[n]];
        const std::string log = jobPath(r, "log");
        rows.push_back({{"id", text(field(r, "id"))},
                        {"map", text(field(r, "map"))},
                        {"values", valuesCaption(r, keys)},
                        {"exit_code", text(field(r, "exit_code"))},
                        {"error", text(field(r, "error"))},
                        {"log", log.empty() ? "" : urlPath(log)}});
    }
    return {{"count", failed.size()},
            {"table", failed.empty() ? json(false) : json{{"rows", std::move(rows)}}},
            {"more", listed < failed.size() ? json(failed.size() - listed) : json(false)}};
}

} // namespace

const std::vector<Metric> &galleryMetrics() {
    static const std::vector<Metric> kMetrics = {{"f1_per_room", "F1 per room", true},
                                                 {"recall_per_room", "recall per room", true},
                                                 {"precision_per_room", "precision per room", true},
                                                 {"recall_pixel", "recall (pixels)", true},
                                                 {"precision_pixel", "precision (pixels)", true},
                                                 {"room_f1", "room F1 (one-to-one, IoU > 0.5)", true},
                                                 {"areas", "areas", true},
                                                 {"passages", "passages", true},
                                                 {"rooms", "alpha rooms", true},
                                                 {"topology_edges", "Topology Graph edges", true},
                                                 {"alpha_radius_m", "α radius [m]", true},
                                                 {"time_total_ms", "pipeline time [ms]", false},
                                                 {"elapsed_s", "job wall time [s]", false}};
    return kMetrics;
}

double metricValue(const json &row, const std::string &metric) {
    if (metric == "f1_per_room") {
        const double r = metricValue(row, "recall_per_room");
        const double p = metricValue(row, "precision_per_room");
        return std::isfinite(r) && std::isfinite(p) ? (r + p > 0 ? 2 * r * p / (r + p) : 0.0) : kNaN;
    }
    if (isScoreMetric(metric)) {
        return numField(field(row, "scores"), metric);
    }
    if (metric == "time_total_ms") {
        return numField(field(row, "timings"), "total");
    }
    if (metric == "alpha_radius_m") {
        return numField(field(row, "alpha"), "radius_m");
    }
    if (metric == "elapsed_s") {
        return numField(row, "elapsed_s");
    }
    return numField(field(row, "counts"), metric);
}

int bestJob(const json &results, const std::string &map, const std::string &metric) {
    const auto &ms = galleryMetrics();
    const auto it = std::find_if(ms.begin(), ms.end(), [&](const Metric &m) { return m.key == metric; });
    const bool higher = it == ms.end() || it->higherIsBetter;
    int best = -1;
    double bestV = 0.0;
    const json &jobs = field(results, "jobs");
    for (size_t i = 0; i < jobs.size(); ++i) {
        if (text(field(jobs[i], "map")) != map || text(field(jobs[i], "status")) != "ok") {
            continue;
        }
        const double v = metricValue(jobs[i], metric);
        if (std::isfinite(v) && (best < 0 || (higher ? v > bestV : v < bestV))) {
            best = static_cast<int>(i);
            bestV = v;
        }
    }
    return best;
}

std::string resultsCsv(const json &results) {
    const std::vector<std::string> keys = paramKeys(results);
    const json &jobs = field(results, "jobs");
    std::vector<std::string> counts;
    std::vector<std::string> stages;
    std::vector<std::string> scores;
    auto addKeys = [](std::vector<std::string> &dst, const json &obj) {
        if (!obj.is_object()) {
            return;
        }
        for (const auto &[k, v] : obj.items()) {
            if (std::find(dst.begin(), dst.end(), k) == dst.end()) {
                dst.push_back(k);
            }
        }
    };
    for (const json &r : jobs) {
        addKeys(counts, field(r, "counts"));
        addKeys(stages, field(r, "timings"));
        addKeys(scores, field(r, "scores"));
    }
    // "total" last among the timings.
    std::stable_partition(stages.begin(), stages.end(), [](const std::string &s) { return s != "total"; });
    // The room-F1 scores come after f1_per_room, so the columns that were there before keep their order.
    std::vector<std::string> lateScores;
    for (const char *k : {"room_f1", "matched_rooms"}) {
        const auto it = std::find(scores.begin(), scores.end(), k);
        if (it != scores.end()) {
            scores.erase(it);
            lateScores.emplace_back(k);
        }
    }
    std::ostringstream o;
    o << "id,index,map,map_hash";
    for (const std::string &k : keys) {
        o << "," << csvField(k);
    }
    o << ",status,exit_code,error,elapsed_s,alpha_radius_m,alpha_source";
    for (const std::string &k : counts) {
        o << "," << csvField(k);
    }
    for (const std::string &k : stages) {
        o << "," << csvField("time_" + k + "_ms");
    }
    for (const std::string &k : scores) {
        o << "," << csvField(k);
    }
    if (!scores.empty() || !lateScores.empty()) {
        o << ",f1_per_room";
    }
    for (const std::string &k : lateScores) {
        o << "," << csvField(k);
    }
    o << ",dir\n";
    for (const json &r : jobs) {
        o << csvField(text(field(r, "id"))) << "," << text(field(r, "index")) << "," << csvField(text(field(r, "map")))
          << "," << text(field(r, "map_hash"));
        for (const std::string &k : keys) {
            o << "," << csvField(text(field(field(r, "params"), k)));
        }
        o << "," << csvField(text(field(r, "status"))) << "," << text(field(r, "exit_code")) << ","
          << csvField(text(field(r, "error"))) << "," << text(field(r, "elapsed_s")) << ","
          << text(field(field(r, "alpha"), "radius_m")) << "," << csvField(text(field(field(r, "alpha"), "source")));
        for (const std::string &k : counts) {
            o << "," << text(field(field(r, "counts"), k));
        }
        for (const std::string &k : stages) {
            o << "," << text(field(field(r, "timings"), k));
        }
        for (const std::string &k : scores) {
            o << "," << text(field(field(r, "scores"), k));
        }
        if (!scores.empty() || !lateScores.empty()) {
            const double f1 = metricValue(r, "f1_per_room");
            o << "," << (std::isfinite(f1) ? num(f1, 6) : "");
        }
        for (const std::string &k : lateScores) {
            o << "," << text(field(field(r, "scores"), k));
        }
        o << "," << csvField(text(field(r, "dir"))) << "\n";
    }
    return o.str();
}

std::string galleryHtml(const json &results) {
    const std::vector<std::string> keys = paramKeys(results);
    const std::vector<std::vector<std::string>> vals = paramValuesOf(results, keys);
    const std::vector<std::string> maps = mapsOf(results);
    const json &jobs = field(results, "jobs");
    const std::string metric = defaultMetric(results);
    const bool paged = jobs.size() > kPagedThreshold;
    const std::map<std::string, int> best = bestJobs(results, metric);
    std::map<std::string, std::vector<size_t>> byMap;
    for (size_t i = 0; i < jobs.size(); ++i) {
        byMap[text(field(jobs[i], "map"))].push_back(i);
    }
    size_t widest = 1; // cells of the largest map grid
    for (const auto &[m, js] : byMap) {
        widest = std::max(widest, js.size());
    }
    const size_t mapsPerPage = std::max<size_t>(1, kCellsPerPage / widest);
    std::map<std::string, int> byStatus;
    for (const json &r : jobs) {
        ++byStatus[text(field(r, "status"))];
    }

    json statuses = json::array();
    for (const auto &[s, n] : byStatus) {
        statuses.push_back({{"count", n}, {"badge", badge(s)}, {"first", statuses.empty()}});
    }
    json swept = json::array();
    for (size_t i = 0; i < keys.size(); ++i) {
        std::string set;
        for (size_t k = 0; k < vals[i].size(); ++k) {
            set += (k ? ", " : "") + vals[i][k];
        }
        swept.push_back({{"key", keys[i]}, {"set", "{" + set + "}"}, {"first", i == 0}});
    }
    std::string shardList;
    const json &shards = field(results, "shards");
    if (shards.is_array() && !(shards.size() == 1 && text(shards[0]) == "1/1")) {
        for (size_t i = 0; i < shards.size(); ++i) {
            shardList += (i ? ", " : "") + text(shards[i]);
        }
    }
    json metricOptions = json::array();
    for (const Metric &m : galleryMetrics()) {
        metricOptions.push_back(
            {{"key", m.key}, {"label", m.label}, {"higher", m.higherIsBetter}, {"selected", m.key == metric}});
    }
    // One map's grid at a time (a 10,000-job sweep's page is never one view).
    std::string grids;
    static const std::vector<size_t> kNone;
    for (const std::string &m : maps) {
        const auto js = byMap.find(m);
        const auto b = best.find(m);
        json grid = gridView(results, m, js == byMap.end() ? kNone : js->second, keys, vals, metric,
                             b == best.end() ? -1 : b->second);
        grid["paged"] = paged;
        grid["lazy"] = jobs.size() > kLazyThreshold;
        grids += detail::renderTemplate("gallery_grid.mustache", grid);
    }

    // What the page's script works on: the metrics, and per job its map, status, caption and metric values.
    json data = {{"metrics", json::array()}, {"jobs", json::array()}, {"paged", paged}};
    if (paged) {
        data["mapsPerPage"] = mapsPerPage;
        data["rowsPerPage"] = kRowsPerPage;
        data["maps"] = maps;
    }
    for (const Metric &m : galleryMetrics()) {
        data["metrics"].push_back({{"key", m.key}, {"label", m.label}, {"higher", m.higherIsBetter}});
    }
    for (const json &r : jobs) {
        json mv = json::object();
        for (const Metric &m : galleryMetrics()) {
            const double v = metricValue(r, m.key);
            if (std::isfinite(v)) {
                mv[m.key] = v;
            }
        }
        json dj = {{"map", text(field(r, "map"))},
                   {"status", text(field(r, "status"))},
                   {"label", valuesCaption(r, keys)},
                   {"m", mv}};
        const std::string cmp = jobPath(r, "cmp");
        if (!cmp.empty() && text(field(r, "status")) == "ok") {
            dj["cmp"] = urlPath(cmp);
        }
        data["jobs"].push_back(dj);
    }

    const json view = {{"job_count", jobs.size()},
                       {"map_count", maps.size()},
                       {"one_map", maps.size() == 1},
                       {"statuses", std::move(statuses)},
                       {"swept", std::move(swept)},
                       {"shards", shardList},
                       {"metric", metric},
                       {"metrics", std::move(metricOptions)},
                       {"maps", maps},
                       {"paged", paged},
                       {"maps_per_page", mapsPerPage},
                       {"rows_per_page", kRowsPerPage},
                       {"grids", std::move(grids)},
                       {"failed", failedView(results, keys)},
                       {"jobs", jobsView(results, keys, best)},
                       {"data", detail::scriptJson(data)}};
    return detail::renderTemplate("gallery.html.mustache", view);
}

void writeSweepOutputs(const json &results, const std::string &dir) {
    ensureDir(dir);
    writeFileAtomic(dir + "/results.json", results.dump(1, ' ', false, json::error_handler_t::replace) + "\n");
    writeFileAtomic(dir + "/results.csv", resultsCsv(results));
    writeFileAtomic(dir + "/index.html", galleryHtml(results));
}

json mergeSweeps(const std::vector<std::string> &dirs, const std::string &outDir) {
    json merged = {{"format", "areagraph-sweep"},
                   {"version", 1},
                   {"params", json::array()},
                   {"maps", json::array()},
                   {"shards", json::array()}};
    std::vector<std::string> keys;
    std::map<std::string, json> byId;
    auto rank = [](const json &row) {
        const std::string s = text(field(row, "status"));
        return s == "ok" ? 2 : s == "failed" ? 1 : 0;
    };
    for (size_t d = 0; d < dirs.size(); ++d) {
        const std::string path = dirs[d] + "/results.json";
        json doc;
        try {
            doc = json::parse(readFile(path));
        } catch (const json::exception &e) {
            throw InputError("gallery: " + path + ": not valid JSON (" + e.what() + ")");
        }
        if (text(field(doc, "format")) != "areagraph-sweep" || !field(doc, "jobs").is_array()) {
            throw InputError("gallery: " + path + ": not a sweep results.json (format areagraph-sweep)");
        }
        std::vector<std::string> dkeys;
        for (const json &p : field(doc, "params")) {
            dkeys.push_back(text(field(p, "key")));
        }
        if (d == 0) {
            keys = dkeys;
            merged["params"] = field(doc, "params");
        } else if (dkeys != keys) {
            throw InputError("gallery: " + path + ": swept parameters differ from those in " + dirs[0] +
                             "/results.json");
        } else {
            for (size_t i = 0; i < keys.size(); ++i) { // union of values, first-seen order
                json &mv = merged["params"][i]["values"];
                for (const json &v : doc["params"][i]["values"]) {
                    if (std::find(mv.begin(), mv.end(), v) == mv.end()) {
                        mv.push_back(v);
                    }
                }
            }
        }
        for (const json &m : field(doc, "maps")) {
            if (std::find(merged["maps"].begin(), merged["maps"].end(), m) == merged["maps"].end()) {
                merged["maps"].push_back(m);
            }
        }
        for (const json &s : field(doc, "shards")) {
            merged["shards"].push_back(s);
        }
        // A `sweep --slurm` folder: its plan lists every job, so those of a task that never ran are not lost.
        json rowsIn = doc["jobs"];
        const std::string planPath = dirs[d] + "/slurm/plan.json";
        std::error_code pec;
        if (fs::is_regular_file(planPath, pec)) {
            json plan;
            try {
                plan = json::parse(readFile(planPath));
            } catch (const json::exception &e) {
                throw InputError("gallery: " + planPath + ": not valid JSON (" + e.what() + ")");
            }
            std::vector<std::string> pkeys;
            for (const json &p : field(plan, "params")) {
                pkeys.push_back(text(field(p, "key")));
            }
            if (pkeys == dkeys && field(plan, "jobs").is_array()) {
                for (const json &row : plan["jobs"]) {
                    rowsIn.push_back(row);
                }
                if (field(plan, "slurm").is_object() && dirs.size() == 1) {
                    merged["slurm"] = plan["slurm"];
                }
            }
        }
        for (json row : rowsIn) {
            const std::string jobDir = dirs[d] + "/" + text(field(row, "dir"));
            if (rank(row) < 2) {
                // The marker is written before results.json; it may be newer (a shard still running).
                json marker;
                try {
                    marker = json::parse(readFile(jobDir + "/job.json"));
                } catch (const std::exception &) {
                    marker = json();
                }
                if (marker.is_object() && text(field(marker, "id")) == text(field(row, "id")) &&
                    rank(marker) > rank(row)) {
                    row = marker;
                }
            }
            row["dir"] = detail::relativePath(jobDir, outDir);
            const std::string id = text(field(row, "id"));
            const auto it = byId.find(id);
            if (it == byId.end() || rank(row) > rank(it->second)) {
                byId[id] = row;
            }
        }
        // Shards that shared one output folder overwrite each other's results.json, but every job folder keeps
        // its job.json marker: finished jobs of the same sweep found only there are merged too.
        std::error_code ec;
        for (const auto &entry : fs::directory_iterator(dirs[d], ec)) {
            const fs::path marker = entry.path() / "job.json";
            std::error_code mec;
            if (!entry.is_directory(mec) || !fs::is_regular_file(marker, mec)) {
                continue;
            }
            json row;
            try {
                row = json::parse(readFile(marker.string()));
            } catch (const std::exception &) {
                continue;
            }
            const std::string id = text(field(row, "id"));
            if (!row.is_object() || id.empty() || byId.count(id) || !field(row, "params").is_object()) {
                continue;
            }
            std::vector<std::string> rkeys;
            for (const auto &[k, v] : row["params"].items()) {
                rkeys.push_back(k);
            }
            std::vector<std::string> sortedKeys = keys;
            std::sort(sortedKeys.begin(), sortedKeys.end());
            if (rkeys != sortedKeys) {
                continue; // a job of another sweep that happens to live in this folder
            }
            row["dir"] = detail::relativePath(entry.path().string(), outDir);
            byId[id] = row;
        }
    }
    std::vector<json> rows;
    for (auto &[id, row] : byId) {
        rows.push_back(row);
    }
    std::stable_sort(rows.begin(), rows.end(), [](const json &a, const json &b) {
        const double ia = numField(a, "index");
        const double ib = numField(b, "index");
        return ia != ib ? ia < ib : text(field(a, "id")) < text(field(b, "id"));
    });
    merged["jobs"] = json(rows);
    return merged;
}

int markUnfinishedFailed(json &results) {
    const json &slurm = field(results, "slurm");
    const int tasks = field(slurm, "tasks").is_number_integer() ? slurm["tasks"].get<int>() : 0;
    const std::string array = text(field(slurm, "array_job"));
    int marked = 0;
    if (!field(results, "jobs").is_array()) {
        return 0;
    }
    for (json &row : results["jobs"]) {
        const std::string status = text(field(row, "status"));
        if (status != "pending" && status != "running") {
            continue;
        }
        std::string why = "not finished when the sweep ended";
        if (tasks > 0 && field(row, "index").is_number_integer()) {
            const int task = slurmTaskOf(row["index"].get<int>(), tasks);
            why = "not finished: Slurm array task " + std::to_string(task) + " (shard " + std::to_string(task + 1) +
                  "/" + std::to_string(tasks) +
                  ") ended before this job did (cancelled, out of time or memory, or "
                  "its node failed)";
            if (!array.empty()) {
                why += "; its log: slurm/sweep_" + array + "_" + std::to_string(task) + ".out";
            }
        }
        row["status"] = "failed";
        row["error"] = why + "; submit the same sweep again to run it";
        ++marked;
    }
    return marked;
}

} // namespace ag::report
