// Headless Chromium loads index.html (sweep gallery) and report.html (one run) from disk: no console or script
// errors, every image loads, and a screenshot of each page is saved into <build>/browser-artifacts/.
//
// How the page is checked: a copy of the page next to it gets a small script at the top of <head> that records
// script errors, console.error calls and failed resource loads, then after `load` writes a JSON status into the
// DOM; `chromium --dump-dom` prints the DOM and the test reads the status back.
// GCC 12 reports a false -Wrestrict inside std::string's operator+ as inlined into runCli (GCC bug 105329).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
#include "../e2e/cli_runner.hpp"
#include "ag/report/gallery.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <string>

namespace {

namespace fs = std::filesystem;
using ag::test::describe;
using ag::test::readAll;
using ag::test::runCli;
using ag::test::shellQuote;
using ag::test::writeAll;
using nlohmann::json;

const char *kChromium = "/usr/bin/chromium";

const char *kChecker = R"JS(<script>
(function () {
  var errors = [];
  window.addEventListener('error', function (e) {
    var t = e.target;
    if (t && t !== window && (t.src || t.href)) { errors.push('failed to load ' + (t.src || t.href)); }
    else { errors.push('script error: ' + e.message); }
  }, true);
  window.addEventListener('unhandledrejection', function (e) { errors.push('unhandled rejection: ' + e.reason); });
  var orig = console.error;
  console.error = function () { errors.push('console.error: ' + Array.prototype.join.call(arguments, ' '));
                                 return orig.apply(console, arguments); };
  window.addEventListener('load', function () {
    setTimeout(function () {
      // A lazy image far below the window is not loaded yet (waiting), which is not a broken one.
      var broken = [], imgs = document.images, loaded = 0, waiting = 0;
      for (var i = 0; i < imgs.length; i++) {
        if (imgs[i].complete && imgs[i].naturalWidth > 0) { loaded++; }
        else if (!imgs[i].complete && imgs[i].loading === 'lazy') { waiting++; }
        else { broken.push(imgs[i].getAttribute('src')); }
      }
      var extra = null;
      try { extra = window.agExtra ? window.agExtra() : null; } catch (e) { errors.push('agExtra: ' + e); }
      var pre = document.createElement('pre');
      pre.id = 'ag-check';
      pre.textContent = JSON.stringify({errors: errors, images: imgs.length, broken: broken, loaded: loaded,
                                        waiting: waiting, extra: extra});
      document.body.appendChild(pre);
    }, 300);
  });
})();
</script>)JS";

/// Runs chromium headless with the flags this machine needs (no network, throw-away profile).
int chromium(const std::string &args, const std::string &outFile, const std::string &errFile) {
    char tmpl[] = "/tmp/ag_chromium_profile_XXXXXX";
    const char *profile = mkdtemp(tmpl);
    if (profile == nullptr) {
        return -1;
    }
    const std::string cmd = std::string("timeout 120 ") + kChromium +
                            " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
                            " --disable-background-networking --disable-component-update --disable-sync"
                            " --disable-extensions --hide-scrollbars --user-data-dir=" +
                            shellQuote(profile) + " " + args + " >" + shellQuote(outFile) + " 2>" +
                            shellQuote(errFile) + " </dev/null";
    const int status = std::system(cmd.c_str());
    std::error_code ec;
    fs::remove_all(profile, ec);
    return status;
}

struct PageCheck {
    bool ran = false;
    json status;     ///< {errors, images, broken}
    std::string log; ///< chromium stderr, for failure messages
};

