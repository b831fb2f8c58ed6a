#include "figure_flags.hpp"

#include "ag/render/style.hpp"

#include <optional>

namespace ag::cli {

void addFigureFlags(CLI::App *cmd, FigureFlags &f, const std::string &defaultFormats) {
    cmd->add_option("--style", f.style, "figure style: paper (default), debug, slides, test, or a style YAML file")
        ->each([](const std::string &v) { render::loadStyle(v); });
    std::string layers;
    for (const std::string &l : render::layerNames()) {
        layers += (layers.empty() ? "" : ",") + l;
    }
    cmd->add_option("--layers", f.layers, "figure layers, comma-separated (default: the style's): " + layers)
        ->each([](const std::string &v) { render::makeFigureOptions("paper", v, "png", 0.0, 0.0, false); });
    cmd->add_option("--format", f.formats,
                    "figure formats, comma-separated: png,svg,pdf (default " + defaultFormats + ")")
        ->each([](const std::string &v) { render::makeFigureOptions("paper", "", v, 0.0, 0.0, false); });
    cmd->add_option("--scale", f.scale, "figure pixels per map cell (default: the style's, 1 for paper)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--dpi", f.dpi, "PNG resolution; 96 = one pixel per figure pixel (default: the style's)")
        ->check(CLI::PositiveNumber);
    CLI::Option *crop = cmd->add_flag("--crop", f.crop, "crop figures to the mapped region plus the style's margin");
    cmd->add_flag("--no-crop", f.noCrop, "show the whole map image (the paper style crops by default)")->excludes(crop);
    cmd->add_option("--width", f.width,
                    "figure width: 3.5in, 89mm, 8.9cm, 252pt or 600px (1 px = 1/96 in); the style's sizes are "
                    "points at this size (default: from --scale)")
        ->each([](const std::string &v) { render::parseLength(v, "--width"); });
    cmd->add_option("--height", f.height, "figure height, as --width; with both the map is fitted inside and centred")
        ->each([](const std::string &v) { render::parseLength(v, "--height"); });
}

render::FigureOptions figureOptionsFrom(const FigureFlags &f, const std::string &defaultFormats) {
    const std::optional<bool> crop = f.crop     ? std::optional<bool>(true)
                                     : f.noCrop ? std::optional<bool>(false)
                                                : std::nullopt;
    render::FigureOptions fo = render::makeFigureOptions(
        f.style, f.layers, f.formats.empty() ? defaultFormats : f.formats, f.scale, f.dpi, crop);
    fo.width = f.width.empty() ? 0.0 : render::parseLength(f.width, "--width");
    fo.height = f.height.empty() ? 0.0 : render::parseLength(f.height, "--height");
    return fo;
}

} // namespace ag::cli
