// Canvas helpers shared by every backend: colours, text measurement (Pango), PNG codec (Cairo), RecordingCanvas.
#include "ag/render/canvas.hpp"

#include "ag/errors.hpp"
#include "ag/image_io.hpp"
#include "png_writer.hpp"
#include "text_layout.hpp"

#include <algorithm>
#include <array>
#include <cairo.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <mutex>
#include <optional>
#include <pango/pangocairo.h>
#include <unordered_map>

#if defined(__SANITIZE_ADDRESS__)
#define AG_RENDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define AG_RENDER_ASAN 1
#endif
#endif

#ifdef AG_RENDER_ASAN
// Fontconfig (loaded by Pango for text) keeps its configuration and font caches for the whole life of the process
// by design, and LeakSanitizer reports them at exit. Suppress exactly that library - nothing of ours - so sanitizer
// runs of every binary that renders text stay meaningful.
extern "C" const char *__lsan_default_suppressions();
extern "C" __attribute__((used, visibility("default"))) const char *__lsan_default_suppressions() {
    return "leak:libfontconfig.so\n";
}
#endif

namespace ag::render {

namespace {

int hexDigit(char ch) {
    if (ch >= '0' && ch <= '9') {
        return ch - '0';
    }
    if (ch >= 'a' && ch <= 'f') {
        return ch - 'a' + 10;
    }
    if (ch >= 'A' && ch <= 'F') {
        return ch - 'A' + 10;
    }
    return -1;
}

} // namespace

bool parseColor(const std::string &text, Color &out) {
    if (text == "none" || text == "transparent") {
        out = Color{0, 0, 0, 0};
        return true;
    }
    if (text.size() < 2 || text[0] != '#') {
        return false;
    }
    std::vector<int> d;
    for (size_t i = 1; i < text.size(); ++i) {
        const int v = hexDigit(text[i]);
        if (v < 0) {
            return false;
        }
        d.push_back(v);
    }
    auto byte = [&](size_t i) { return static_cast<uint8_t>(d[i] * 16 + d[i + 1]); };
    if (d.size() == 3) {
        out = Color{static_cast<uint8_t>(d[0] * 17), static_cast<uint8_t>(d[1] * 17), static_cast<uint8_t>(d[2] * 17),
                    255};
        return true;
    }
    if (d.size() == 6 || d.size() == 8) {
        out = Color{byte(0), byte(2), byte(4), d.size() == 8 ? byte(6) : uint8_t{255}};
        return true;
    }
    return false;
}

std::string toHex(Color c) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c.r, c.g, c.b);
    return buf;
}

int View::rasterWidth() const {
    return std::max(1, static_cast<int>(std::lround(width * pixelRatio)));
}
int View::rasterHeight() const {
    return std::max(1, static_cast<int>(std::lround(height * pixelRatio)));
}

// ---- text ----

namespace detail {

void applyFontOptions(cairo_t *cr) {
    // Unhinted metrics so a text measures the same on every surface (PNG, PDF, SVG layout, measurement).
    cairo_font_options_t *fo = cairo_font_options_create();
    cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
    cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
    cairo_font_options_set_antialias(fo, CAIRO_ANTIALIAS_GRAY);
    cairo_set_font_options(cr, fo);
    cairo_font_options_destroy(fo);
}

PangoLayout *makeLayout(cairo_t *cr, const std::string &text, const TextStyle &style) {
    PangoLayout *layout = pango_cairo_create_layout(cr);
    PangoFontDescription *fd = pango_font_description_new();
    pango_font_description_set_family(fd, style.family.c_str());
    pango_font_description_set_absolute_size(fd, std::max(1.0, style.size) * PANGO_SCALE);
    pango_font_description_set_weight(fd, style.bold ? PANGO_WEIGHT_BOLD : PANGO_WEIGHT_NORMAL);
    pango_layout_set_font_description(layout, fd);
    pango_font_description_free(fd);
    pango_layout_set_text(layout, text.c_str(), static_cast<int>(text.size()));
    return layout;
}

TextBox layoutBox(PangoLayout *layout) {
    PangoRectangle logical;
    pango_layout_get_extents(layout, nullptr, &logical);
    TextBox b;
    b.width = static_cast<double>(logical.width) / PANGO_SCALE;
    b.height = static_cast<double>(logical.height) / PANGO_SCALE;
    b.baseline = static_cast<double>(pango_layout_get_baseline(layout)) / PANGO_SCALE;
    return b;
}

namespace {

/// One small scratch surface per thread: Pango layouts need a context to measure against.
struct MeasureContext {
    cairo_surface_t *surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1);
    cairo_t *cr = cairo_create(surface);
    MeasureContext() { applyFontOptions(cr); }
    ~MeasureContext() {
        cairo_destroy(cr);
        cairo_surface_destroy(surface);
    }
    MeasureContext(const MeasureContext &) = delete;
    MeasureContext &operator=(const MeasureContext &) = delete;
};

/// Texts measured before, by font and text: a figure's labels and legend entries are measured again for each of
/// its files and while its frame is settled, and a measurement depends on nothing else (every context has the same
/// font options), so a repeat is answered from here. Shared by the threads that render at once.
class MeasureCache {
  public:
    std::optional<TextBox> find(const std::string &key) {
        const std::scoped_lock lock(mutex_);
        const auto it = boxes_.find(key);
        return it == boxes_.end() ? std::nullopt : std::optional<TextBox>(it->second);
    }
    void add(std::string key, const TextBox &box) {
        const std::scoped_lock lock(mutex_);
        if (boxes_.size() >= kMaxEntries) {
            boxes_.clear(); // a long sweep's texts: start over rather than grow without bound
        }
        boxes_.emplace(std::move(key), box);
    }