/// Loads `page` in headless Chromium via an instrumented copy next to it and returns the status it wrote.
/// `extra` may define `window.agExtra = function () { return {...}; }`, whose value lands in status["extra"].
PageCheck checkPage(const fs::path &page, const std::string &extra = "", const std::string &flags = "") {
    PageCheck pc;
    std::string html = readAll(page);
    const auto head = html.find("<head>");
    if (head == std::string::npos) {
        pc.log = "no <head> in " + page.string();
        return pc;
    }
    html.insert(head + 6, std::string(kChecker) + (extra.empty() ? "" : "<script>" + extra + "</script>"));
    const fs::path copy = page.parent_path() / (page.stem().string() + ".agcheck.html");
    writeAll(copy, html);
    const std::string out = copy.string() + ".dom";
    const std::string err = copy.string() + ".log";
    chromium("--virtual-time-budget=15000 " + flags + " --dump-dom " + shellQuote("file://" + copy.string()), out, err);
    const std::string dom = readAll(out);
    pc.log = readAll(err);
    std::error_code ec;
    fs::remove(copy, ec);
    fs::remove(out, ec);
    fs::remove(err, ec);
    const auto b = dom.find("<pre id=\"ag-check\">");
    if (b == std::string::npos) {
        pc.log = "no status in the dumped DOM (" + std::to_string(dom.size()) + " bytes); chromium said:\n" + pc.log;
        return pc;
    }
    const auto start = b + std::string("<pre id=\"ag-check\">").size();
    std::string text = dom.substr(start, dom.find("</pre>", start) - start);
    // --dump-dom serialises text nodes with &amp; &lt; &gt; &quot; escaped.
    for (const auto &[from, to] : std::vector<std::pair<std::string, std::string>>{
             {"&quot;", "\""}, {"&lt;", "<"}, {"&gt;", ">"}, {"&amp;", "&"}}) {
        for (size_t p = text.find(from); p != std::string::npos; p = text.find(from, p + to.size())) {
            text.replace(p, from.size(), to);
        }
    }
    pc.status = json::parse(text, nullptr, false);
    pc.ran = !pc.status.is_discarded();
    return pc;
}

bool screenshot(const fs::path &page, const fs::path &png, int w, int h) {
    std::error_code ec;
    fs::remove(png, ec);
    chromium("--virtual-time-budget=10000 --window-size=" + std::to_string(w) + "," + std::to_string(h) +
                 " --screenshot=" + shellQuote(png.string()) + " " + shellQuote("file://" + page.string()),
             png.string() + ".out", png.string() + ".log");
    fs::remove(png.string() + ".out", ec);
    fs::remove(png.string() + ".log", ec);
    ag::test::PngHeader hdr;
    return ag::test::readPngHeader(readAll(png), hdr) && static_cast<int>(hdr.width) == w;
}

class Browser : public ::testing::Test {
  protected:
    void SetUp() override {
        if (!fs::exists(kChromium)) {
            GTEST_SKIP() << kChromium
                         << " not installed (scripts/install-deps.sh --with-browser); browser test skipped";
        }
        if (!fs::exists(AG_CLI)) {
            GTEST_SKIP() << "areagraph binary not built: " << AG_CLI;
        }
        art_ = fs::path(AG_BINARY_DIR) / "browser-artifacts";
        fs::create_directories(art_);
    }
    fs::path art_;
};

TEST_F(Browser, CheckerDetectsBrokenImagesAndScriptErrors) {
    const fs::path dir = art_ / "control";
    fs::remove_all(dir);
    fs::create_directories(dir);
    writeAll(dir / "bad.html", "<!DOCTYPE html><html><head><title>x</title></head><body><img src=\"missing.png\">"
                               "<script>undefinedFunction();</script></body></html>");
    const PageCheck pc = checkPage(dir / "bad.html");
    ASSERT_TRUE(pc.ran) << pc.log;
    EXPECT_EQ(pc.status["images"], 1);
    EXPECT_EQ(pc.status["broken"].size(), 1u) << pc.status;
    EXPECT_GE(pc.status["errors"].size(), 2u) << pc.status; // the image load and the ReferenceError
}

