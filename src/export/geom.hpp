#pragma once
// Small geometry and number helpers shared by the exporters (private to src/export).
#include "ag/types.hpp"

#include <charconv>
#include <cmath>
#include <string>

namespace ag::exportdetail {

/// Shoelace signed area; positive = counter-clockwise in a y-up frame.
inline double signedArea(const Ring &r) {
    double s = 0.0;
    for (size_t i = 0, n = r.size(); i < n; ++i) {
        const Point2 &p = r[i];
        const Point2 &q = r[(i + 1) % n];
        s += p.x * q.y - q.x * p.y;
    }
    return 0.5 * s;
}

/// Rounds to 1/scale; finite values only, and no "-0".
inline double roundTo(double v, double scale) {
    if (!std::isfinite(v)) {
        return v;
    }
    const double r = std::round(v * scale) / scale;
    return r == 0.0 ? 0.0 : r;
}

/// Metres are written with micrometre resolution, like areagraph.json.
inline double roundM(double v) {
    return roundTo(v, 1e6);
}

/// Shortest text that reads back as the same double.
inline std::string numText(double v) {
    char buf[64];
    const auto res = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, res.ptr);
}

/// Fixed-point text with `decimals` digits.
inline std::string fixedText(double v, int decimals) {
    char buf[64];
    const auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
    return std::string(buf, res.ptr);
}

} // namespace ag::exportdetail
