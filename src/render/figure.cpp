// Whole figures: frame, format dispatch, the files of `areagraph run`.
#include "ag/render/figure.hpp"

#include "ag/errors.hpp"
#include "ag/fs_util.hpp"
#include "ag/pipeline.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <filesystem>
#include <functional>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace ag::render {

namespace {

const std::vector<std::string> kFormats = {"png", "svg", "pdf"};

// Cairo image surfaces are limited to 32767 pixels a side; keep well inside and bound memory (4 bytes a pixel).
constexpr int kMaxSide = 32000;
constexpr double kMaxRasterPixels = 400e6;

const MapMeta &metaOf(const PipelineResult &r) {
    if (r.grid.meta.width > 0) {
        return r.grid.meta;
    }
    if (r.clean.grid.meta.width > 0) {
        return r.clean.grid.meta;
    }
    return r.areaGraph.meta;
}

bool has(const std::vector<std::string> &v, const std::string &x) {
    return std::find(v.begin(), v.end(), x) != v.end();
}

struct Region {
    double x0, y0, x1, y1;
};

/// The mapped region: the boundary outline if there is one, else the known (free or occupied) cells.
Region mappedRegion(const PipelineResult &r, const MapMeta &m) {
    Region b{1e300, 1e300, -1e300, -1e300};
    for (const Ring &ring : r.voronoi.boundary) {
        for (const Point2 &p : ring) {
            b = {std::min(b.x0, p.x), std::min(b.y0, p.y), std::max(b.x1, p.x), std::max(b.y1, p.y)};
        }
    }
    if (b.x1 < b.x0 && r.grid.cells.size() == static_cast<size_t>(m.width) * m.height) {
        for (int y = 0; y < m.height; ++y) {
            for (int x = 0; x < m.width; ++x) {
                if (r.grid.at(x, y) != Cell::kUnknown) {
                    b = {std::min(b.x0, double(x)), std::min(b.y0, double(y)), std::max(b.x1, x + 1.0),
                         std::max(b.y1, y + 1.0)};
                }
            }
        }
    }
    if (b.x1 < b.x0) {
        return {0.0, 0.0, double(m.width), double(m.height)};
    }
    return b;
}

std::string formatExt(Format f) {
    return f == Format::kPng ? "png" : f == Format::kSvg ? "svg" : "pdf";
}

Format parseFormat(const std::string &s) {
    return s == "png" ? Format::kPng : s == "svg" ? Format::kSvg : Format::kPdf;
}

} // namespace

std::vector<std::string> splitList(const std::string &text) {
    std::vector<std::string> out;
    std::string cur;
    auto flush = [&] {
        const auto b = cur.find_first_not_of(" \t");
        const auto e = cur.find_last_not_of(" \t");
        if (b != std::string::npos) {
            out.push_back(cur.substr(b, e - b + 1));
        }
        cur.clear();
    };
    for (char ch : text) {
        if (ch == ',') {
            flush();
        } else {
            cur += ch;
        }
    }
    flush();
    return out;
}

void validateFigureOptions(const FigureOptions &opt) {
    std::vector<std::string> badLayers;
    for (const std::string &l : opt.layers) {
        if (!isLayerName(l)) {
            badLayers.push_back("'" + l + "'");
        }
    }
    std::vector<std::string> badFormats;
    for (const std::string &f : opt.formats) {
        if (!has(kFormats, f)) {
            badFormats.push_back("'" + f + "'");
        }
    }
    auto join = [](const std::vector<std::string> &v) {
        std::string s;
        for (const auto &x : v) {
            s += (s.empty() ? "" : ", ") + x;
        }
        return s;
    };
    std::string msg;
    if (!badLayers.empty()) {
        msg += "--layers: unknown layer" + std::string(badLayers.size() > 1 ? "s " : " ") + join(badLayers) +
               " (layers: " + join(layerNames()) + ")";
    }
    if (!badFormats.empty()) {
        msg += std::string(msg.empty() ? "" : "; ") + "--format: unknown format" +
               (badFormats.size() > 1 ? "s " : " ") + join(badFormats) + " (formats: png, svg, pdf)";
    }
    if (opt.scale < 0.0 || !std::isfinite(opt.scale)) {
        msg += std::string(msg.empty() ? "" : "; ") + "--scale: must be > 0";
    }
    if (opt.width < 0.0 || !std::isfinite(opt.width) || opt.height < 0.0 || !std::isfinite(opt.height)) {
        msg += std::string(msg.empty() ? "" : "; ") + "--width/--height: must be > 0";
    }
    if (opt.dpi < 0.0 || !std::isfinite(opt.dpi)) {
        msg += std::string(msg.empty() ? "" : "; ") + "--dpi: must be > 0";
    }
    if (!msg.empty()) {
        throw UsageError(msg);
    }
}