TEST_F(Browser, GalleryAndReportLoadCleanly) {
    const fs::path sw = art_ / "sweep";
    fs::remove_all(sw);
    const std::string maps = std::string(AG_SOURCE_DIR) + "/maps";
    // Two maps, a 2 x 2 grid each, ground truth for scores, and one job that fails on purpose.
    const auto r =
        runCli({"sweep", maps + "/office.yaml", maps + "/cluttered.yaml", "--param", "voronoi.clearance_m=0.1,0.2",
                "--param", "map.max_megapixels=0.01,150", "--gt", maps, "-j", "2", "-o", sw.string()});
    ASSERT_TRUE(fs::exists(sw / "index.html")) << describe(r);
    const json res = json::parse(readAll(sw / "results.json"));
    int ok = 0;
    std::string reportDir;
    for (const json &j : res["jobs"]) {
        if (j["status"] == "ok") {
            ++ok;
            reportDir = j["dir"];
        }
    }
    ASSERT_GE(ok, 2) << res.dump(1);

    const PageCheck gallery = checkPage(sw / "index.html");
    ASSERT_TRUE(gallery.ran) << gallery.log;
    EXPECT_EQ(gallery.status["errors"].size(), 0u) << gallery.status;
    EXPECT_EQ(gallery.status["broken"].size(), 0u) << gallery.status;
    EXPECT_GE(gallery.status["images"].get<int>(), ok) << gallery.status; // a thumbnail per finished job

    const fs::path report = sw / reportDir / "report.html";
    ASSERT_TRUE(fs::exists(report));
    const PageCheck rep = checkPage(report);
    ASSERT_TRUE(rep.ran) << rep.log;
    EXPECT_EQ(rep.status["errors"].size(), 0u) << rep.status;
    EXPECT_EQ(rep.status["broken"].size(), 0u) << rep.status;
    EXPECT_GE(rep.status["images"].get<int>(), 1) << rep.status;

    EXPECT_TRUE(screenshot(sw / "index.html", art_ / "gallery.png", 1400, 1800));
    EXPECT_TRUE(screenshot(report, art_ / "report.png", 1400, 2400));
    std::cout << "screenshots: " << (art_ / "gallery.png").string() << ", " << (art_ / "report.png").string() << "\n";
}

// A 10,000-job sweep (500 maps x 20 values, every 97th job failed), written from a results document: the gallery
// opens with one page of map grids (10 maps, 200 cells) and 100 table rows in the page; the other grids are inert
// templates, so their thumbnails are not requested. The pagers move to the next page.
TEST_F(Browser, GalleryOf10000JobsOpensAPageAtATime) {
    const fs::path sw = art_ / "sweep10k";
    fs::remove_all(sw);
    fs::create_directories(sw);
    const std::string png = readAll(fs::path(AG_SOURCE_DIR) / "tests/data/good/two_rooms.png");
    ASSERT_FALSE(png.empty());
    constexpr int kFolders = 50; // 10,000 rows share 50 job folders, each with a thumbnail
    for (int d = 0; d < kFolders; ++d) {
        fs::create_directories(sw / ("d" + std::to_string(d)));
        writeAll(sw / ("d" + std::to_string(d)) / "thumb.png", png);
    }
    json values = json::array();
    for (int v = 0; v < 20; ++v) {
        values.push_back(std::to_string(100 + v * 5));
    }
    json doc = {{"format", "areagraph-sweep"},
                {"version", 1},
                {"params", json::array({{{"key", "voronoi.clearance_m"}, {"values", values}}})},
                {"maps", json::array()},
                {"shards", json::array({"1/1"})},
                {"jobs", json::array()}};
    for (int m = 0; m < 500; ++m) {
        char name[16];
        std::snprintf(name, sizeof name, "map%03d", m);
        doc["maps"].push_back(name);
        for (int v = 0; v < 20; ++v) {
            const int i = m * 20 + v;
            const bool failed = i % 97 == 5;
            json row = {{"id", std::string(name) + "__c=" + values[v].get<std::string>()},
                        {"index", i},
                        {"map", name},
                        {"dir", "d" + std::to_string(i % kFolders)},
                        {"params", {{"voronoi.clearance_m", values[v]}}},
                        {"status", failed ? "failed" : "ok"},
                        {"exit_code", failed ? 3 : 0},
                        {"error", failed ? "error: map_io: broken" : ""},
                        {"elapsed_s", 0.3},
                        {"files", failed ? json::object() : json{{"thumb", "thumb.png"}}}};
            if (!failed) {
                row["counts"] = {{"areas", 5 + (i * 7) % 11}, {"passages", 4 + (i * 3) % 9}};
                row["scores"] = {{"recall_per_room", 0.5 + (i % 50) / 100.0}, {"precision_per_room", 0.9}};
            }
            doc["jobs"].push_back(row);
        }
    }
    const auto g0 = std::chrono::steady_clock::now();
    ag::report::writeSweepOutputs(doc, sw.string());
    const double genS = std::chrono::duration<double>(std::chrono::steady_clock::now() - g0).count();
    const std::string extra = R"JS(
window.agExtra = function () {
  var out = {cells: document.querySelectorAll('#grids td.cell').length,
             rows: document.querySelectorAll('#jobs tbody tr').length,
             templates: document.querySelectorAll('template.mapgrid').length,
             firstMap: (document.querySelector('#grids h2') || {}).textContent,
             requested: performance.getEntriesByType('resource').length};
  var next = document.querySelectorAll('#maps-pager button')[1];
  if (next) { next.click(); }
  out.afterNext = (document.querySelector('#grids h2') || {}).textContent;
  var rnext = document.querySelectorAll('#rows-pager button')[1];
  if (rnext) { rnext.click(); }
  out.firstRowAfterNext = (document.querySelector('#jobs tbody tr td') || {}).textContent;
  return out;
};
)JS";
    const auto t0 = std::chrono::steady_clock::now();
    const PageCheck pc = checkPage(sw / "index.html", extra);
    const double loadS = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_TRUE(pc.ran) << pc.log;
    EXPECT_EQ(pc.status["errors"].size(), 0u) << pc.status;
    EXPECT_EQ(pc.status["broken"].size(), 0u) << pc.status;
    const json &x = pc.status["extra"];
    EXPECT_EQ(x["templates"], 500) << x;
    EXPECT_EQ(x["cells"], 200) << x; // 10 maps of 20 cells on the first page
    EXPECT_EQ(x["rows"], 100) << x;
    EXPECT_EQ(x["firstMap"], "map000") << x;
    EXPECT_EQ(x["afterNext"], "map010") << x;
    EXPECT_EQ(x["firstRowAfterNext"], "100") << x;
    // At most one page of thumbnails is in the document, and fewer still were fetched (lazy below the window).
    EXPECT_LE(pc.status["images"].get<int>(), 200) << pc.status;
    EXPECT_LE(x["requested"].get<int>(), 201) << x;
    const auto html = fs::file_size(sw / "index.html");
    std::cout << "10,000-job gallery: index.html " << html / 1024 << " KiB written in " << genS
              << " s; headless Chromium opened it (process start included) in " << loadS << " s, " << x["requested"]
              << " resources requested\n";
    EXPECT_TRUE(screenshot(sw / "index.html", art_ / "gallery10k.png", 1400, 1400));
}

