// results.csv and index.html of a sweep, both generated from the results.json document; shard merging.
#include "ag/report/gallery.hpp"

#include "ag/errors.hpp"
#include "ag/fs_util.hpp"
#include "ag/report/slurm.hpp"
#include "html_util.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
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

std::string statusBadge(const std::string &status) {
    const std::string cls = status == "ok" ? "ok" : status == "failed" ? "failed" : "pending";
    return "<span class=\"badge " + cls + "\">" + esc(status) + "</span>";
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

void cellHtml(std::ostringstream &o, const json &row, int index, const std::vector<std::string> &keys, bool best,
              bool lazy) {
    const std::string status = text(field(row, "status"));
    o << "<td class=\"cell " << esc(status) << (best ? " best" : "") << "\" data-job=\"" << index << "\">";
    o << "<div class=\"bestmark\">★ best</div>";
    const std::string cmp = jobPath(row, "cmp");
    if (status == "ok" && !cmp.empty()) {
        // Stable colours (compare.hpp): the same room has the same colour in every cell of a map. A click zooms.
        o << "<a class=\"zoom\" href=\"" << urlPath(cmp) << "\" title=\"zoom (areas in the colours of "
          << esc(text(field(row, "cmp_ref"))) << ")\"><img class=\"cmp\" src=\"" << urlPath(cmp) << "\" alt=\""
          << esc(text(field(row, "id"))) << "\"" << (lazy ? " loading=\"lazy\"" : "") << "></a>";
    } else if (status == "ok") {
        std::string thumb = jobPath(row, "thumb");
        const std::string fig = jobPath(row, "figure");
        if (thumb.empty()) {
            thumb = fig;
        }
        if (!thumb.empty()) {
            o << "<a href=\"" << urlPath(fig.empty() ? thumb : fig) << "\" title=\"open the full figure\"><img src=\""
              << urlPath(thumb) << "\" alt=\"" << esc(text(field(row, "id"))) << "\""
              << (lazy ? " loading=\"lazy\"" : "") << "></a>";
        } else {
            o << "<div class=\"nofig\">no figure</div>";
        }
    } else {
        o << "<div class=\"failbox\">" << statusBadge(status);
        if (status == "failed") {
            o << " exit " << esc(text(field(row, "exit_code"))) << "<br>" << esc(text(field(row, "error")));
        }
        o << "</div>";
    }
    o << "<div class=\"cap\"><div class=\"vals\">" << esc(valuesCaption(row, keys)) << "</div>";
    const std::string sl = scoreLine(row);
    if (!sl.empty()) {
        o << "<div class=\"sc\">" << esc(sl) << "</div>";
    }
    if (status == "ok") {
        const json &c = field(row, "counts");
        o << "<div>" << esc(text(field(c, "areas"))) << " areas · " << esc(text(field(c, "passages")))
          << " passages · α " << esc(fmtMetric(metricValue(row, "alpha_radius_m"))) << " m</div>";
    }
    o << "<div class=\"mv\"></div><div class=\"links\">";
    if (!cmp.empty() && status == "ok") {
        o << "<label class=\"pick\"><input type=\"checkbox\" class=\"cmp-pick\" value=\"" << index
          << "\"> compare</label> · ";
    }
    bool first = true;
    for (const auto &[key, label] : std::vector<std::pair<std::string, std::string>>{
             {"figure", "figure"}, {"svg", "svg"}, {"report", "report"}, {"log", "log"}}) {
        const std::string p = jobPath(row, key);
        if (!p.empty()) {
            o << (first ? "" : " · ") << "<a href=\"" << urlPath(p) << "\">" << label << "</a>";
            first = false;
        }
    }
    o << "</div></div></td>";
}

void mapGrid(std::ostringstream &o, const json &results, const std::string &map, const std::vector<size_t> &mapJobs,
             const std::vector<std::string> &keys, const std::vector<std::vector<std::string>> &vals,
             const std::string &metric, int best, bool lazy) {
    const json &jobs = field(results, "jobs");
    std::map<std::string, int> byValues; // "v1\x1fv2..." -> job index
    for (const size_t i : mapJobs) {
        std::string k;
        for (const std::string &key : keys) {
            k += text(field(field(jobs[i], "params"), key)) + '\x1f';
        }
        byValues.emplace(k, static_cast<int>(i));
    }
    // Rows: values of the first parameter; columns: combinations of the others (one row when there is one).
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
    o << "<h2 id=\"map-" << esc(map) << "\">" << esc(map) << "</h2>\n<p class=\"muted bestline\" data-best-map=\""
      << esc(map) << "\">";
    if (best >= 0) {
        const auto &ms = galleryMetrics();
        const auto it = std::find_if(ms.begin(), ms.end(), [&](const Metric &m) { return m.key == metric; });
        o << "best by " << esc(it == ms.end() ? metric : it->label) << ": "
          << esc(valuesCaption(jobs[static_cast<size_t>(best)], keys)) << " ("
          << fmtMetric(metricValue(jobs[static_cast<size_t>(best)], metric)) << ")";
    }
    o << "</p>\n<div class=\"gridwrap\"><table class=\"grid\">\n<tr><th class=\"corner\">";
    if (nRowKeys) {
        o << esc(keys[0]) << " ↓";
    }
    if (keys.size() > nRowKeys) {
        o << (nRowKeys ? "<br>" : "");
        for (size_t i = nRowKeys; i < keys.size(); ++i) {
            o << (i > nRowKeys ? ", " : "") << esc(keys[i]);
        }
        o << " →";
    }
    o << "</th>";
    for (const auto &cc : colCombos) {
        o << "<th class=\"colh\">";
        for (size_t i = 0; i < cc.size(); ++i) {
            o << (i ? "<br>" : "") << esc(shortKey(keys[nRowKeys + i])) << " = " << esc(cc[i]);
        }
        o << "</th>";
    }
    o << "</tr>\n";
    for (const auto &rc : rowCombos) {
        o << "<tr><th class=\"rowh\">";
        if (!rc.empty()) {
            o << esc(shortKey(keys[0])) << " = " << esc(rc[0]);
        }
        o << "</th>";
        for (const auto &cc : colCombos) {
            std::string k;
            for (const std::string &v : rc) {
                k += v + '\x1f';
            }
            for (const std::string &v : cc) {
                k += v + '\x1f';
            }
            const auto it = byValues.find(k);
            if (it == byValues.end()) {
                o << "<td class=\"cell missing\"><div class=\"failbox\">not run</div></td>";
            } else {
                cellHtml(o, jobs[static_cast<size_t>(it->second)], it->second, keys, it->second == best, lazy);
            }
        }
        o << "</tr>\n";
    }
    o << "</table></div>\n";
}

void jobsTable(std::ostringstream &o, const json &results, const std::vector<std::string> &keys,
               const std::map<std::string, int> &best, bool paged) {
    const json &jobs = field(results, "jobs");
    const std::vector<std::pair<std::string, std::string>> cols = {{"f1_per_room", "F1 room"},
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
    o << "<h2 id=\"all-jobs\">All jobs (" << jobs.size() << ")</h2>\n<p class=\"muted\">Click a column header to "
      << "sort.";
    if (paged) {
        o << " " << kRowsPerPage << " rows per page.";
    }
    o << "</p>\n<div class=\"pager\" id=\"rows-pager\"></div>\n<div class=\"gridwrap\"><table class=\"t sortable\" "
         "id=\"jobs\">\n<thead><tr><th>#</th><th>map</th>";
    for (const std::string &k : keys) {
        o << "<th>" << esc(shortKey(k)) << "</th>";
    }
    o << "<th>status</th>";
    for (const auto &c : cols) {
        o << "<th>" << esc(c.second) << "</th>";
    }
    o << "<th>links</th><th>error</th></tr></thead>\n<tbody>\n";
    if (paged) {
        o << "</tbody></table></div>\n<template id=\"job-rows\">\n"; // rows enter the table a page at a time
    }
    for (size_t i = 0; i < jobs.size(); ++i) {
        const json &r = jobs[i];
        const std::string map = text(field(r, "map"));
        const auto bi = best.find(map);
        const bool isBest = bi != best.end() && bi->second == static_cast<int>(i);
        o << "<tr data-job=\"" << i << "\"" << (isBest ? " class=\"best\"" : "") << "><td class=\"n\" data-v=\""
          << text(field(r, "index")) << "\">" << text(field(r, "index")) << "</td><td>" << esc(map) << "</td>";
        for (const std::string &k : keys) {
            const std::string v = text(field(field(r, "params"), k));
            o << "<td class=\"n\" data-v=\"" << esc(v) << "\">" << esc(v) << "</td>";
        }
        o << "<td>" << statusBadge(text(field(r, "status"))) << "</td>";
        for (const auto &c : cols) {
            const double v = metricValue(r, c.first);
            o << "<td class=\"n\" data-v=\"" << (std::isfinite(v) ? num(v, 6) : "") << "\">" << fmtMetric(v) << "</td>";
        }
        o << "<td class=\"links\">";
        bool first = true;
        for (const char *key : {"figure", "report", "log"}) {
            const std::string p = jobPath(r, key);
            if (!p.empty()) {
                o << (first ? "" : " · ") << "<a href=\"" << urlPath(p) << "\">" << key << "</a>";
                first = false;
            }
        }
        const std::string err = text(field(r, "error"));
        o << "</td><td class=\"err\" title=\"" << esc(err) << "\">" << esc(err) << "</td></tr>\n";
    }
    o << (paged ? "</template>\n" : "</tbody></table></div>\n");
}

void failedList(std::ostringstream &o, const json &results, const std::vector<std::string> &keys) {
    const json &jobs = field(results, "jobs");
    std::vector<size_t> failed;
    for (size_t i = 0; i < jobs.size(); ++i) {
        if (text(field(jobs[i], "status")) == "failed") {
            failed.push_back(i);
        }
    }
    o << "<h2 id=\"failed\">Failed jobs (" << failed.size() << ")</h2>\n";
    if (failed.empty()) {
        o << "<p class=\"muted\">None.</p>\n";
        return;
    }
    o << "<table class=\"t\" id=\"failed-jobs\">\n<tr><th>job</th><th>map</th><th>values</th><th>exit</th><th>error"
         "</th><th>log</th></tr>\n";
    const size_t listed = jobs.size() > kPagedThreshold ? std::min(failed.size(), kFailedListed) : failed.size();
    for (size_t n = 0; n < listed; ++n) {
        const json &r = jobs[failed[n]];
        const std::string log = jobPath(r, "log");
        o << "<tr><td><code>" << esc(text(field(r, "id"))) << "</code></td><td>" << esc(text(field(r, "map")))
          << "</td><td>" << esc(valuesCaption(r, keys)) << "</td><td class=\"n\">" << esc(text(field(r, "exit_code")))
          << "</td><td class=\"err\">" << esc(text(field(r, "error"))) << "</td><td>"
          << (log.empty() ? "" : "<a href=\"" + urlPath(log) + "\">stderr</a>") << "</td></tr>\n";
    }
    o << "</table>\n";
    if (listed < failed.size()) {
        o << "<p class=\"muted\">… and " << failed.size() - listed
          << " more: sort the table below by status, or see results.csv.</p>\n";
    }
}

const char *kGalleryCss = R"CSS(
.controls { position: sticky; top: 0; z-index: 5; display: flex; flex-wrap: wrap; gap: 6px 18px; align-items: center;
            padding: 8px 12px; background: var(--panel); border: 1px solid var(--line); border-radius: 6px; }
.controls select, .controls input { font: inherit; }
.controls input[type=number] { width: 7em; }
.gridwrap { overflow-x: auto; }
table.grid { border-collapse: separate; border-spacing: 8px; margin-left: -8px; }
table.grid th { font-weight: 600; font-size: 13px; color: var(--muted); text-align: center; padding: 2px 4px; }
table.grid th.rowh { text-align: right; white-space: nowrap; }
table.grid th.corner { text-align: left; font-weight: 400; }
td.cell { position: relative; vertical-align: top; width: 250px; padding: 6px; background: #fff;
          border: 2px solid var(--line); border-radius: 8px; }
td.cell img { display: block; width: 100%; height: auto; border-radius: 4px; background: #fff; }
td.cell .cap { font-size: 12px; line-height: 1.35; margin-top: 4px; }
td.cell .vals { font-weight: 600; }
td.cell .sc { color: var(--good); }
td.cell .mv:empty { display: none; }
td.cell .mv { font-weight: 600; }
td.cell.failed { border-color: #f1b5ae; background: var(--badbg); }
td.cell.missing, td.cell.pending, td.cell.running { background: var(--panel); }
td.cell .failbox { min-height: 80px; font-size: 12px; color: var(--bad); word-break: break-word; }
td.cell .nofig { min-height: 80px; color: var(--muted); }
td.cell .bestmark { display: none; position: absolute; top: -11px; right: 8px; background: #f5b400; color: #222;
                    font-size: 11px; font-weight: 700; padding: 1px 7px; border-radius: 9px; }
td.cell.best { border-color: #f5b400; box-shadow: 0 0 0 2px #f5b400; }
td.cell.best .bestmark { display: block; }
td.cell.dim { opacity: 0.25; }
tr.best td { background: #fff7d6; }
table.sortable th { cursor: pointer; user-select: none; }
table.sortable td.links { white-space: nowrap; }
table.sortable td.err { max-width: 240px; font-size: 12px; white-space: nowrap; overflow: hidden;
                       text-overflow: ellipsis; }
#failed-jobs td.err { max-width: 520px; font-size: 12px; }
table.sortable th.asc::after { content: " ▲"; }
.pager:empty { display: none; }
td.cell img.cmp { image-rendering: pixelated; }
td.cell label.pick { white-space: nowrap; }
#mean-row td.best { background: #fff7d6; font-weight: 700; }
#compare { position: fixed; left: 12px; right: 12px; bottom: 12px; z-index: 20; max-height: 70vh; overflow: auto;
           background: #fff; border: 2px solid var(--line); border-radius: 8px; padding: 8px 12px;
           box-shadow: 0 4px 24px rgba(0, 0, 0, 0.25); }
#compare .cmphead { display: flex; gap: 14px; align-items: center; flex-wrap: wrap; margin-bottom: 6px; }
#cmp-body { display: flex; gap: 12px; align-items: flex-start; }
#cmp-body figure { margin: 0; min-width: 0; max-width: 49%; }
#cmp-body figcaption { font-size: 12px; font-weight: 600; }
#cmp-body img { max-width: 100%; max-height: 52vh; width: auto; height: auto; display: block;
                image-rendering: pixelated; }
#cmp-body .stack { position: relative; display: inline-block; }
#cmp-body .stack img + img { position: absolute; left: 0; top: 0; mix-blend-mode: difference; }
#zoom { position: fixed; inset: 0; z-index: 30; background: rgba(0, 0, 0, 0.8); display: flex;
        align-items: center; justify-content: center; cursor: zoom-out; }
#zoom[hidden] { display: none; }
#zoom img { max-width: 96vw; max-height: 96vh; image-rendering: pixelated; background: #fff; }
.pager { display: flex; gap: 10px; align-items: center; margin: 8px 0; font-size: 14px; }
.pager button { font: inherit; padding: 2px 10px; }
table.sortable th.desc::after { content: " ▼"; }
)CSS";

const char *kGalleryJs = R"JS(
(function () {
  var data = JSON.parse(document.getElementById('ag-data').textContent);
  var metrics = data.metrics, jobs = data.jobs, paged = !!data.paged;
  var sel = document.getElementById('metric'), thr = document.getElementById('threshold');
  var hide = document.getElementById('hidefail');
  var table = document.getElementById('jobs'), body = table.tBodies[0];
  // Every row of the jobs table; a paged gallery keeps them in a <template> and shows one page at a time.
  var rowTpl = document.getElementById('job-rows');
  var rows = Array.prototype.slice.call((rowTpl ? rowTpl.content : body).querySelectorAll('tr'));
  var rowPage = 0, mapPage = 0, pass = [];
  function def(k) { for (var i = 0; i < metrics.length; i++) { if (metrics[i].key === k) { return metrics[i]; } } return null; }
  function fmt(v) {
    if (typeof v !== 'number' || !isFinite(v)) { return '\u2013'; }
    var a = Math.abs(v);
    if (Number.isInteger(v)) { return String(v); }
    return v.toFixed(a >= 100 ? 0 : a >= 10 ? 1 : 3);
  }
  function pager(id, page, pages, label, go) {
    var el = document.getElementById(id);
    if (!el) { return; }
    el.textContent = '';
    if (pages <= 1) { return; }
    function button(text, to, off) {
      var b = document.createElement('button');
      b.type = 'button'; b.textContent = text; b.disabled = off;
      b.addEventListener('click', function () { go(to); });
      el.appendChild(b);
    }
    button('\u2039 previous', page - 1, page === 0);
    var span = document.createElement('span');
    span.textContent = label + ' (page ' + (page + 1) + ' of ' + pages + ')';
    el.appendChild(span);
    button('next \u203a', page + 1, page >= pages - 1);
  }
  function renderRows() {
    if (!paged) { rows.forEach(function (r) { r.style.display = pass[+r.getAttribute('data-job')] ? '' : 'none'; }); return; }
    var shown = rows.filter(function (r) { return pass[+r.getAttribute('data-job')]; });
    var per = data.rowsPerPage, pages = Math.max(1, Math.ceil(shown.length / per));
    rowPage = Math.min(rowPage, pages - 1);
    var part = shown.slice(rowPage * per, (rowPage + 1) * per);
    body.textContent = '';
    part.forEach(function (r) { body.appendChild(r); });
    pager('rows-pager', rowPage, pages, 'rows ' + (shown.length ? rowPage * per + 1 : 0) + '\u2013' +
          (rowPage * per + part.length) + ' of ' + shown.length, function (p) { rowPage = p; renderRows(); });
  }
  function renderGrids() {
    var host = document.getElementById('grids');
    var tpls = document.querySelectorAll('template.mapgrid'), per = data.mapsPerPage;
    var pages = Math.max(1, Math.ceil(tpls.length / per));
    mapPage = Math.max(0, Math.min(mapPage, pages - 1));
    host.textContent = '';
    for (var i = mapPage * per; i < Math.min(tpls.length, (mapPage + 1) * per); i++) {
      host.appendChild(document.importNode(tpls[i].content, true));
    }
    pager('maps-pager', mapPage, pages, 'maps ' + (mapPage * per + 1) + '\u2013' +
          Math.min(tpls.length, (mapPage + 1) * per) + ' of ' + tpls.length, function (p) { mapPage = p; renderGrids(); });
    update();
  }
  function update() {
    var k = sel.value, md = def(k), higher = !md || md.higher, t = parseFloat(thr.value);
    document.getElementById('thr-label').textContent = higher ? 'at least' : 'at most';
    var best = {}, shown = 0;
    jobs.forEach(function (j, i) {
      var v = k ? j.m[k] : undefined, ok = true;
      if (k && isFinite(t)) { ok = typeof v === 'number' && (higher ? v >= t : v <= t); }
      if (hide.checked && j.status !== 'ok') { ok = false; }
      pass[i] = ok;
      if (ok) { shown++; }
      if (j.status !== 'ok' || typeof v !== 'number') { return; }
      var b = best[j.map];
      if (b === undefined || (higher ? v > jobs[b].m[k] : v < jobs[b].m[k])) { best[j.map] = i; }
    });
    function mark(el) {
      var i = +el.getAttribute('data-job'), j = jobs[i], v = k ? j.m[k] : undefined;
      el.classList.toggle('best', best[j.map] === i);
      if (el.tagName !== 'TR') { el.classList.toggle('dim', !pass[i]); }
      var mv = el.querySelector('.mv');
      if (mv) { mv.textContent = k && j.status === 'ok' ? md.label + ': ' + fmt(v) : ''; }
    }
    document.querySelectorAll('td.cell[data-job]').forEach(mark);
    rows.forEach(mark);
    renderRows();
    document.getElementById('shown').textContent = shown + ' of ' + jobs.length + ' jobs shown';
    document.querySelectorAll('[data-best-map]').forEach(function (el) {
      var b = best[el.getAttribute('data-best-map')];
      el.textContent = (b === undefined || !md) ? (k ? 'no job has ' + md.label : 'pick a metric to mark the best cell')
        : 'best by ' + md.label + ': ' + jobs[b].label + ' (' + fmt(jobs[b].m[k]) + ')';
    });
  }
  [sel, thr, hide].forEach(function (el) {
    el.addEventListener('input', function () { rowPage = 0; update(); });
    el.addEventListener('change', function () { rowPage = 0; update(); });
  });
  table.querySelectorAll('thead th').forEach(function (th, col) {
    th.addEventListener('click', function () {
      var asc = !th.classList.contains('asc');
      table.querySelectorAll('thead th').forEach(function (h) { h.classList.remove('asc', 'desc'); });
      th.classList.add(asc ? 'asc' : 'desc');
      function key(r) {
        var c = r.cells[col], v = c.getAttribute('data-v');
        if (v !== null) { return v === '' ? null : (isNaN(+v) ? v : +v); }
        return c.textContent;
      }
      rows.sort(function (a, b) {
        var x = key(a), y = key(b);
        if (x === y) { return 0; }
        if (x === null) { return 1; }
        if (y === null) { return -1; }
        var r = (typeof x === 'number' && typeof y === 'number') ? x - y : String(x).localeCompare(String(y));
        return asc ? r : -r;
      });
      if (paged) { rowPage = 0; renderRows(); } else { rows.forEach(function (r) { body.appendChild(r); }); }
    });
  });
  var jump = document.getElementById('mapjump');
  if (jump) {
    jump.addEventListener('change', function () {
      var i = data.maps.indexOf(jump.value);
      if (i < 0) { return; }
      mapPage = Math.floor(i / data.mapsPerPage);
      renderGrids();
      var h = document.getElementById('map-' + jump.value);
      if (h) { h.scrollIntoView(); }
    });
  }
  // Mean over all maps, per parameter value (the labels of the first map's jobs, in job order).
  function renderMeans(k, md) {
    var tbl = document.getElementById('mean-row');
    if (!tbl) { return; }
    var order = [], sum = {}, cnt = {};
    jobs.forEach(function (j) {
      if (!(j.label in sum)) { order.push(j.label); sum[j.label] = 0; cnt[j.label] = 0; }
      var v = k ? j.m[k] : undefined;
      if (j.status === 'ok' && typeof v === 'number') { sum[j.label] += v; cnt[j.label]++; }
    });
    var best = -1, higher = !md || md.higher;
    order.forEach(function (l, i) {
      if (!cnt[l]) { return; }
      var m = sum[l] / cnt[l], b = best >= 0 ? sum[order[best]] / cnt[order[best]] : 0;
      if (best < 0 || (higher ? m > b : m < b)) { best = i; }
    });
    var h = '<tr><th>' + (md ? md.label : 'pick a metric') + '</th>';
    order.forEach(function (l) { h += '<th>' + l.replace(/&/g, '&amp;').replace(/</g, '&lt;') + '</th>'; });
    h += '</tr><tr><th>mean over all maps</th>';
    order.forEach(function (l, i) {
      h += '<td class="n' + (i === best ? ' best' : '') + '" data-label="' + l.replace(/"/g, '&quot;') + '">' +
           (cnt[l] ? fmt(sum[l] / cnt[l]) + ' <span class="muted">(' + cnt[l] + ')</span>' : '\u2013') + '</td>';
    });
    tbl.innerHTML = h + '</tr>';
  }
  var baseUpdate = update;
  update = function () { baseUpdate(); var k = sel.value; renderMeans(k, def(k)); };
  // Compare two cells: tick "compare" on two; side by side, or their difference (equal pixels turn black).
  var picked = [];
  function renderCompare() {
    var box = document.getElementById('compare'), bodyEl = document.getElementById('cmp-body');
    if (picked.length < 2) { box.hidden = true; return; }
    var a = jobs[picked[0]], b = jobs[picked[1]];
    var mode = document.querySelector('input[name=cmpmode]:checked').value;
    var name = function (j) { return j.map + ': ' + j.label; };
    document.getElementById('cmp-names').textContent = name(a) + '  vs  ' + name(b);
    bodyEl.textContent = '';
    function fig(cap, srcs) {
      var f = document.createElement('figure'), c = document.createElement('figcaption'),
          s = document.createElement('div');
      c.textContent = cap; s.className = 'stack';
      srcs.forEach(function (src) { var im = document.createElement('img'); im.src = src; s.appendChild(im); });
      f.appendChild(c); f.appendChild(s); bodyEl.appendChild(f);
    }
    if (mode === 'diff') {
      fig('difference of ' + name(a) + ' and ' + name(b), [a.cmp, b.cmp]);
    } else {
      fig(name(a), [a.cmp]);
      fig(name(b), [b.cmp]);
    }
    document.getElementById('cmp-note').textContent = a.map !== b.map
      ? 'Different maps: their colours are matched to different reference runs.'
      : (mode === 'diff' ? 'Black where both cells agree; coloured where an area differs.' : '');
    box.hidden = false;
  }
  document.addEventListener('change', function (e) {
    var t = e.target;
    if (t.classList && t.classList.contains('cmp-pick')) {
      var i = +t.value, at = picked.indexOf(i);
      if (t.checked && at < 0) { picked.push(i); }
      if (!t.checked && at >= 0) { picked.splice(at, 1); }
      while (picked.length > 2) {
        var old = picked.shift();
        document.querySelectorAll('.cmp-pick[value="' + old + '"]').forEach(function (c) { c.checked = false; });
      }
      renderCompare();
    } else if (t.name === 'cmpmode') { renderCompare(); }
  });
  document.getElementById('cmp-close').addEventListener('click', function () {
    picked = [];
    document.querySelectorAll('.cmp-pick').forEach(function (c) { c.checked = false; });
    renderCompare();
  });
  var zoom = document.getElementById('zoom');
  document.addEventListener('click', function (e) {
    var a = e.target.closest ? e.target.closest('a.zoom') : null;
    if (!a) { return; }
    e.preventDefault();
    var img = zoom.querySelector('img') || zoom.appendChild(document.createElement('img'));
    img.alt = 'zoomed cell';
    img.src = a.getAttribute('href');
    zoom.hidden = false;
  });
  zoom.addEventListener('click', function () { zoom.hidden = true; });
  if (paged) { renderGrids(); } else { update(); }
})();
)JS";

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
    const bool lazy = jobs.size() > kLazyThreshold;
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

    std::ostringstream o;
    o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>areagraph sweep gallery"
      << "</title>\n<style>" << detail::baseCss() << kGalleryCss << "</style>\n</head>\n<body>\n";
    o << "<h1>Sweep gallery</h1>\n<p>" << jobs.size() << " jobs on " << maps.size() << " map"
      << (maps.size() == 1 ? "" : "s") << ": ";
    bool first = true;
    for (const auto &[s, n] : byStatus) {
        o << (first ? "" : ", ") << n << " " << statusBadge(s);
        first = false;
    }
    o << ". Swept: ";
    for (size_t i = 0; i < keys.size(); ++i) {
        o << (i ? "; " : "") << "<code>" << esc(keys[i]) << "</code> ∈ {";
        for (size_t k = 0; k < vals[i].size(); ++k) {
            o << (k ? ", " : "") << esc(vals[i][k]);
        }
        o << "}";
    }
    if (keys.empty()) {
        o << "nothing (default parameters)";
    }
    const json &shards = field(results, "shards");
    if (shards.is_array() && !(shards.size() == 1 && text(shards[0]) == "1/1")) {
        o << ". Shards: ";
        for (size_t i = 0; i < shards.size(); ++i) {
            o << (i ? ", " : "") << esc(text(shards[i]));
        }
    }
    o << ".</p>\n<p class=\"muted\">Data: <a href=\"results.csv\">results.csv</a> · <a href=\"results.json\">"
      << "results.json</a>. Click a picture to zoom (or, without comparison pictures, for the full figure); each "
         "caption links the run's report. Within a map the areas keep the colours of its first run, so the same "
         "room has the same colour in every cell; tick <i>compare</i> on two cells to see them side by side or as "
         "a difference.";
    if (metric.empty()) {
        o << " No ground truth was given, so no cell is marked best until you pick a metric.";
    }
    o << "</p>\n";

    o << "<div class=\"controls\"><label>metric <select id=\"metric\"><option value=\"\""
      << (metric.empty() ? " selected" : "") << ">(none)</option>";
    for (const Metric &m : galleryMetrics()) {
        o << "<option value=\"" << esc(m.key) << "\"" << (m.key == metric ? " selected" : "") << ">" << esc(m.label)
          << (m.higherIsBetter ? "" : " (lower is better)") << "</option>";
    }
    o << "</select></label><label><span id=\"thr-label\">at least</span> <input id=\"threshold\" type=\"number\" "
         "step=\"any\" placeholder=\"any\"></label><label><input type=\"checkbox\" id=\"hidefail\"> hide failed / "
         "pending</label><span class=\"muted\" id=\"shown\"></span>"
      << "<span><a href=\"#all-jobs\">all jobs</a> · <a href=\"#failed\">failed</a>";
    if (paged) {
        o << " · <label>map <select id=\"mapjump\">";
        for (const std::string &m : maps) {
            o << "<option>" << esc(m) << "</option>";
        }
        o << "</select></label>";
    } else {
        for (const std::string &m : maps) {
            o << " · <a href=\"#map-" << esc(m) << "\">" << esc(m) << "</a>";
        }
    }
    o << "</span></div>\n";

    o << "<h2 id=\"means\">Mean over all maps</h2>\n<p class=\"muted\">The metric above, averaged per parameter "
         "value over the maps where the job succeeded; the best mean is marked.</p>\n<div class=\"gridwrap\">"
         "<table class=\"t\" id=\"mean-row\"></table></div>\n"
      << "<div id=\"compare\" hidden><div class=\"cmphead\"><b>Compare</b> <span id=\"cmp-names\"></span> "
         "<label><input type=\"radio\" name=\"cmpmode\" value=\"side\" checked> side by side</label> <label>"
         "<input type=\"radio\" name=\"cmpmode\" value=\"diff\"> difference</label> <button type=\"button\" "
         "id=\"cmp-close\">close</button></div><div id=\"cmp-body\"></div><p class=\"muted\" id=\"cmp-note\"></p>"
         "</div>\n<div id=\"zoom\" hidden></div>\n";
    if (paged) {
        o << "<p class=\"muted\">" << maps.size() << " maps, " << mapsPerPage << " per page: the thumbnails of one "
          << "page load at a time.</p>\n<div class=\"pager\" id=\"maps-pager\"></div>\n<div id=\"grids\"></div>\n";
    }
    static const std::vector<size_t> kNone;
    for (const std::string &m : maps) {
        const auto js = byMap.find(m);
        const auto b = best.find(m);
        if (paged) {
            o << "<template class=\"mapgrid\" data-map=\"" << esc(m) << "\">\n";
        }
        mapGrid(o, results, m, js == byMap.end() ? kNone : js->second, keys, vals, metric,
                b == best.end() ? -1 : b->second, lazy);
        if (paged) {
            o << "</template>\n";
        }
    }
    failedList(o, results, keys);
    jobsTable(o, results, keys, best, paged);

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
    o << "<script type=\"application/json\" id=\"ag-data\">" << detail::scriptJson(data) << "</script>\n<script>"
      << kGalleryJs << "</script>\n</body>\n</html>\n";
    return o.str();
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