double parseLength(const std::string &text, const std::string &option) {
    static const std::vector<std::pair<std::string, double>> kUnits = {
        {"in", 96.0}, {"mm", 96.0 / 25.4}, {"cm", 96.0 / 2.54}, {"pt", 96.0 / 72.0}, {"px", 1.0}};
    for (const auto &[unit, factor] : kUnits) {
        if (text.size() > unit.size() && text.compare(text.size() - unit.size(), unit.size(), unit) == 0) {
            const std::string number = text.substr(0, text.size() - unit.size());
            double v = 0.0;
            size_t used = 0;
            try {
                v = std::stod(number, &used);
            } catch (const std::exception &) {
                used = 0;
            }
            if (used != number.size() || !std::isfinite(v) || v <= 0.0 || v * factor > kMaxSide) {
                break;
            }
            return v * factor;
        }
    }
    throw UsageError(option + ": '" + text + "' is not a length > 0 with a unit (e.g. 3.5in, 89mm, 600px)");
}

FigureOptions makeFigureOptions(const std::string &style, const std::string &layers, const std::string &formats,
                                double scale, double dpi, std::optional<bool> crop) {
    FigureOptions o;
    o.layers = splitList(layers);
    o.formats = splitList(formats);
    o.scale = scale;
    o.dpi = dpi;
    o.crop = crop;
    validateFigureOptions(o);
    o.style = loadStyle(style);
    return o;
}

std::vector<std::string> effectiveLayers(const FigureOptions &opt) {
    const std::vector<std::string> &want = opt.layers.empty() ? opt.style.layers : opt.layers;
    std::vector<std::string> out;
    for (const std::string &n : layerNames()) {
        if (has(want, n)) {
            out.push_back(n);
        }
    }
    return out;
}