// The comparing gallery (issue 15, item 9) on a real sweep: every cell's picture is its map's cmp.png in the
// colours of the reference run, so the same room has the same colour in two cells whose runs numbered it
// differently; two ticked cells open side by side, and as a difference (equal pixels black).
TEST_F(Browser, GalleryKeepsAreaColoursAcrossCellsAndShowsADifference) {
    const fs::path sw = art_ / "compare";
    fs::remove_all(sw);
    const std::string maps = std::string(AG_SOURCE_DIR) + "/maps";
    const auto r = runCli({"sweep", maps + "/office.yaml", maps + "/cluttered.yaml", "--param",
                           "rooms.neck_ratio_narrow_side=0.5,0.7,0.9", "--gt", maps, "-j", "2", "-o", sw.string()});
    ASSERT_EQ(r.code, 0) << describe(r);
    const json res = json::parse(readAll(sw / "results.json"));
    for (const json &j : res["jobs"]) {
        ASSERT_TRUE(j["files"].contains("cmp")) << j;
    }
    // cluttered at narrow-side ratio 0.5 and 0.9: 8 and 11 areas, so the runs' area ids differ; most pixels keep
    // their colour.
    ASSERT_NE(res["jobs"][3]["counts"]["areas"], res["jobs"][5]["counts"]["areas"]);
    const std::string extra = R"JS(
window.agExtra = function () {
  function px(img) {
    var c = document.createElement('canvas');
    c.width = img.naturalWidth; c.height = img.naturalHeight;
    var g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    return g.getImageData(0, 0, c.width, c.height).data;
  }
  function same(a, b) {
    var A = px(a), B = px(b), n = 0, eq = 0;
    if (A.length !== B.length) { return -1; }
    for (var i = 0; i < A.length; i += 4) {
      n++;
      if (A[i] === B[i] && A[i + 1] === B[i + 1] && A[i + 2] === B[i + 2]) { eq++; }
    }
    return eq / n;
  }
  var imgs = document.querySelectorAll('td.cell img.cmp');
  var out = {cells: imgs.length, officeSame: same(imgs[0], imgs[1]), clutteredSame: same(imgs[3], imgs[5]),
             means: document.querySelectorAll('#mean-row td').length,
             bestMean: (document.querySelector('#mean-row td.best') || {}).getAttribute
                       ? document.querySelector('#mean-row td.best').getAttribute('data-label') : null};
  var picks = document.querySelectorAll('.cmp-pick');
  picks[3].click();
  picks[5].click();
  out.sideBySide = document.querySelectorAll('#cmp-body figure').length;
  document.querySelector('input[name=cmpmode][value=diff]').click();
  var stack = document.querySelectorAll('#cmp-body .stack img');
  out.diffImages = stack.length;
  out.blend = stack.length === 2 ? getComputedStyle(stack[1]).mixBlendMode : '';
  out.compareShown = !document.getElementById('compare').hidden;
  document.querySelector('td.cell a.zoom').click();
  out.zoomShown = !document.getElementById('zoom').hidden;
  document.getElementById('zoom').click();
  return out;
};
)JS";
    // Canvas reads of file:// images need file access from files.
    const PageCheck pc = checkPage(sw / "index.html", extra, "--allow-file-access-from-files");
    ASSERT_TRUE(pc.ran) << pc.log;
    EXPECT_EQ(pc.status["errors"].size(), 0u) << pc.status;
    EXPECT_EQ(pc.status["broken"].size(), 0u) << pc.status;
    const json &x = pc.status["extra"];
    EXPECT_EQ(x["cells"], 6) << x;
    EXPECT_EQ(x["officeSame"], 1.0) << x; // the same segmentation draws the same picture
    EXPECT_GT(x["clutteredSame"].get<double>(), 0.8) << x;
    EXPECT_LT(x["clutteredSame"].get<double>(), 1.0) << x; // the split rooms differ
    EXPECT_EQ(x["means"], 3) << x;                         // one mean per parameter value
    EXPECT_EQ(x["sideBySide"], 2) << x;
    EXPECT_EQ(x["diffImages"], 2) << x;
    EXPECT_EQ(x["blend"], "difference") << x;
    EXPECT_EQ(x["compareShown"], true) << x;
    EXPECT_EQ(x["zoomShown"], true) << x;
    // Screenshots of the comparison, side by side and as a difference.
    std::string html = readAll(sw / "index.html");
    for (const auto &[mode, png] :
         {std::pair<std::string, std::string>{"side", "gallery_compare.png"}, {"diff", "gallery_difference.png"}}) {
        std::string page = html;
        page.insert(page.rfind("</body>"),
                    "<script>window.addEventListener('load', function () { var c = document.querySelectorAll("
                    "'.cmp-pick'); c[3].click(); c[5].click(); document.querySelector('input[name=cmpmode][value=" +
                        mode + "]').click(); });</script>");
        writeAll(sw / "shot.html", page);
        EXPECT_TRUE(screenshot(sw / "shot.html", art_ / png, 1400, 1700));
    }
    std::cout << "cluttered 0.5 vs 0.9: " << x["clutteredSame"] << " of the pixels keep their colour; screenshots "
              << (art_ / "gallery_compare.png").string() << ", " << (art_ / "gallery_difference.png").string() << "\n";
}

} // namespace

