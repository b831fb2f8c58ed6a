// A small SVG writer: every layer is an Inkscape layer group, geometry is vector paths, the `map` raster an
// embedded PNG. Cairo's SVG surface cannot name groups, hence this writer.
#include "ag/render/canvas.hpp"
#include "ag/xml_escape.hpp"
#include "text_layout.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ag::render {

namespace {

std::string base64(const std::string &in) {
    static const char *kTable = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((in.size() + 2) / 3 * 4);
    size_t i = 0;
    for (; i + 2 < in.size(); i += 3) {
        const uint32_t n = (static_cast<uint8_t>(in[i]) << 16) | (static_cast<uint8_t>(in[i + 1]) << 8) |
                           static_cast<uint8_t>(in[i + 2]);
        out += kTable[(n >> 18) & 63];
        out += kTable[(n >> 12) & 63];
        out += kTable[(n >> 6) & 63];
        out += kTable[n & 63];
    }
    if (i < in.size()) {
        uint32_t n = static_cast<uint8_t>(in[i]) << 16;
        if (i + 1 < in.size()) {
            n |= static_cast<uint8_t>(in[i + 1]) << 8;
        }
        out += kTable[(n >> 18) & 63];
        out += kTable[(n >> 12) & 63];
        out += i + 1 < in.size() ? kTable[(n >> 6) & 63] : '=';
        out += '=';
    }
    return out;
}

/// Shortest decimal with 2 fractional digits at most ("12.5", "3", "-0.25").
void appendNum(std::string &out, double v) {
    char buf[32];
    const double r = std::round(v * 100.0) / 100.0;
    int n = std::snprintf(buf, sizeof buf, "%.2f", r == 0.0 ? 0.0 : r);
    while (n > 0 && buf[n - 1] == '0') {
        --n;
    }
    if (n > 0 && buf[n - 1] == '.') {
        --n;
    }
    out.append(buf, static_cast<size_t>(n));
}

std::string num(double v) {
    std::string s;
    appendNum(s, v);
    return s;
}

std::string opacityAttr(const char *name, Color c) {
    if (c.a == 255) {
        return "";
    }
    return std::string(" ") + name + "=\"" + num(c.a / 255.0) + "\"";
}

class SvgCanvas final : public OutputCanvas {
  public:
    SvgCanvas(const View &view, Color background) : OutputCanvas(view) {
        out_ += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
        out_ += "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" "
                "xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\" version=\"1.1\" width=\"" +
                std::to_string(view.width) + "\" height=\"" + std::to_string(view.height) + "\" viewBox=\"0 0 " +
                std::to_string(view.width) + " " + std::to_string(view.height) + "\">\n";
        if (background.visible()) {
            out_ += "<rect id=\"background\" x=\"0\" y=\"0\" width=\"" + std::to_string(view.width) + "\" height=\"" +
                    std::to_string(view.height) + "\" fill=\"" + toHex(background) + "\"" +
                    opacityAttr("fill-opacity", background) + "/>\n";
        }
    }

    void beginLayer(const std::string &name) override {
        endLayer();
        const std::string n = escapeXml(name);
        out_ += "<g id=\"" + n + "\" inkscape:groupmode=\"layer\" inkscape:label=\"" + n + "\">\n";
        open_ = true;
    }

    void endLayer() override {
        if (open_) {
            out_ += "</g>\n";
            open_ = false;
        }
    }

    void polyline(const std::vector<Point2> &pts, const Stroke &stroke, bool closed) override {
        if (pts.size() < 2 || !stroke.visible()) {
            return;
        }
        out_ += "<path d=\"";
        appendRing(pts, closed);
        out_ += "\" fill=\"none\"" + strokeAttrs(stroke) + "/>\n";
    }

    void segments(const std::vector<Segment> &segs, const Stroke &stroke) override {
        if (segs.empty() || !stroke.visible()) {
            return;
        }
        out_ += "<path d=\"";
        const View &v = view();
        for (const Segment &s : segs) {
            const Point2 a = v.toFigure(s.a);
            const Point2 b = v.toFigure(s.b);
            out_ += 'M';
            appendNum(out_, a.x);
            out_ += ' ';
            appendNum(out_, a.y);
            out_ += 'L';
            appendNum(out_, b.x);
            out_ += ' ';
            appendNum(out_, b.y);
        }
        out_ += "\" fill=\"none\"" + strokeAttrs(stroke) + "/>\n";
    }

    void polygon(const Polygon &poly, const Fill &fill, const Stroke &stroke) override {
        const std::string id = takeId();
        if (poly.outer.size() < 3 || (!fill.visible() && !stroke.visible())) {
            return;
        }
        out_ += "<path" + id + " d=\"";
        appendRing(poly.outer, true);
        for (const Ring &h : poly.holes) {
            if (h.size() >= 3) {
                appendRing(h, true);
            }
        }
        out_ += "\" fill-rule=\"evenodd\"" + fillAttrs(fill) + (stroke.visible() ? strokeAttrs(stroke) : "") + "/>\n";
    }

    void circle(Point2 center, double radius, const Fill &fill, const Stroke &stroke) override {
        if (radius <= 0.0 || (!fill.visible() && !stroke.visible())) {
            return;
        }
        const Point2 c = view().toFigure(center);
        out_ += "<circle cx=\"" + num(c.x) + "\" cy=\"" + num(c.y) + "\" r=\"" + num(radius) + "\"" + fillAttrs(fill) +
                (stroke.visible() ? strokeAttrs(stroke) : "") + "/>\n";
    }