View figureView(const PipelineResult &r, const FigureOptions &opt, const PlanOverlay &plan) {
    const MapMeta &m = metaOf(r);
    const Style &s = opt.style;
    Region reg{0.0, 0.0, double(std::max(1, m.width)), double(std::max(1, m.height))};
    if (opt.crop.value_or(s.crop)) {
        const Region mr = mappedRegion(r, m);
        const double margin = m.resolutionM > 0.0 ? s.cropMarginM / m.resolutionM : 0.0;
        reg = {std::max(0.0, std::floor(mr.x0 - margin)), std::max(0.0, std::floor(mr.y0 - margin)),
               std::min(double(m.width), std::ceil(mr.x1 + margin)),
               std::min(double(m.height), std::ceil(mr.y1 + margin))};
        if (reg.x1 <= reg.x0 || reg.y1 <= reg.y0) {
            reg = {0.0, 0.0, double(std::max(1, m.width)), double(std::max(1, m.height))};
        }
    }
    const double rw = reg.x1 - reg.x0;
    const double rh = reg.y1 - reg.y0;
    View v;
    v.pixelRatio = (opt.dpi > 0.0 ? opt.dpi : s.dpi) / 96.0;
    const std::vector<std::string> layers = effectiveLayers(opt);
    double fixW = opt.width;
    double fixH = opt.height;
    if (fixW <= 0.0 && fixH <= 0.0 && opt.scale <= 0.0 && s.fitWidth > 0 && s.fitHeight > 0) {
        fixW = s.fitWidth;
        fixH = s.fitHeight;
    }
    auto ceilUnits = [](double x) { return std::max(1, static_cast<int>(std::ceil(x - 1e-9))); };
    if (fixW > 0.0 && fixH > 0.0) {
        // Fixed size: the strip under the map (legend, scalebar) comes out of the height; the map is centred.
        v.width = ceilUnits(fixW);
        v.height = ceilUnits(fixH);
        const double strip = belowStripHeight(r, plan, layers, s, v.width);
        const double mapH = std::max(1.0, v.height - strip);
        v.scale = std::min(v.width / rw, mapH / rh);
        v.mapBottom = static_cast<int>(std::lround(mapH));
        v.originPx = {reg.x0 - (v.width / v.scale - rw) / 2.0, reg.y0 - (mapH / v.scale - rh) / 2.0};
    } else {
        if (fixW > 0.0) {
            v.scale = fixW / rw;
        } else if (fixH > 0.0) {
            // The strip's height depends on the width (the legend wraps): settle it in a few rounds.
            v.scale = fixH / rh;
            for (int k = 0; k < 3; ++k) {
                const double strip = belowStripHeight(r, plan, layers, s, ceilUnits(rw * v.scale));
                v.scale = std::max(1e-6, (fixH - strip) / rh);
            }
        } else {
            v.scale = opt.scale > 0.0 ? opt.scale : s.scale;
        }
        const double mapW = rw * v.scale;
        // Never narrower than the legend: a small map gets a wider frame with the map centred in it.
        v.width = fixW > 0.0 ? ceilUnits(fixW) : ceilUnits(std::max(mapW, legendMinWidth(r, plan, layers, s)));
        const double strip = belowStripHeight(r, plan, layers, s, v.width);
        v.mapBottom = ceilUnits(rh * v.scale);
        v.height = fixH > 0.0 ? ceilUnits(fixH) : ceilUnits(rh * v.scale + strip);
        const double extra = std::max(0.0, v.width - std::ceil(mapW - 1e-9));
        v.originPx = {reg.x0 - extra / 2.0 / v.scale, reg.y0};
    }
    const double rwPx = v.width * v.pixelRatio;
    const double rhPx = v.height * v.pixelRatio;
    if (rwPx > kMaxSide || rhPx > kMaxSide || rwPx * rhPx > kMaxRasterPixels) {
        throw UsageError("--scale/--dpi: the figure would be " + std::to_string(static_cast<long>(rwPx)) + " x " +
                         std::to_string(static_cast<long>(rhPx)) + " pixels (limit " + std::to_string(kMaxSide) +
                         " a side, 400 MP); lower --scale or --dpi");
    }
    return v;
}

