#pragma once
/// @file types.hpp
/// Plain value types shared by all stages.
///
/// Coordinate conventions (the only place they are defined):
///   pixel frame: x = column, y = row, rows grow downwards; cell (c, r) covers [c, c+1) x [r, r+1),
///                its centre is (c + 0.5, r + 0.5). All geometry in stage results is in this frame.
///   world frame: ROS map_server convention, metres, y up. `origin` is the world pose (x, y, yaw) of
///                the lower-left corner of the image (the corner of cell (0, height-1)); the image is
///                rotated by yaw (counter-clockwise) about that corner:
///                  u = x * res,  v = (height - y) * res              (metres in the image's own frame)
///                  world.x = origin.x + u cos(yaw) - v sin(yaw)
///                  world.y = origin.y + u sin(yaw) + v cos(yaw)
///                With yaw 0 this is world.x = origin.x + x * res, world.y = origin.y + (height - y) * res.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace ag {

struct Point2 {
    double x = 0.0;
    double y = 0.0;
    bool operator==(const Point2 &) const = default;
};

inline double dist(Point2 a, Point2 b) {
    return std::hypot(a.x - b.x, a.y - b.y);
}

/// A closed ring of points (first point not repeated at the end).
using Ring = std::vector<Point2>;

/// A polygon: an outer ring (counter-clockwise in the pixel frame as drawn) plus holes.
struct Polygon {
    Ring outer;
    std::vector<Ring> holes;
    bool operator==(const Polygon &) const = default;
};

struct Segment {
    Point2 a;
    Point2 b;
    bool operator==(const Segment &) const = default;
};

/// Map metadata: size, resolution and world origin.
struct MapMeta {
    std::string name;          ///< map name (file stem)
    std::string sourcePath;    ///< file the map was loaded from ("" for built-in)
    int width = 0;             ///< [cells]
    int height = 0;            ///< [cells]
    double resolutionM = 0.05; ///< [m/cell] [> 0]
    Point2 originM;            ///< world position of the image's lower-left corner [m]
    double originYawRad = 0.0; ///< rotation of the image about that corner, counter-clockwise [rad]

    /// Pixel frame -> world frame (rotated by originYawRad about the origin).
    [[nodiscard]] Point2 toWorld(Point2 px) const {
        const double u = px.x * resolutionM;
        const double v = (height - px.y) * resolutionM;
        if (originYawRad == 0.0) { // exactly the unrotated formula, so yaw-0 outputs stay byte-identical
            return {originM.x + u, originM.y + v};
        }
        const double c = std::cos(originYawRad);
        const double s = std::sin(originYawRad);
        return {originM.x + u * c - v * s, originM.y + u * s + v * c};
    }
    /// World frame -> pixel frame (continuous); the inverse of toWorld.
    [[nodiscard]] Point2 toPixel(Point2 w) const {
        double du = w.x - originM.x;
        double dv = w.y - originM.y;
        if (originYawRad != 0.0) {
            const double c = std::cos(originYawRad);
            const double s = std::sin(originYawRad);
            const double u = du * c + dv * s;
            dv = -du * s + dv * c;
            du = u;
        }
        return {du / resolutionM, height - dv / resolutionM};
    }
    [[nodiscard]] double toMetres(double px) const { return px * resolutionM; }
    [[nodiscard]] double toPixels(double m) const { return m / resolutionM; }
    [[nodiscard]] bool inside(int c, int r) const { return c >= 0 && r >= 0 && c < width && r < height; }
    bool operator==(const MapMeta &) const = default;
};

/// Cell classes of an occupancy grid.
enum class Cell : uint8_t { kFree = 0, kOccupied = 1, kUnknown = 2 };

/// The grey value map_server writes for unknown space (and this tool for transparent pixels).
inline constexpr uint8_t kMapUnknownGrey = 205;

/// An occupancy grid, row-major, `cells[r * width + c]`.
struct OccupancyGrid {
    MapMeta meta;
    std::vector<Cell> cells;
    std::vector<uint8_t> grey; ///< the image as loaded, grey 0..255 (for rendering the `map` layer)

    [[nodiscard]] Cell at(int c, int r) const { return cells[static_cast<size_t>(r) * meta.width + c]; }
    [[nodiscard]] bool isFree(int c, int r) const { return meta.inside(c, r) && at(c, r) == Cell::kFree; }
    bool operator==(const OccupancyGrid &) const = default;
};

} // namespace ag