namespace {

// The report of `run --gt` (issue 15): the per-room error table sorts by a column, a layer toggle hides the
// layer and its legend entries, the wheel zooms and a drag pans the layer stack; empty layers are not offered;
// the page copied alone into another folder still shows every image (they are embedded).
const char *kReportProbe = R"JS(
window.agExtra = function () {
  var out = {};
  var t = document.getElementById('room-error-table');
  out.rows = t ? t.tBodies[0].rows.length : -1;
  if (t) {
    var th = t.tHead.rows[0].cells[5];
    var col = function () {
      return Array.prototype.map.call(t.tBodies[0].rows, function (r) { return parseFloat(r.cells[5].textContent); });
    };
    th.click();
    var asc = col();
    th.click();
    var desc = col();
    out.ascSorted = asc.every(function (v, i) { return i === 0 || asc[i - 1] <= v; });
    out.descSorted = desc.every(function (v, i) { return i === 0 || desc[i - 1] >= v; });
    out.changed = asc.length > 1 && asc[0] !== desc[0];
    out.splitRows = t.querySelectorAll('tr.split').length;
  }
  out.toggles = Array.prototype.map.call(document.querySelectorAll('#layer-controls input'),
                                         function (x) { return x.value; });
  var cb = document.querySelector('#layer-controls input[value=areas]');
  cb.click();
  out.areasHidden = document.getElementById('L-areas').style.visibility === 'hidden';
  out.areasLegendHidden = document.getElementById('G-areas').style.display === 'none';
  out.errorsLegendShown = document.getElementById('G-errors').style.display !== 'none';
  cb.click();
  out.areasBack = document.getElementById('L-areas').style.visibility === 'visible' &&
                  document.getElementById('G-areas').style.display !== 'none';
  var vp = document.getElementById('viewport');
  var r = vp.getBoundingClientRect();
  vp.dispatchEvent(new WheelEvent('wheel', {deltaY: -100, clientX: r.left + r.width / 2,
                                            clientY: r.top + r.height / 2, bubbles: true, cancelable: true}));
  out.scaleAfterWheel = window.agZoom.scale;
  var x0 = window.agZoom.x;
  vp.dispatchEvent(new MouseEvent('mousedown', {clientX: r.left + 50, clientY: r.top + 50, bubbles: true}));
  window.dispatchEvent(new MouseEvent('mousemove', {clientX: r.left + 90, clientY: r.top + 60}));
  window.dispatchEvent(new MouseEvent('mouseup', {}));
  out.panDx = window.agZoom.x - x0;
  out.transform = document.getElementById('layer-stack').style.transform;
  document.getElementById('zoom-fit').click();
  out.scaleAfterFit = window.agZoom.scale;
  return out;
};
)JS";

} // namespace