namespace {

/// A figure's frame and the overlay it is drawn with: where the labels layer leaves crowded numbers out in that
/// frame, a copy of the overlay that says how many (the legend gives the count; its row can change the frame, so
/// the two are settled in a few rounds).
struct Framed {
    View view;
    std::optional<PlanOverlay> counted; ///< set when labelsOmitted differs from the caller's overlay
    [[nodiscard]] const PlanOverlay &plan(const PlanOverlay &given) const { return counted ? *counted : given; }
};

Framed frame(const PipelineResult &r, const FigureOptions &opt, const PlanOverlay &plan) {
    Framed f;
    f.view = figureView(r, opt, plan);
    if (!has(effectiveLayers(opt), "labels")) {
        return f;
    }
    size_t omitted = labelsOmitted(f.view, r.areaGraph, opt.style);
    for (int round = 0; round < 3 && omitted != f.plan(plan).labelsOmitted; ++round) {
        if (!f.counted) {
            f.counted = plan;
        }
        f.counted->labelsOmitted = omitted;
        f.view = figureView(r, opt, *f.counted);
        omitted = labelsOmitted(f.view, r.areaGraph, opt.style);
    }
    return f;
}

/// The overview's options: the map, its areas and its passages, in the style's frame.
FigureOptions overviewOptions(const FigureOptions &opt) {
    FigureOptions o = opt;
    o.layers = {"map", "areas", "passages"};
    return o;
}

/// Where a PNG figure holds the overview on the way: after its first `layers` layers, the top `rows` rows of its
/// raster are the overview, encoded into `*png` (layers 0 = it does not).
struct OverviewCut {
    size_t layers = 0;
    int rows = 0;
    std::string *png = nullptr;
};

/// Whether figure.png, in its settled frame `fig`, holds the overview: its first layers are the overview's and the
/// two frames place the map alike (origin, scale, width, pixel density, the map frame's bottom), so the overview is
/// the top rows of figure.png's raster once those layers are drawn, pixel for pixel. A legend wider than the map
/// widens figure.png and a fixed size changes its scale: then the overview is drawn on its own.
OverviewCut overviewInFigure(const PipelineResult &r, const FigureOptions &opt, const Framed &fig) {
    const FigureOptions ov = overviewOptions(opt);
    const std::vector<std::string> ovLayers = effectiveLayers(ov);
    const std::vector<std::string> layers = effectiveLayers(opt);
    if (layers.size() < ovLayers.size() || !std::equal(ovLayers.begin(), ovLayers.end(), layers.begin())) {
        return {};
    }
    const View o = frame(r, ov, PlanOverlay{}).view;
    const View &f = fig.view;
    const std::equal_to<double> same;
    if (!same(o.originPx.x, f.originPx.x) || !same(o.originPx.y, f.originPx.y) || !same(o.scale, f.scale) ||
        o.width != f.width || !same(o.pixelRatio, f.pixelRatio) || o.mapFrameBottom() != f.mapFrameBottom() ||
        o.rasterWidth() != f.rasterWidth() || o.rasterHeight() > f.rasterHeight()) {
        return {};
    }
    return {ovLayers.size(), o.rasterHeight(), nullptr};
}

/// The figure in `format`, in a frame already settled (frame()); with `cut`, a PNG figure also encodes the overview
/// on the way (overviewInFigure).
std::string renderFramed(Format format, const PipelineResult &r, const PlanOverlay &given, const FigureOptions &opt,
                         const Framed &f, const OverviewCut *cut = nullptr) {
    const PlanOverlay &plan = f.plan(given);
    const std::vector<std::string> layers = effectiveLayers(opt);
    auto canvas = makeCanvas(format, f.view, opt.style.background);
    for (size_t k = 0; k < layers.size(); ++k) {
        drawLayer(*canvas, layers[k], r, plan, layers, opt.style);
        if (cut != nullptr && cut->layers == k + 1) {
            *cut->png = canvas->pngOfTopRows(cut->rows);
        }
    }
    return canvas->finish();
}

/// One layer alone as a transparent PNG, in a frame already settled.
std::string layerPngFramed(const std::string &layer, const PipelineResult &r, const PlanOverlay &given,
                           const FigureOptions &opt, const Framed &f) {
    const std::vector<std::string> layers = effectiveLayers(opt);
    auto canvas = makeCanvas(Format::kPng, f.view, Color{0, 0, 0, 0});
    drawLayer(*canvas, layer, r, f.plan(given), layers, opt.style);
    return canvas->finish();
}

/// A layer's legend entries alone, in a frame already settled ("" when the layer has none).
std::string layerLegendPngFramed(const std::string &layer, const PipelineResult &r, const PlanOverlay &given,
                                 const FigureOptions &opt, const Framed &f) {
    Style s = opt.style;
    s.legendPosition = "below";
    const std::vector<std::string> shown = {layer, "legend"};
    const PlanOverlay &plan = f.plan(given);
    const double width = legendRowWidth(r, plan, layer, s);
    View v = f.view;
    v.width = static_cast<int>(std::ceil(width));
    const double strip = belowStripHeight(r, plan, shown, s, v.width);
    if (strip <= 0.0 || !layerHasContent(layer, r, plan)) {
        return "";
    }
    v.height = static_cast<int>(std::ceil(strip));
    v.mapBottom = 0;
    auto canvas = makeCanvas(Format::kPng, v, Color{0, 0, 0, 0});
    canvas->beginLayer("legend");
    drawLegend(*canvas, r, plan, shown, s);
    canvas->endLayer();
    return canvas->finish();
}

} // namespace

