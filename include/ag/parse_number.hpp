#pragma once
/// @file parse_number.hpp
/// Strict number parsing for command-line values ("X,Y" points, coordinates).
#include <cmath>
#include <exception>
#include <string>

namespace ag {

/// Parses all of `text` (leading spaces and trailing spaces allowed) as a finite decimal number.
/// @return false if it is not one.
inline bool parseNumber(const std::string &text, double &out) {
    size_t used = 0;
    double v = 0.0;
    try {
        v = std::stod(text, &used);
    } catch (const std::exception &) {
        return false;
    }
    while (used < text.size() && text[used] == ' ') {
        ++used;
    }
    if (used == 0 || used != text.size() || !std::isfinite(v)) {
        return false;
    }
    out = v;
    return true;
}

} // namespace ag