  private:
    static constexpr size_t kMaxEntries = 1 << 16;
    std::mutex mutex_;
    std::unordered_map<std::string, TextBox> boxes_;
};

} // namespace

TextBox measure(const std::string &text, const TextStyle &style) {
    static MeasureCache cache;
    std::string key = style.family;
    key.push_back('\0');
    key.append(reinterpret_cast<const char *>(&style.size), sizeof style.size);
    key.push_back(style.bold ? 'b' : 'r');
    key += text;
    if (const std::optional<TextBox> hit = cache.find(key)) {
        return *hit;
    }
    thread_local MeasureContext ctx;
    PangoLayout *layout = makeLayout(ctx.cr, text, style);
    const TextBox b = layoutBox(layout);
    g_object_unref(layout);
    cache.add(std::move(key), b);
    return b;
}

Point2 boxTopLeft(Point2 anchorFig, const TextBox &b, Anchor anchor) {
    switch (anchor) {
    case Anchor::kCenter:
        return {anchorFig.x - b.width / 2, anchorFig.y - b.height / 2};
    case Anchor::kLeft:
        return {anchorFig.x, anchorFig.y - b.height / 2};
    case Anchor::kRight:
        return {anchorFig.x - b.width, anchorFig.y - b.height / 2};
    case Anchor::kTopLeft:
        return anchorFig;
    case Anchor::kBottomLeft:
        return {anchorFig.x, anchorFig.y - b.height};
    case Anchor::kBottomCenter:
        return {anchorFig.x - b.width / 2, anchorFig.y - b.height};
    }
    return anchorFig;
}

} // namespace detail

TextExtent measureText(const std::string &text, const TextStyle &style) {
    const detail::TextBox b = detail::measure(text, style);
    return {b.width, b.height};
}

// ---- PNG codec ----