TEST_F(Browser, ReportErrorTableZoomAndLayerToggles) {
    const fs::path dir = art_ / "report-gt";
    fs::remove_all(dir);
    const std::string maps = std::string(AG_SOURCE_DIR) + "/maps";
    const auto r = runCli(
        {"run", maps + "/cluttered.yaml", "--gt", maps + "/cluttered_gt.png", "-o", dir.string(), "--export", "none"});
    ASSERT_EQ(r.code, 0) << describe(r);
    const PageCheck pc = checkPage(dir / "report.html", kReportProbe);
    ASSERT_TRUE(pc.ran) << pc.log;
    EXPECT_EQ(pc.status["errors"].size(), 0u) << pc.status;
    EXPECT_EQ(pc.status["broken"].size(), 0u) << pc.status;
    const json &x = pc.status["extra"];
    ASSERT_TRUE(x.is_object()) << pc.status;
    const json doc = json::parse(readAll(dir / "areagraph.json"));
    EXPECT_EQ(x["rows"], doc["room_errors"]["rooms"].size()) << x;
    EXPECT_TRUE(x["ascSorted"].get<bool>()) << x;
    EXPECT_TRUE(x["descSorted"].get<bool>()) << x;
    EXPECT_TRUE(x["changed"].get<bool>()) << x;
    EXPECT_EQ(x["splitRows"], doc["room_errors"]["split_rooms"]) << x;
    // Only layers with content are offered: no `paths` after `run`; the errors layer is there.
    const std::vector<std::string> toggles = x["toggles"];
    EXPECT_EQ(std::count(toggles.begin(), toggles.end(), "paths"), 0) << x;
    EXPECT_EQ(std::count(toggles.begin(), toggles.end(), "errors"), 1) << x;
    EXPECT_TRUE(x["areasHidden"].get<bool>()) << x;
    EXPECT_TRUE(x["areasLegendHidden"].get<bool>()) << x;
    EXPECT_TRUE(x["errorsLegendShown"].get<bool>()) << x;
    EXPECT_TRUE(x["areasBack"].get<bool>()) << x;
    EXPECT_GT(x["scaleAfterWheel"].get<double>(), 1.0) << x;
    EXPECT_NEAR(x["panDx"].get<double>(), 40.0, 1.0) << x;
    EXPECT_NE(x["transform"].get<std::string>().find("scale("), std::string::npos) << x;
    EXPECT_EQ(x["scaleAfterFit"].get<double>(), 1.0) << x;

    // Self-contained: copied alone, every image still loads.
    const fs::path alone = art_ / "report-alone";
    fs::remove_all(alone);
    fs::create_directories(alone);
    fs::copy_file(dir / "report.html", alone / "report.html");
    const PageCheck a = checkPage(alone / "report.html");
    ASSERT_TRUE(a.ran) << a.log;
    EXPECT_EQ(a.status["broken"].size(), 0u) << a.status;
    EXPECT_GE(a.status["loaded"].get<int>(), 6) << a.status;
    EXPECT_TRUE(screenshot(alone / "report.html", art_ / "report-gt.png", 1400, 2600));
    std::cout << "screenshot: " << (art_ / "report-gt.png").string() << "\n";
}
