#pragma once
/// @file style.hpp
/// Figure appearance (colours, line widths, point sizes, fonts, background, palette, layers, scale), loaded from
/// `styles/*.yaml`. A style never changes any pipeline output; stages never see it.
#include "ag/render/canvas.hpp"

#include <string>
#include <vector>

namespace ag::render {

/// Layer names in drawing order (the contract of issue 3).
const std::vector<std::string> &layerNames();

/// True if `name` is one of layerNames().
bool isLayerName(const std::string &name);

/// A line plus an optional wider casing drawn beneath it (keeps lines visible on any fill).
struct CasedStroke {
    Stroke line;
    Stroke casing; ///< invisible = no casing
    bool operator==(const CasedStroke &) const = default;
};

struct Style {
    std::string name;   ///< style name (file stem)
    double scale = 1.0; ///< figure units per map cell [> 0]
    double dpi = 96.0;  ///< PNG pixels per inch (96 = one pixel per figure unit) [> 0]
    int fitWidth = 0;   ///< > 0: fixed figure size; the map is scaled to fit and centred [px]
    int fitHeight = 0;
    double cropMarginM = 1.0; ///< margin kept around the mapped region by --crop [m] [>= 0]
    bool crop = false;        ///< crop to the mapped region unless --crop / --no-crop says otherwise
    Color background{255, 255, 255, 255};
    std::string fontFamily = "DejaVu Sans";
    double fontSize = 11.0;          ///< base font size [figure units] [> 0]
    std::vector<Color> palette;      ///< area colours (at least 2)
    std::vector<Color> pathPalette;  ///< path colours (at least 1)
    std::vector<std::string> layers; ///< layers on, in drawing order
    bool ids = false;                ///< label every element with its id (debug)

    // map
    Color mapFree{255, 255, 255, 255};
    Color mapOccupied{0, 0, 0, 255};
    Color mapUnknown{205, 205, 205, 255};
    Color mapOutside{255, 255, 255, 0}; ///< cells outside the building (CellClass::kOutside); translucent = laid over
                                        ///< mapUnknown; alpha 0 = no such class, the map's own cells are shown
    // voronoi
    Stroke voronoi{{150, 150, 150, 255}, 0.5, {}};
    // topology
    Stroke topoJunction{{0, 114, 178, 255}, 1.5, {}};
    Stroke topoDeadEnd{{213, 94, 0, 255}, 1.0, {3.0, 2.0}};
    double topoVertexRadius = 2.0; ///< [figure units]
    Color topoVertexColor{0, 0, 0, 255};
    // boundary
    Stroke boundary{{0, 0, 0, 255}, 1.5, {6.0, 3.0}};
    // alpha-rooms
    Stroke roomOutline{{0, 158, 115, 255}, 1.5, {}};
    Fill roomFill{{0, 158, 115, 40}};
    // areas-unmerged
    Stroke unmergedOutline{{80, 80, 80, 255}, 0.75, {2.0, 2.0}};
    double unmergedFillOpacity = 0.35; ///< [0..1]
    // areas
    double areaFillOpacity = 0.85; ///< [0..1]
    Stroke areaOutline{{60, 60, 60, 255}, 0.75, {}};
    // errors (with ground truth): merged / split rooms, segment cells outside every room, GT room outlines
    Color errorMerged{238, 119, 51, 210};
    Color errorSplit{0, 119, 187, 210};
    Color errorOutside{136, 34, 85, 210};
    Color errorCorrect{255, 255, 255, 170}; ///< veil over correctly segmented rooms, so the errors stand out
    Stroke gtOutline{{0, 0, 0, 255}, 1.0, {}};
    // passages
    CasedStroke passage{{{204, 51, 17, 255}, 2.5, {}}, {{255, 255, 255, 255}, 4.5, {}}};
    double passageEndRadius = 0.0; ///< dots at the passage ends [figure units]
    // passage-graph
    Stroke passageGraphEdge{{0, 0, 0, 255}, 1.0, {}};
    double passageGraphVertexRadius = 3.0;
    Color passageGraphVertexColor{0, 0, 0, 255};
    // paths
    CasedStroke path{{{0, 0, 0, 255}, 2.5, {}}, {{255, 255, 255, 255}, 4.5, {}}};
    double pathEndRadius = 4.0;
    // labels
    TextStyle label{"DejaVu Sans", 11.0, true, {0, 0, 0, 255}, {255, 255, 255, 220}, 2.5, Anchor::kCenter};
    // legend
    TextStyle legendText{"DejaVu Sans", 11.0, false, {0, 0, 0, 255}, {255, 255, 255, 0}, 0.0, Anchor::kLeft};
    Fill legendBox{{255, 255, 255, 230}};
    Stroke legendFrame{{120, 120, 120, 255}, 0.75, {}};
    std::string legendPosition =
        "below"; ///< below (a strip under the map), top-left, top-right, bottom-left, bottom-right
    // scalebar
    Stroke scalebar{{0, 0, 0, 255}, 2.0, {}};
    TextStyle scalebarText{"DejaVu Sans", 11.0, false, {0, 0, 0, 255}, {255, 255, 255, 220}, 2.5, Anchor::kBottomLeft};
    double scalebarFraction = 0.2;          ///< target bar length as a fraction of the figure width (0..1]
    std::string scalebarPosition = "below"; ///< as legendPosition
    // ids (debug)
    TextStyle idText{"DejaVu Sans", 8.0, false, {40, 40, 40, 255}, {255, 255, 255, 200}, 2.0, Anchor::kCenter};
};

/// The names of the built-in styles (styles/*.yaml compiled into the binary): paper, debug, slides, test.
std::vector<std::string> builtinStyleNames();

/// Loads a style by built-in name or from a YAML file (anything containing '/' or ending in .yaml/.yml).
/// `extends: NAME` resolves to a file NAME.yaml next to the extending file, else a built-in style.
/// @throws UsageError naming the file and key (unknown key, bad colour, bad value, cycle, missing file).
Style loadStyle(const std::string &nameOrPath);

/// Parses a style from YAML text. `source` names it in error messages; `dir` resolves `extends` (may be empty).
Style parseStyle(const std::string &yamlText, const std::string &source, const std::string &dir);

/// Colour `index` of the area palette; indices beyond the palette get darker/lighter variants, never repeats.
Color paletteColor(const Style &s, int index);

} // namespace ag::render
