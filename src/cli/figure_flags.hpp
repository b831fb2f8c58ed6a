#pragma once
// The figure flags `run` and `plan` share: --style, --layers, --format, --scale, --dpi, --crop / --no-crop,
// --width, --height. Checked while parsing, so a bad value is a usage error before any pipeline work.
#include "ag/render/figure.hpp"

#include <CLI/CLI.hpp>
#include <string>

namespace ag::cli {

struct FigureFlags {
    std::string style = "paper"; ///< --style NAME|FILE
    std::string layers;          ///< --layers a,b,c; empty = the style's layers
    std::string formats;         ///< --format; empty = the command's default
    double scale = 0.0;          ///< --scale: figure px per map cell; 0 = the style's
    double dpi = 0.0;            ///< --dpi: PNG density; 0 = the style's
    bool crop = false;           ///< --crop
    bool noCrop = false;         ///< --no-crop (the paper style crops by default)
    std::string width;           ///< --width LENGTH (3.5in, 89mm, 600px); empty = from the scale
    std::string height;          ///< --height LENGTH
};

/// Adds the figure flags to `cmd`; `defaultFormats` is named in the --format help.
void addFigureFlags(CLI::App *cmd, FigureFlags &f, const std::string &defaultFormats);

/// The figure options of the flags (`defaultFormats` when --format was not given).
/// @throws UsageError naming the bad value.
render::FigureOptions figureOptionsFrom(const FigureFlags &f, const std::string &defaultFormats);

} // namespace ag::cli
