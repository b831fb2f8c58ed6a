#pragma once
/// @file parse_number.hpp
/// Strict number parsing and the little text helpers for command-line and list values ("X,Y" points, coordinates,
/// comma-separated lists), shared by every command, exporter and the sweep spec reader.
#include <cctype>
#include <cmath>
#include <exception>
#include <string>
#include <vector>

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

/// `text` without leading and trailing white space.
inline std::string trim(const std::string &text) {
    size_t b = 0;
    size_t e = text.size();
    while (b < e && std::isspace(static_cast<unsigned char>(text[b])) != 0) {
        ++b;
    }
    while (e > b && std::isspace(static_cast<unsigned char>(text[e - 1])) != 0) {
        --e;
    }
    return text.substr(b, e - b);
}

/// The parts of `text` between separators, each trimmed; "" gives one empty part, "a," gives "a" and "".
inline std::vector<std::string> split(const std::string &text, char sep) {
    std::vector<std::string> out;
    size_t start = 0;
    while (true) {
        const size_t p = text.find(sep, start);
        out.push_back(trim(text.substr(start, p == std::string::npos ? std::string::npos : p - start)));
        if (p == std::string::npos) {
            return out;
        }
        start = p + 1;
    }
}

} // namespace ag
