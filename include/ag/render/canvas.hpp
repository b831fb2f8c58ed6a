#pragma once
/// @file canvas.hpp
/// Drawing surface used by the figure layers: polylines, polygons with holes, circles, text and raster images.
/// Geometry is given in the map's pixel frame (types.hpp); sizes (line widths, radii, font sizes) are in figure
/// units (CSS pixels, 1/96 inch). A `View` maps one to the other. Backends: Cairo (PNG, PDF), a small SVG writer
/// with Inkscape layers, and `RecordingCanvas` for tests. No Cairo type appears in this header.
#include "ag/types.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace ag::render {

/// 8-bit RGBA colour, not premultiplied. Alpha 0 means "nothing is drawn".
struct Color {
    uint8_t r = 0;
    uint8_t g = 0;
    uint8_t b = 0;
    uint8_t a = 255;
    [[nodiscard]] bool visible() const { return a > 0; }
    bool operator==(const Color &) const = default;
};

/// Parses "#rgb", "#rrggbb", "#rrggbbaa" or "none". @return false if the text is not a colour.
bool parseColor(const std::string &text, Color &out);

/// "#rrggbb" (alpha dropped).
std::string toHex(Color c);

/// A line style. A stroke with an invisible colour or width <= 0 draws nothing.
struct Stroke {
    Color color{0, 0, 0, 0};
    double width = 1.0;       ///< [figure units]
    std::vector<double> dash; ///< on/off lengths [figure units]; empty = solid
    [[nodiscard]] bool visible() const { return color.visible() && width > 0.0; }
    bool operator==(const Stroke &) const = default;
};

/// A fill colour; invisible colour = no fill.
struct Fill {
    Color color{0, 0, 0, 0};
    [[nodiscard]] bool visible() const { return color.visible(); }
    bool operator==(const Fill &) const = default;
};

/// Where a text's anchor point sits on its box.
enum class Anchor { kCenter, kLeft, kRight, kTopLeft, kBottomLeft, kBottomCenter };

struct TextStyle {
    std::string family = "DejaVu Sans";
    double size = 11.0; ///< font size [figure units]
    bool bold = false;
    Color color{0, 0, 0, 255};
    Color halo{255, 255, 255, 0}; ///< outline drawn under the glyphs for legibility; alpha 0 = none
    double haloWidth = 0.0;       ///< [figure units]
    Anchor anchor = Anchor::kCenter;
    bool operator==(const TextStyle &) const = default;
};

/// Size of a laid-out text [figure units].
struct TextExtent {
    double width = 0.0;
    double height = 0.0;
};

/// Measures a text with Pango (the same layout the backends draw).
TextExtent measureText(const std::string &text, const TextStyle &style);

/// A raster, row-major: RGBA (4 bytes per pixel, not premultiplied), or, when `palette` is not empty, one byte
/// per pixel in `index` naming a palette colour (an index past the palette is transparent). Layers of a few
/// colours per map cell (map classes, errors) use the indexed form: a quarter of the memory, one table look-up a
/// pixel on the way to Cairo, and an indexed PNG in SVG.
struct RasterImage {
    int width = 0;
    int height = 0;
    std::vector<uint8_t> rgba;  ///< RGBA form: width * height * 4 bytes (empty when indexed)
    std::vector<uint8_t> index; ///< indexed form: width * height palette indices
    std::vector<Color> palette; ///< indexed form: at most 256 colours; empty = RGBA form
    [[nodiscard]] bool indexed() const { return !palette.empty(); }
};

/// Mapping from the map's pixel frame to figure units, and the pixel density of raster output.
struct View {
    Point2 originPx;         ///< map-pixel point drawn at the figure's top-left corner
    double scale = 1.0;      ///< figure units per map pixel [> 0]
    int width = 0;           ///< figure width [figure units]
    int height = 0;          ///< figure height [figure units]
    double pixelRatio = 1.0; ///< raster pixels per figure unit (dpi / 96)
    int mapBottom = 0;       ///< figure y where the map frame ends (a legend strip may follow); 0 = height

    [[nodiscard]] Point2 toFigure(Point2 p) const { return {(p.x - originPx.x) * scale, (p.y - originPx.y) * scale}; }
    [[nodiscard]] Point2 fromFigure(Point2 f) const { return {f.x / scale + originPx.x, f.y / scale + originPx.y}; }
    [[nodiscard]] int mapFrameBottom() const { return mapBottom > 0 ? mapBottom : height; }
    [[nodiscard]] int rasterWidth() const;
    [[nodiscard]] int rasterHeight() const;
};