std::string renderFigure(Format format, const PipelineResult &r, const PlanOverlay &given, const FigureOptions &opt) {
    validateFigureOptions(opt);
    return renderFramed(format, r, given, opt, frame(r, opt, given));
}

std::string renderLayerPng(const std::string &layer, const PipelineResult &r, const PlanOverlay &given,
                           const FigureOptions &opt) {
    validateFigureOptions(opt);
    return layerPngFramed(layer, r, given, opt, frame(r, opt, given));
}

std::string renderLayerLegendPng(const std::string &layer, const PipelineResult &r, const PlanOverlay &given,
                                 const FigureOptions &opt) {
    validateFigureOptions(opt);
    return layerLegendPngFramed(layer, r, given, opt, frame(r, opt, given));
}

bool overviewFromFigurePng(const PipelineResult &r, const PlanOverlay &plan, const FigureOptions &opt) {
    validateFigureOptions(opt);
    return has(opt.formats, "png") && overviewInFigure(r, opt, frame(r, opt, plan)).layers > 0;
}

namespace {

/// The order to render the files of writeFigures in: by what each costs on the maps measured (willow-full, one
/// thread: figure.pdf 98 ms, figure.png 53, layers/areas.png 49, overview.png on its own 49, figure.svg 12, every
/// other file under 7), the rest as given.
std::vector<size_t> costliestFirst(const std::vector<std::string> &names) {
    const std::vector<std::string> costly = {"figure.pdf", "figure.png", "layers/areas.png", "overview.png",
                                             "figure.svg"};
    auto rank = [&](size_t k) {
        return static_cast<size_t>(std::find(costly.begin(), costly.end(), names[k]) - costly.begin());
    };
    std::vector<size_t> order(names.size());
    for (size_t k = 0; k < order.size(); ++k) {
        order[k] = k;
    }
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return rank(a) < rank(b); });
    return order;
}

} // namespace

