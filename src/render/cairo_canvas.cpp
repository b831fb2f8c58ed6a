// Cairo backends (PNG raster, PDF vector) and the backend factory.
#include "ag/errors.hpp"
#include "ag/render/canvas.hpp"
#include "text_layout.hpp"

#include <cairo-pdf.h>
#include <cairo.h>
#include <cmath>
#include <pango/pangocairo.h>

namespace ag::render {

std::unique_ptr<OutputCanvas> makeSvgCanvas(const View &view, Color background); // svg_canvas.cpp

namespace {

// SVG and PDF share one physical size: a figure unit is a CSS pixel, 1/96 inch = 0.75 pt.
constexpr double kPointsPerUnit = 0.75;

cairo_status_t appendBytes(void *closure, const unsigned char *data, unsigned int length) {
    static_cast<std::string *>(closure)->append(reinterpret_cast<const char *>(data), length);
    return CAIRO_STATUS_SUCCESS;
}

void setColor(cairo_t *cr, Color c) {
    cairo_set_source_rgba(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0, c.a / 255.0);
}

class CairoCanvas final : public OutputCanvas {
  public:
    CairoCanvas(Format format, const View &view, Color background) : OutputCanvas(view), format_(format) {
        if (format == Format::kPng) {
            surface_ = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, view.rasterWidth(), view.rasterHeight());
        } else {
            surface_ = cairo_pdf_surface_create_for_stream(appendBytes, &bytes_, view.width * kPointsPerUnit,
                                                           view.height * kPointsPerUnit);
        }
        if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS) {
            const std::string why = cairo_status_to_string(cairo_surface_status(surface_));
            cairo_surface_destroy(surface_);
            throw InternalError("render: cannot create a " + std::to_string(view.rasterWidth()) + " x " +
                                std::to_string(view.rasterHeight()) + " surface: " + why);
        }
        if (format == Format::kPdf) {
            cairo_pdf_surface_set_metadata(surface_, CAIRO_PDF_METADATA_CREATOR, "areagraph");
        }
        cr_ = cairo_create(surface_);
        const double k = format == Format::kPng ? view.pixelRatio : kPointsPerUnit;
        cairo_scale(cr_, k, k);
        detail::applyFontOptions(cr_);
        cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
        cairo_set_line_cap(cr_, CAIRO_LINE_CAP_ROUND);
        if (background.visible()) {
            setColor(cr_, background);
            cairo_paint(cr_);
        }
    }
    ~CairoCanvas() override {
        if (cr_ != nullptr) {
            cairo_destroy(cr_);
        }
        if (surface_ != nullptr) {
            cairo_surface_destroy(surface_);
        }
    }
    CairoCanvas(const CairoCanvas &) = delete;
    CairoCanvas &operator=(const CairoCanvas &) = delete;

    void beginLayer(const std::string & /*name*/) override {}
    void endLayer() override {}

    void polyline(const std::vector<Point2> &pts, const Stroke &stroke, bool closed) override {
        if (pts.size() < 2 || !stroke.visible()) {
            return;
        }
        addRing(pts, closed);
        strokePath(stroke);
    }

    void segments(const std::vector<Segment> &segs, const Stroke &stroke) override {
        if (segs.empty() || !stroke.visible()) {
            return;
        }
        const View &v = view();
        for (const Segment &s : segs) {
            const Point2 a = v.toFigure(s.a);
            const Point2 b = v.toFigure(s.b);
            cairo_move_to(cr_, a.x, a.y);
            cairo_line_to(cr_, b.x, b.y);
        }
        strokePath(stroke);
    }

    void polygon(const Polygon &poly, const Fill &fill, const Stroke &stroke) override {
        if (poly.outer.size() < 3 || (!fill.visible() && !stroke.visible())) {
            return;
        }
        addRing(poly.outer, true);
        for (const Ring &h : poly.holes) {
            if (h.size() >= 3) {
                addRing(h, true);
            }
        }
        if (fill.visible()) {
            cairo_set_fill_rule(cr_, CAIRO_FILL_RULE_EVEN_ODD);
            setColor(cr_, fill.color);
            if (stroke.visible()) {
                cairo_fill_preserve(cr_);
            } else {
                cairo_fill(cr_);
            }
        }
        if (stroke.visible()) {
            strokePath(stroke);
        }
    }

    void circle(Point2 center, double radius, const Fill &fill, const Stroke &stroke) override {
        if (radius <= 0.0 || (!fill.visible() && !stroke.visible())) {
            return;
        }
        const Point2 c = view().toFigure(center);
        cairo_new_sub_path(cr_);
        cairo_arc(cr_, c.x, c.y, radius, 0.0, 2.0 * M_PI);
        if (fill.visible()) {
            setColor(cr_, fill.color);
            if (stroke.visible()) {
                cairo_fill_preserve(cr_);
            } else {
                cairo_fill(cr_);
            }
        }
        if (stroke.visible()) {
            strokePath(stroke);
        }
    }