/// The drawing interface every layer function talks to.
class Canvas {
  public:
    explicit Canvas(View view) : view_(view) {}
    virtual ~Canvas() = default;
    Canvas(const Canvas &) = delete;
    Canvas &operator=(const Canvas &) = delete;

    [[nodiscard]] const View &view() const { return view_; }

    /// Starts a named layer (an Inkscape layer in SVG); layers do not nest.
    virtual void beginLayer(const std::string &name) = 0;
    virtual void endLayer() = 0;
    /// Names the next element drawn (an SVG id, e.g. "area-12", so Inkscape can select it); other backends
    /// ignore it.
    virtual void nameNext(const std::string &id) { (void)id; }
    /// An open (or, with `closed`, closed) polyline [map px].
    virtual void polyline(const std::vector<Point2> &pts, const Stroke &stroke, bool closed = false) = 0;
    /// Many independent line segments in one style [map px].
    virtual void segments(const std::vector<Segment> &segs, const Stroke &stroke) = 0;
    /// A polygon with holes, filled even-odd [map px].
    virtual void polygon(const Polygon &poly, const Fill &fill, const Stroke &stroke) = 0;
    /// A circle around `center` [map px] with `radius` [figure units].
    virtual void circle(Point2 center, double radius, const Fill &fill, const Stroke &stroke) = 0;
    /// A text anchored at `at` [map px].
    virtual void text(Point2 at, const std::string &text, const TextStyle &style) = 0;
    /// A raster whose pixel (0,0) covers map pixel `topLeft` and each raster pixel covers `cellSize` map px.
    virtual void image(const RasterImage &img, Point2 topLeft, double cellSize) = 0;

  private:
    View view_;
};

/// One recorded drawing call (RecordingCanvas).
struct DrawOp {
    enum class Kind { kPolyline, kSegments, kPolygon, kCircle, kText, kImage };
    Kind kind = Kind::kPolyline;
    std::string layer;          ///< layer it was drawn in ("" outside any layer)
    std::vector<Point2> points; ///< polyline / segment ends / outer ring / circle centre / text anchor [map px]
    size_t holes = 0;           ///< polygon holes
    Stroke stroke;
    Fill fill;
    double radius = 0.0;
    std::string text;
    TextStyle textStyle;
    int imageWidth = 0;
    int imageHeight = 0;
};

/// A Canvas that records every call, for tests.
class RecordingCanvas final : public Canvas {
  public:
    explicit RecordingCanvas(View view) : Canvas(view) {}
    void beginLayer(const std::string &name) override;
    void endLayer() override;
    void polyline(const std::vector<Point2> &pts, const Stroke &stroke, bool closed) override;
    void segments(const std::vector<Segment> &segs, const Stroke &stroke) override;
    void polygon(const Polygon &poly, const Fill &fill, const Stroke &stroke) override;
    void circle(Point2 center, double radius, const Fill &fill, const Stroke &stroke) override;
    void text(Point2 at, const std::string &text, const TextStyle &style) override;
    void image(const RasterImage &img, Point2 topLeft, double cellSize) override;

    std::vector<DrawOp> ops;
    std::vector<std::string> layers; ///< layer names in the order they were begun
    /// Ops drawn in `layer`.
    [[nodiscard]] std::vector<DrawOp> opsIn(const std::string &layer) const;

  private:
    std::string current_;
};

/// Output formats of the Cairo / SVG backends.
enum class Format { kPng, kSvg, kPdf };

/// A canvas that produces a file's bytes when finished.
class OutputCanvas : public Canvas {
  public:
    using Canvas::Canvas;
    /// Completes the drawing and returns the encoded file. Call once; the canvas is unusable afterwards.
    virtual std::string finish() = 0;
    /// The raster drawn so far, its top `rows` pixel rows, as a PNG; drawing can go on afterwards. A figure whose
    /// first layers are another one's in the same frame gives that one on the way (figure.png gives overview.png)
    /// instead of drawing them twice. PNG canvases only. @throws InternalError on other canvases or for `rows`
    /// outside 1..rasterHeight().
    virtual std::string pngOfTopRows(int rows);
};

/// A Cairo canvas for PNG (transparent where `background` is invisible) or PDF, or the SVG writer.
/// @throws InternalError if Cairo cannot create the surface.
std::unique_ptr<OutputCanvas> makeCanvas(Format format, const View &view, Color background);

/// Encodes an RGBA raster as PNG (used for the SVG `map` layer and tests).
std::string encodePng(const RasterImage &img);

/// Decodes a PNG (any colour type libpng/Cairo reads) into RGBA. @throws InputError naming `name`.
RasterImage decodePng(const std::string &bytes, const std::string &name);

} // namespace ag::render