std::vector<std::string> writeFigures(const PipelineResult &r, const PlanOverlay &plan, const FigureOptions &opt,
                                      const std::string &outDir) {
    validateFigureOptions(opt);
    ensureDir(outDir);
    // Every file is rendered on its own, so they are rendered on the hardware threads at once (the largest share
    // of a default run's output time, issue 15); each call has its own Cairo surface and Pango layouts, and text is
    // measured in a thread_local context. Files are written afterwards, in this order.
    struct Job {
        std::string name;
        std::function<std::string()> render;
    };
    std::vector<Job> jobs;
    std::vector<std::string> stale;
    // Every file shares one frame (its label placement and legend are settled once, not per file).
    const Framed framed = frame(r, opt, plan);
    const Framed *fr = &framed;
    // overview.png: where figure.png starts with its layers in its frame, figure.png's job encodes it on the way
    // (the map, areas and passages drawn once for both: its job then has nothing to render), else a job of its own.
    OverviewCut cut = opt.overview && has(opt.formats, "png") ? overviewInFigure(r, opt, framed) : OverviewCut{};
    std::string overviewPng;
    cut.png = &overviewPng;
    const OverviewCut *cutp = cut.layers > 0 ? &cut : nullptr;
    size_t overviewJob = 0;
    if (opt.overview) {
        overviewJob = jobs.size();
        jobs.push_back({"overview.png", cutp != nullptr ? std::function<std::string()>{}
                                                        : [&r, &opt] { return renderOverviewPng(r, opt); }});
    }
    for (const std::string &f : kFormats) {
        if (has(opt.formats, f)) {
            const OverviewCut *c = f == "png" ? cutp : nullptr;
            jobs.push_back({"figure." + formatExt(parseFormat(f)), [&r, &plan, &opt, fr, f, c] {
                                return renderFramed(parseFormat(f), r, plan, opt, *fr, c);
                            }});
        }
    }
    if (opt.layerPngs && has(opt.formats, "png")) {
        // Only layers that draw something: the report offers every layers/NAME.png as a toggle.
        ensureDir(outDir + "/layers");
        const std::vector<std::string> layers = effectiveLayers(opt);
        for (const std::string &l : layerNames()) {
            const std::string name = "layers/" + l + ".png";
            if (has(layers, l) && layerHasContent(l, r, plan)) {
                jobs.push_back({name, [&r, &plan, &opt, fr, l] { return layerPngFramed(l, r, plan, opt, *fr); }});
            } else {
                // A layer PNG of an earlier run in this folder would describe other data.
                stale.push_back(name);
            }
            const std::string legendName = "legend/" + l + ".png";
            if (has(layers, l) && has(layers, "legend") && l != "legend" && l != "scalebar") {
                // Empty when the layer has no legend entry: then no file (and an old one goes).
                jobs.push_back(
                    {legendName, [&r, &plan, &opt, fr, l] { return layerLegendPngFramed(l, r, plan, opt, *fr); }});
            } else {
                stale.push_back(legendName);
            }
        }
    }
    std::vector<std::string> bytes(jobs.size());
    std::vector<std::exception_ptr> failed(jobs.size());
    // TBB's threads (the machine's cores), shared with whatever else the command runs at the time (run builds the
    // planning stage as a TBB task meanwhile): a thread that finishes a file takes the next one not taken, the
    // costliest first, so no large file is left to one thread at the end while the other has nothing to do.
    std::vector<std::string> names;
    for (const Job &j : jobs) {
        names.push_back(j.name);
    }
    const std::vector<size_t> order = costliestFirst(names);
    std::atomic<size_t> next{0};
    const size_t threads = std::min(order.size(), static_cast<size_t>(tbb::this_task_arena::max_concurrency()));
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, threads, 1),
        [&](const tbb::blocked_range<size_t> & /*thread*/) {
            for (size_t i = next.fetch_add(1); i < order.size(); i = next.fetch_add(1)) {
                const size_t k = order[i];
                if (!jobs[k].render) {
                    continue; // given by another job
                }
                try {
                    bytes[k] = jobs[k].render();
                } catch (...) {
                    failed[k] = std::current_exception();
                }
            }
        },
        tbb::simple_partitioner());
    for (const std::exception_ptr &e : failed) {
        if (e) {
            std::rethrow_exception(e);
        }
    }
    if (cutp != nullptr) {
        bytes[overviewJob] = std::move(overviewPng);
    }
    std::vector<std::string> written;
    for (size_t k = 0; k < jobs.size(); ++k) {
        if (bytes[k].empty()) {
            stale.push_back(jobs[k].name);
            continue;
        }
        const std::string dir = std::filesystem::path(jobs[k].name).parent_path().string();
        if (!dir.empty()) {
            ensureDir(outDir + "/" + dir);
        }
        writeFileAtomic(outDir + "/" + jobs[k].name, bytes[k]);
        written.push_back(jobs[k].name);
    }
    for (const std::string &name : stale) {
        std::error_code ec;
        std::filesystem::remove(outDir + "/" + name, ec);
    }
    return written;
}

void preloadFonts(const Style &style) {
    // Digits and letters, as area labels, legend entries and the scalebar show them.
    for (const TextStyle *t : {&style.label, &style.legendText, &style.scalebarText, &style.idText}) {
        measureText("0123456789 m Area", *t);
    }
}

std::string renderOverviewPng(const PipelineResult &r, const FigureOptions &opt) {
    return renderFigure(Format::kPng, r, PlanOverlay{}, overviewOptions(opt));
}

std::string writeOverview(const PipelineResult &r, const FigureOptions &opt, const std::string &outDir) {
    ensureDir(outDir);
    writeFileAtomic(outDir + "/overview.png", renderOverviewPng(r, opt));
    return "overview.png";
}

} // namespace ag::render