namespace detail {

namespace {

uint32_t premultiplied(Color c) {
    const uint32_t a = c.a;
    return (a << 24) | ((c.r * a / 255) << 16) | ((c.g * a / 255) << 8) | (c.b * a / 255);
}

const cairo_user_data_key_t kPixelsKey{};

} // namespace

cairo_surface_t *toSurface(const RasterImage &img) {
    // Every pixel is written below, so the buffer is not cleared first (it is freed with the surface).
    const int stride = cairo_format_stride_for_width(CAIRO_FORMAT_ARGB32, img.width);
    auto *data =
        stride > 0
            ? static_cast<unsigned char *>(std::malloc(static_cast<size_t>(stride) * static_cast<size_t>(img.height)))
            : nullptr;
    cairo_surface_t *s =
        data != nullptr ? cairo_image_surface_create_for_data(data, CAIRO_FORMAT_ARGB32, img.width, img.height, stride)
                        : nullptr;
    if (s == nullptr || cairo_surface_status(s) != CAIRO_STATUS_SUCCESS ||
        cairo_surface_set_user_data(s, &kPixelsKey, data, std::free) != CAIRO_STATUS_SUCCESS) {
        if (s != nullptr) {
            cairo_surface_destroy(s);
        }
        std::free(data);
        throw InternalError("render: cannot create a " + std::to_string(img.width) + " x " +
                            std::to_string(img.height) + " image surface");
    }
    if (img.indexed()) {
        uint32_t lut[256] = {};
        for (size_t k = 0; k < std::min<size_t>(256, img.palette.size()); ++k) {
            lut[k] = premultiplied(img.palette[k]);
        }
        for (int y = 0; y < img.height; ++y) {
            auto *row = reinterpret_cast<uint32_t *>(data + static_cast<size_t>(y) * stride);
            const uint8_t *src = img.index.data() + static_cast<size_t>(y) * img.width;
            for (int x = 0; x < img.width; ++x) {
                row[x] = lut[src[x]];
            }
        }
    } else {
        for (int y = 0; y < img.height; ++y) {
            auto *row = reinterpret_cast<uint32_t *>(data + static_cast<size_t>(y) * stride);
            const uint8_t *src = img.rgba.data() + static_cast<size_t>(y) * img.width * 4;
            for (int x = 0; x < img.width; ++x) {
                row[x] = premultiplied(Color{src[4 * x], src[4 * x + 1], src[4 * x + 2], src[4 * x + 3]});
            }
        }
    }
    cairo_surface_mark_dirty(s);
    return s;
}

RasterImage fromSurface(cairo_surface_t *s) {
    cairo_surface_flush(s);
    RasterImage img;
    img.width = cairo_image_surface_get_width(s);
    img.height = cairo_image_surface_get_height(s);
    img.rgba.resize(static_cast<size_t>(img.width) * img.height * 4);
    const unsigned char *data = cairo_image_surface_get_data(s);
    const int stride = cairo_image_surface_get_stride(s);
    const cairo_format_t fmt = cairo_image_surface_get_format(s);
    for (int y = 0; y < img.height; ++y) {
        const auto *row = reinterpret_cast<const uint32_t *>(data + static_cast<size_t>(y) * stride);
        uint8_t *dst = img.rgba.data() + static_cast<size_t>(y) * img.width * 4;
        for (int x = 0; x < img.width; ++x) {
            const uint32_t p = row[x];
            const uint32_t a = fmt == CAIRO_FORMAT_RGB24 ? 255 : (p >> 24) & 0xff;
            uint32_t r = (p >> 16) & 0xff;
            uint32_t g = (p >> 8) & 0xff;
            uint32_t b = p & 0xff;
            if (a > 0 && a < 255) {
                r = std::min<uint32_t>(255, (r * 255 + a / 2) / a);
                g = std::min<uint32_t>(255, (g * 255 + a / 2) / a);
                b = std::min<uint32_t>(255, (b * 255 + a / 2) / a);
            }
            dst[4 * x] = static_cast<uint8_t>(r);
            dst[4 * x + 1] = static_cast<uint8_t>(g);
            dst[4 * x + 2] = static_cast<uint8_t>(b);
            dst[4 * x + 3] = static_cast<uint8_t>(a);
        }
    }
    return img;
}

std::string encodeRows(int width, int height, bool alpha, const std::function<void(int, uint8_t *)> &row) {
    // Figures are flat colours: the figures' own writer (png_writer.hpp) codes their runs at a fraction of zlib's
    // time. Row by row, so a layer is never copied whole.
    return writePngRows(width, height, alpha ? 4 : 3, row);
}

/// Cairo's premultiplied sample c at alpha a as a straight one: (c * 255 + a / 2) / a (at most 255), c itself where
/// a is 0 or 255; one table for all, so a row is converted without a division.
const std::array<uint8_t, 256 * 256> &unpremultiplyTable() {
    static const std::array<uint8_t, 256 * 256> table = [] {
        std::array<uint8_t, 256 * 256> t{};
        for (uint32_t a = 0; a < 256; ++a) {
            for (uint32_t c = 0; c < 256; ++c) {
                t[a * 256 + c] =
                    static_cast<uint8_t>(a == 0 || a == 255 ? c : std::min<uint32_t>(255, (c * 255 + a / 2) / a));
            }
        }
        return t;
    }();
    return table;
}

std::string surfaceToPng(cairo_surface_t *s) {
    cairo_surface_flush(s);
    const int w = cairo_image_surface_get_width(s);
    const int h = cairo_image_surface_get_height(s);
    const unsigned char *data = cairo_image_surface_get_data(s);
    const int stride = cairo_image_surface_get_stride(s);
    const bool hasAlpha = cairo_image_surface_get_format(s) == CAIRO_FORMAT_ARGB32;
    bool opaque = true;
    for (int y = 0; y < h && opaque && hasAlpha; ++y) {
        const auto *px = reinterpret_cast<const uint32_t *>(data + static_cast<size_t>(y) * stride);
        for (int x = 0; x < w; ++x) {
            if ((px[x] >> 24) != 0xff) {
                opaque = false;
                break;
            }
        }
    }
    if (opaque) {
        // Every alpha 255 (or none): the samples are straight already.
        return encodeRows(w, h, false, [&](int y, uint8_t *dst) {
            const auto *px = reinterpret_cast<const uint32_t *>(data + static_cast<size_t>(y) * stride);
            for (int x = 0; x < w; ++x) {
                const uint32_t p = px[x];
                dst[3 * x] = static_cast<uint8_t>(p >> 16);
                dst[3 * x + 1] = static_cast<uint8_t>(p >> 8);
                dst[3 * x + 2] = static_cast<uint8_t>(p);
            }
        });
    }
    const uint8_t *un = unpremultiplyTable().data();
    return encodeRows(w, h, true, [&](int y, uint8_t *dst) {
        const auto *px = reinterpret_cast<const uint32_t *>(data + static_cast<size_t>(y) * stride);
        for (int x = 0; x < w; ++x) {
            const uint32_t p = px[x];
            const size_t a = p >> 24;
            const uint8_t *row = un + a * 256;
            dst[4 * x] = row[(p >> 16) & 0xffU];
            dst[4 * x + 1] = row[(p >> 8) & 0xffU];
            dst[4 * x + 2] = row[p & 0xffU];
            dst[4 * x + 3] = static_cast<uint8_t>(a);
        }
    });
}

} // namespace detail

