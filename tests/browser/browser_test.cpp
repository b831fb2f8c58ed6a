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
      var broken = [], imgs = document.images;
      for (var i = 0; i < imgs.length; i++) {
        if (!imgs[i].complete || imgs[i].naturalWidth === 0) { broken.push(imgs[i].getAttribute('src')); }
      }
      var pre = document.createElement('pre');
      pre.id = 'ag-check';
      pre.textContent = JSON.stringify({errors: errors, images: imgs.length, broken: broken});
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
PageCheck checkPage(const fs::path &page) {
    PageCheck pc;
    std::string html = readAll(page);
    const auto head = html.find("<head>");
    if (head == std::string::npos) {
        pc.log = "no <head> in " + page.string();
        return pc;
    }
    html.insert(head + 6, kChecker);
    const fs::path copy = page.parent_path() / (page.stem().string() + ".agcheck.html");
    writeAll(copy, html);
    const std::string out = copy.string() + ".dom";
    const std::string err = copy.string() + ".log";
    chromium("--virtual-time-budget=15000 --dump-dom " + shellQuote("file://" + copy.string()), out, err);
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

} // namespace
