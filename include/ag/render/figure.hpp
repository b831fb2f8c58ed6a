#pragma once
/// @file figure.hpp
/// Whole figures: figure.svg / figure.pdf / figure.png, layers/NAME.png and overview.png.
#include "ag/render/canvas.hpp"
#include "ag/render/layers.hpp"
#include "ag/render/style.hpp"

#include <optional>
#include <string>
#include <vector>

namespace ag {
struct PipelineResult;
}

namespace ag::render {

struct FigureOptions {
    Style style;                     ///< appearance
    std::vector<std::string> layers; ///< layers to draw (any order; drawn in layerNames() order); empty = style's
    std::vector<std::string> formats = {"png", "svg", "pdf"}; ///< any of png, svg, pdf
    double scale = 0.0;                                       ///< figure units per map cell; 0 = the style's
    double dpi = 0.0;                                         ///< PNG pixels per inch; 0 = the style's
    std::optional<bool> crop; ///< crop to the mapped region plus style.cropMarginM; unset = the style's `crop`
    double width = 0.0;       ///< figure width [figure units] (--width); 0 = from the scale
    double height = 0.0;      ///< figure height [figure units] (--height); 0 = from the scale
    bool layerPngs = true;    ///< also write layers/NAME.png (when png is a format)
    bool overview = false;    ///< writeFigures also writes overview.png (renderOverviewPng's figure)
};

/// Parses a comma-separated list ("a,b,c"); empty items are dropped.
std::vector<std::string> splitList(const std::string &text);

/// Checks layer and format names. @throws UsageError naming every unknown one.
void validateFigureOptions(const FigureOptions &opt);

/// A length as figure units (1/96 in): "3.5in", "89mm", "8.9cm", "252pt", "600px" (a CSS pixel, one PNG pixel at
/// 96 dpi). `option` names the flag in the message. @throws UsageError on anything else or a length <= 0.
double parseLength(const std::string &text, const std::string &option);

/// Figure options from command-line values (`--style`, `--layers`, `--format`, `--scale`, `--dpi`, `--crop`):
/// loads the style and checks every name. Empty `layers` = the style's layers.
/// @throws UsageError naming the bad style key, layer(s) or format(s).
FigureOptions makeFigureOptions(const std::string &style, const std::string &layers, const std::string &formats,
                                double scale, double dpi, std::optional<bool> crop);

/// The layers that will be drawn, in drawing order.
std::vector<std::string> effectiveLayers(const FigureOptions &opt);

/// The frame of the figure: map region shown, scale, size and raster density. The figure is the map region plus,
/// when the legend or scalebar sits "below", a strip under it.
View figureView(const PipelineResult &r, const FigureOptions &opt, const PlanOverlay &plan = PlanOverlay{});

/// Renders the chosen layers into one file's bytes.
std::string renderFigure(Format format, const PipelineResult &r, const PlanOverlay &plan, const FigureOptions &opt);

/// Renders one layer alone on a transparent background, same size and frame as the figure PNG.
std::string renderLayerPng(const std::string &layer, const PipelineResult &r, const PlanOverlay &plan,
                           const FigureOptions &opt);

/// The legend entries of one layer alone, in one row on a transparent background (the report shows the entries
/// of the layers switched on); "" if the layer has no legend entry.
std::string renderLayerLegendPng(const std::string &layer, const PipelineResult &r, const PlanOverlay &plan,
                                 const FigureOptions &opt);

/// Whether writeFigures with `opt.overview` takes overview.png from figure.png's raster: figure.png is a format,
/// its first layers are the overview's and both frames place the map alike, so those layers are drawn once for both
/// files (the file is the same either way).
bool overviewFromFigurePng(const PipelineResult &r, const PlanOverlay &plan, const FigureOptions &opt);

/// Writes figure.{png,svg,pdf} (the chosen formats), layers/NAME.png and legend/NAME.png (the layer's legend
/// entries, for layers that have some) into outDir, atomically; with `opt.overview` overview.png too (first), the
/// same file as writeOverview's.
/// @return the file names written, relative to outDir. @throws UsageError, OutputError.
std::vector<std::string> writeFigures(const PipelineResult &r, const PlanOverlay &plan, const FigureOptions &opt,
                                      const std::string &outDir);

/// Loads what the style's texts need before a figure measures its first one: fontconfig's configuration and font
/// cache and each font of the style's texts (label, legend, scalebar, ids), by measuring a text in each. It changes
/// no figure; the first text measured took 17-20 ms otherwise (issue 14), so `run` calls this on a thread of its
/// own while it loads the map and runs the pipeline. Safe to call on any thread while nothing else renders.
void preloadFonts(const Style &style);

/// The overview: map + areas filled + passages, as PNG bytes (style scale/dpi/crop apply).
std::string renderOverviewPng(const PipelineResult &r, const FigureOptions &opt);

/// Writes outDir/overview.png atomically. @return "overview.png".
std::string writeOverview(const PipelineResult &r, const FigureOptions &opt, const std::string &outDir);

} // namespace ag::render
