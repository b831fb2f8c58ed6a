#pragma once
// Private helpers shared by the Cairo and SVG backends (Pango layout, Cairo surfaces). Not a public header.
#include "ag/render/canvas.hpp"

#include <cairo.h>
#include <cstdint>
#include <functional>
#include <pango/pangocairo.h>
#include <string>

namespace ag::render::detail {

struct TextBox {
    double width = 0.0;    ///< logical width [figure units]
    double height = 0.0;   ///< logical height
    double baseline = 0.0; ///< from the top of the box
};

void applyFontOptions(cairo_t *cr);
/// A Pango layout for `text` in `style` on `cr`; caller unrefs.
PangoLayout *makeLayout(cairo_t *cr, const std::string &text, const TextStyle &style);
TextBox layoutBox(PangoLayout *layout);
TextBox measure(const std::string &text, const TextStyle &style);
/// Top-left corner of a text box whose anchor point is `anchorFig` [figure units].
Point2 boxTopLeft(Point2 anchorFig, const TextBox &b, Anchor anchor);

/// RGBA -> premultiplied ARGB32 surface (caller destroys). @throws InternalError.
cairo_surface_t *toSurface(const RasterImage &img);
RasterImage fromSurface(cairo_surface_t *s);
std::string surfaceToPng(cairo_surface_t *s);
/// PNG from rows produced on demand (RGB or RGBA, 8 bit). @throws InternalError.
std::string encodeRows(int width, int height, bool alpha, const std::function<void(int, uint8_t *)> &row);

} // namespace ag::render::detail