    void text(Point2 at, const std::string &text, const TextStyle &style) override {
        if (text.empty() || !style.color.visible()) {
            return;
        }
        PangoLayout *layout = detail::makeLayout(cr_, text, style);
        const detail::TextBox box = detail::layoutBox(layout);
        const Point2 tl = detail::boxTopLeft(view().toFigure(at), box, style.anchor);
        cairo_save(cr_);
        cairo_move_to(cr_, tl.x, tl.y);
        if (style.halo.visible() && style.haloWidth > 0.0) {
            pango_cairo_layout_path(cr_, layout);
            setColor(cr_, style.halo);
            cairo_set_line_width(cr_, style.haloWidth);
            cairo_set_dash(cr_, nullptr, 0, 0.0);
            cairo_stroke(cr_);
            cairo_move_to(cr_, tl.x, tl.y);
        }
        setColor(cr_, style.color);
        pango_cairo_show_layout(cr_, layout);
        cairo_restore(cr_);
        g_object_unref(layout);
    }

    void image(const RasterImage &img, Point2 topLeft, double cellSize) override {
        if (img.width <= 0 || img.height <= 0) {
            return;
        }
        cairo_surface_t *s = detail::toSurface(img);
        const View &v = view();
        const Point2 tl = v.toFigure(topLeft);
        const double k = v.scale * cellSize;
        cairo_save(cr_);
        cairo_translate(cr_, tl.x, tl.y);
        cairo_scale(cr_, k, k);
        cairo_set_source_surface(cr_, s, 0.0, 0.0);
        // Cells stay crisp squares when enlarged; shrinking averages them instead of dropping thin walls.
        const double devicePerCell = k * (format_ == Format::kPng ? v.pixelRatio : 1.0);
        cairo_pattern_set_filter(cairo_get_source(cr_),
                                 devicePerCell >= 1.0 ? CAIRO_FILTER_NEAREST : CAIRO_FILTER_GOOD);
        cairo_rectangle(cr_, 0, 0, img.width, img.height);
        cairo_fill(cr_);
        cairo_restore(cr_);
        cairo_surface_destroy(s);
    }

    std::string finish() override {
        cairo_destroy(cr_);
        cr_ = nullptr;
        std::string out;
        if (format_ == Format::kPng) {
            cairo_surface_flush(surface_);
            out = detail::surfaceToPng(surface_);
        } else {
            cairo_surface_finish(surface_);
            if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS) {
                throw InternalError("render: PDF output failed: " +
                                    std::string(cairo_status_to_string(cairo_surface_status(surface_))));
            }
            out = std::move(bytes_);
        }
        cairo_surface_destroy(surface_);
        surface_ = nullptr;
        return out;
    }

    std::string pngOfTopRows(int rows) override {
        if (format_ != Format::kPng || cr_ == nullptr || rows < 1 || rows > cairo_image_surface_get_height(surface_)) {
            throw InternalError("render: no " + std::to_string(rows) + " rows of a PNG canvas to encode");
        }
        cairo_surface_flush(surface_);
        // The same pixels, fewer rows: a surface over the first rows of this one's buffer (not a copy).
        cairo_surface_t *top = cairo_image_surface_create_for_data(
            cairo_image_surface_get_data(surface_), cairo_image_surface_get_format(surface_),
            cairo_image_surface_get_width(surface_), rows, cairo_image_surface_get_stride(surface_));
        std::string out;
        try {
            if (cairo_surface_status(top) != CAIRO_STATUS_SUCCESS) {
                throw InternalError("render: cannot view the first " + std::to_string(rows) + " rows of a surface");
            }
            out = detail::surfaceToPng(top);
        } catch (...) {
            cairo_surface_destroy(top);
            throw;
        }
        cairo_surface_destroy(top);
        return out;
    }

  private:
    void addRing(const std::vector<Point2> &pts, bool closed) {
        const View &v = view();
        Point2 f = v.toFigure(pts.front());
        cairo_move_to(cr_, f.x, f.y);
        for (size_t i = 1; i < pts.size(); ++i) {
            f = v.toFigure(pts[i]);
            cairo_line_to(cr_, f.x, f.y);
        }
        if (closed) {
            cairo_close_path(cr_);
        }
    }

    void strokePath(const Stroke &s) {
        setColor(cr_, s.color);
        cairo_set_line_width(cr_, s.width);
        if (s.dash.empty()) {
            cairo_set_dash(cr_, nullptr, 0, 0.0);
        } else {
            cairo_set_dash(cr_, s.dash.data(), static_cast<int>(s.dash.size()), 0.0);
        }
        cairo_stroke(cr_);
    }

    Format format_;
    std::string bytes_;
    cairo_surface_t *surface_ = nullptr;
    cairo_t *cr_ = nullptr;
};

} // namespace

std::unique_ptr<OutputCanvas> makeCanvas(Format format, const View &view, Color background) {
    if (view.width <= 0 || view.height <= 0) {
        throw InternalError("render: empty figure (" + std::to_string(view.width) + " x " +
                            std::to_string(view.height) + ")");
    }
    if (format == Format::kSvg) {
        return makeSvgCanvas(view, background);
    }
    return std::make_unique<CairoCanvas>(format, view, background);
}

} // namespace ag::render