std::string OutputCanvas::pngOfTopRows(int /*rows*/) {
    throw InternalError("render: only a PNG canvas gives its raster so far");
}

std::string encodePng(const RasterImage &img) {
    if (img.indexed()) {
        const size_t n = static_cast<size_t>(std::max(0, img.width)) * static_cast<size_t>(std::max(0, img.height));
        if (n == 0 || img.index.size() != n || img.palette.size() > 255) {
            throw InternalError("render: encodePng: bad indexed raster " + std::to_string(img.width) + " x " +
                                std::to_string(img.height));
        }
        // An indexed PNG: a byte a pixel to compress instead of three or four. Indices past the palette name one
        // transparent entry added at its end.
        const auto past = static_cast<uint8_t>(img.palette.size());
        const bool anyPast = std::any_of(img.index.begin(), img.index.end(), [past](uint8_t v) { return v >= past; });
        std::vector<uint8_t> palette;
        for (const Color &c : img.palette) {
            palette.insert(palette.end(), {c.r, c.g, c.b, c.a});
        }
        if (anyPast) {
            palette.insert(palette.end(), {0, 0, 0, 0});
        }
        const size_t w = static_cast<size_t>(img.width);
        return detail::writePngRows(
            img.width, img.height, 1,
            [&](int y, uint8_t *dst) {
                const uint8_t *src = img.index.data() + w * static_cast<size_t>(y);
                for (size_t x = 0; x < w; ++x) {
                    dst[x] = std::min(src[x], past);
                }
            },
            &palette);
    }
    if (img.width <= 0 || img.height <= 0 || img.rgba.size() != static_cast<size_t>(img.width) * img.height * 4) {
        throw InternalError("render: encodePng: bad raster " + std::to_string(img.width) + " x " +
                            std::to_string(img.height));
    }
    bool opaque = true;
    for (size_t i = 3; i < img.rgba.size() && opaque; i += 4) {
        opaque = img.rgba[i] == 255;
    }
    const size_t rowBytes = static_cast<size_t>(img.width) * 4;
    return detail::encodeRows(img.width, img.height, !opaque, [&](int y, uint8_t *dst) {
        const uint8_t *src = img.rgba.data() + rowBytes * static_cast<size_t>(y);
        if (!opaque) {
            std::memcpy(dst, src, rowBytes);
            return;
        }
        for (int x = 0; x < img.width; ++x) {
            dst[3 * x] = src[4 * x];
            dst[3 * x + 1] = src[4 * x + 1];
            dst[3 * x + 2] = src[4 * x + 2];
        }
    });
}

