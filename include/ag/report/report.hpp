#pragma once
/// @file report.hpp
/// The per-run `report.html` (issue 5): one self-contained page generated from the `areagraph.json`
/// document and the figure files found next to it, so it can be rebuilt from files at any time.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ag::report {

/// Figure files of one run folder, as paths relative to that folder ("" = absent).
struct FigureFiles {
    std::string figurePng;            ///< figure.png
    std::string figureSvg;            ///< figure.svg
    std::string figurePdf;            ///< figure.pdf
    std::string overviewPng;          ///< overview.png
    std::string planPng;              ///< plan.png (written by `areagraph plan -o` into the same folder)
    std::vector<std::string> layers;  ///< layer names with a layers/NAME.png, in drawing order
    std::vector<std::string> legends; ///< layer names with a legend/NAME.png (that layer's legend entries)
    /// The run folder the files are read from to embed them as data: URIs (report.html then needs no other file
    /// for its images); "" = link them by relative path.
    std::string dir;
};

/// The layer names of issue 3 in drawing order (map first, scalebar last).
const std::vector<std::string> &layerOrder();

/// Lists the figure files present in `runDir`. Unknown layer PNGs are appended in name order.
FigureFiles scanFigures(const std::string &runDir);

/// Builds report.html from an areagraph.json document (result_json.hpp layout) and the figure files. With
/// figs.dir set, every image (layers, legends, figure/overview/plan PNG) is embedded, so the page is
/// self-contained; only the "Open:" links to figure.svg / figure.pdf / areagraph.json point at files next to it.
/// Missing optional sections (scores, plans, figures) are left out; never throws on a partial document.
/// @param[in] doc   the areagraph.json document
/// @param[in] figs  figure files relative to the folder the report is written into
/// @return the complete HTML page (inline CSS and JS, no network access)
std::string runReportHtml(const nlohmann::json &doc, const FigureFiles &figs);

/// Reads `runDir`/areagraph.json plus, when present and not older, plan.json ("plans") and bench_plan.json
/// ("bench_plan") written by `areagraph plan` / `bench-plan` into the same folder.
/// @throws InputError if areagraph.json is missing or not JSON.
nlohmann::json loadRunDocument(const std::string &runDir);

/// Reads the run document (loadRunDocument), scans the figures and writes `runDir`/report.html atomically.
/// @throws InputError if areagraph.json is missing or not JSON; OutputError if report.html cannot be written.
void writeRunReport(const std::string &runDir);

} // namespace ag::report