    void text(Point2 at, const std::string &text, const TextStyle &style) override {
        if (text.empty() || !style.color.visible()) {
            return;
        }
        // Same box as the Cairo backends: Pango measures, the SVG places the baseline.
        const detail::TextBox box = detail::measure(text, style);
        const Point2 tl = detail::boxTopLeft(view().toFigure(at), box, style.anchor);
        out_ += "<text x=\"" + num(tl.x) + "\" y=\"" + num(tl.y + box.baseline) + "\" font-family=\"" +
                escapeXml(style.family) + "\" font-size=\"" + num(style.size) + "\"" +
                (style.bold ? " font-weight=\"bold\"" : "") + " fill=\"" + toHex(style.color) + "\"" +
                opacityAttr("fill-opacity", style.color);
        if (style.halo.visible() && style.haloWidth > 0.0) {
            out_ += " stroke=\"" + toHex(style.halo) + "\"" + opacityAttr("stroke-opacity", style.halo) +
                    " stroke-width=\"" + num(style.haloWidth) + "\" stroke-linejoin=\"round\" paint-order=\"stroke\"";
        }
        out_ += '>';
        out_ += escapeXml(text);
        out_ += "</text>\n";
    }

    void image(const RasterImage &img, Point2 topLeft, double cellSize) override {
        if (img.width <= 0 || img.height <= 0 || cellSize <= 0.0) {
            return;
        }
        // Embed only the raster pixels the figure shows (a cropped figure does not carry the whole map).
        const View &v = view();
        const Point2 lo = v.fromFigure({0.0, 0.0});
        const Point2 hi = v.fromFigure({static_cast<double>(v.width), static_cast<double>(v.height)});
        const int x0 = std::clamp(static_cast<int>(std::floor((lo.x - topLeft.x) / cellSize)), 0, img.width);
        const int y0 = std::clamp(static_cast<int>(std::floor((lo.y - topLeft.y) / cellSize)), 0, img.height);
        const int x1 = std::clamp(static_cast<int>(std::ceil((hi.x - topLeft.x) / cellSize)), 0, img.width);
        const int y1 = std::clamp(static_cast<int>(std::ceil((hi.y - topLeft.y) / cellSize)), 0, img.height);
        if (x1 <= x0 || y1 <= y0) {
            return;
        }
        RasterImage sub;
        sub.width = x1 - x0;
        sub.height = y1 - y0;
        sub.palette = img.palette;
        const int bpp = img.indexed() ? 1 : 4; // bytes a pixel
        const std::vector<uint8_t> &src = img.indexed() ? img.index : img.rgba;
        std::vector<uint8_t> &dst = img.indexed() ? sub.index : sub.rgba;
        dst.resize(static_cast<size_t>(sub.width) * sub.height * bpp);
        for (int y = y0; y < y1; ++y) {
            std::copy_n(src.begin() + (static_cast<std::ptrdiff_t>(y) * img.width + x0) * bpp, sub.width * bpp,
                        dst.begin() + static_cast<std::ptrdiff_t>(y - y0) * sub.width * bpp);
        }
        const Point2 tl = v.toFigure({topLeft.x + x0 * cellSize, topLeft.y + y0 * cellSize});
        const double k = v.scale * cellSize;
        out_ += "<image x=\"" + num(tl.x) + "\" y=\"" + num(tl.y) + "\" width=\"" + num(sub.width * k) +
                "\" height=\"" + num(sub.height * k) + "\" preserveAspectRatio=\"none\"" +
                (k >= 1.0 ? " style=\"image-rendering:optimizeSpeed;image-rendering:pixelated\"" : "") +
                " xlink:href=\"data:image/png;base64," + base64(encodePng(sub)) + "\"/>\n";
    }

    std::string finish() override {
        endLayer();
        out_ += "</svg>\n";
        return std::move(out_);
    }

    void nameNext(const std::string &id) override { nextId_ = id; }

  private:
    /// ` id="..."` for the element being written, if one was named.
    std::string takeId() {
        if (nextId_.empty()) {
            return "";
        }
        std::string a = " id=\"" + escapeXml(nextId_) + "\"";
        nextId_.clear();
        return a;
    }

    void appendRing(const std::vector<Point2> &pts, bool closed) {
        const View &v = view();
        for (size_t i = 0; i < pts.size(); ++i) {
            const Point2 f = v.toFigure(pts[i]);
            out_ += i == 0 ? 'M' : 'L';
            appendNum(out_, f.x);
            out_ += ' ';
            appendNum(out_, f.y);
        }
        if (closed) {
            out_ += 'Z';
        }
    }

    static std::string strokeAttrs(const Stroke &s) {
        std::string a = " stroke=\"" + toHex(s.color) + "\"" + opacityAttr("stroke-opacity", s.color) +
                        " stroke-width=\"" + num(s.width) + "\" stroke-linecap=\"round\" stroke-linejoin=\"round\"";
        if (!s.dash.empty()) {
            a += " stroke-dasharray=\"";
            for (size_t i = 0; i < s.dash.size(); ++i) {
                if (i > 0) {
                    a += ',';
                }
                a += num(s.dash[i]);
            }
            a += "\"";
        }
        return a;
    }

    static std::string fillAttrs(const Fill &f) {
        if (!f.visible()) {
            return " fill=\"none\"";
        }
        return " fill=\"" + toHex(f.color) + "\"" + opacityAttr("fill-opacity", f.color);
    }

    std::string out_;
    std::string nextId_;
    bool open_ = false;
};

} // namespace

std::unique_ptr<OutputCanvas> makeSvgCanvas(const View &view, Color background) {
    return std::make_unique<SvgCanvas>(view, background);
}

} // namespace ag::render