RasterImage decodePng(const std::string &bytes, const std::string &name) {
    Image png;
    try {
        png = ag::decodePng(bytes, "render: " + name);
    } catch (const InputError &e) {
        throw InputError(std::string(e.what()) + " (not a readable PNG)");
    }
    RasterImage img;
    img.width = png.width;
    img.height = png.height;
    const size_t n = static_cast<size_t>(png.width) * static_cast<size_t>(png.height);
    const size_t bps = png.bitDepth == 16 ? 2 : 1;
    img.rgba.resize(n * 4);
    for (size_t i = 0; i < n; ++i) {
        // 16-bit samples: the high byte (host-endian uint16).
        auto sample = [&](int c) {
            const size_t at = (i * static_cast<size_t>(png.channels) + static_cast<size_t>(c)) * bps;
            uint16_t v = 0;
            std::memcpy(&v, &png.data[at], bps);
            return bps == 1 ? png.data[at] : static_cast<uint8_t>(v >> 8);
        };
        const bool grey = png.channels <= 2;
        img.rgba[4 * i] = sample(0);
        img.rgba[4 * i + 1] = sample(grey ? 0 : 1);
        img.rgba[4 * i + 2] = sample(grey ? 0 : 2);
        img.rgba[4 * i + 3] = png.channels == 2 ? sample(1) : png.channels == 4 ? sample(3) : 255;
    }
    return img;
}

// ---- RecordingCanvas ----

void RecordingCanvas::beginLayer(const std::string &name) {
    current_ = name;
    layers.push_back(name);
}

void RecordingCanvas::endLayer() {
    current_.clear();
}

void RecordingCanvas::polyline(const std::vector<Point2> &pts, const Stroke &stroke, bool closed) {
    DrawOp op;
    op.kind = DrawOp::Kind::kPolyline;
    op.layer = current_;
    op.points = pts;
    if (closed && !pts.empty()) {
        op.points.push_back(pts.front());
    }
    op.stroke = stroke;
    ops.push_back(std::move(op));
}

void RecordingCanvas::segments(const std::vector<Segment> &segs, const Stroke &stroke) {
    DrawOp op;
    op.kind = DrawOp::Kind::kSegments;
    op.layer = current_;
    for (const Segment &s : segs) {
        op.points.push_back(s.a);
        op.points.push_back(s.b);
    }
    op.stroke = stroke;
    ops.push_back(std::move(op));
}

void RecordingCanvas::polygon(const Polygon &poly, const Fill &fill, const Stroke &stroke) {
    DrawOp op;
    op.kind = DrawOp::Kind::kPolygon;
    op.layer = current_;
    op.points = poly.outer;
    op.holes = poly.holes.size();
    op.fill = fill;
    op.stroke = stroke;
    ops.push_back(std::move(op));
}

void RecordingCanvas::circle(Point2 center, double radius, const Fill &fill, const Stroke &stroke) {
    DrawOp op;
    op.kind = DrawOp::Kind::kCircle;
    op.layer = current_;
    op.points = {center};
    op.radius = radius;
    op.fill = fill;
    op.stroke = stroke;
    ops.push_back(std::move(op));
}

void RecordingCanvas::text(Point2 at, const std::string &text, const TextStyle &style) {
    DrawOp op;
    op.kind = DrawOp::Kind::kText;
    op.layer = current_;
    op.points = {at};
    op.text = text;
    op.textStyle = style;
    ops.push_back(std::move(op));
}

void RecordingCanvas::image(const RasterImage &img, Point2 topLeft, double /*cellSize*/) {
    DrawOp op;
    op.kind = DrawOp::Kind::kImage;
    op.layer = current_;
    op.points = {topLeft};
    op.imageWidth = img.width;
    op.imageHeight = img.height;
    ops.push_back(std::move(op));
}

std::vector<DrawOp> RecordingCanvas::opsIn(const std::string &layer) const {
    std::vector<DrawOp> out;
    for (const DrawOp &op : ops) {
        if (op.layer == layer) {
            out.push_back(op);
        }
    }
    return out;
}

} // namespace ag::render
