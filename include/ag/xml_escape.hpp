#pragma once
/// @file xml_escape.hpp
/// Escaping text for XML and HTML (SVG figures, report pages).
#include <string>

namespace ag {

/// `s` with & < > " ' replaced by their character references.
inline std::string escapeXml(const std::string &s) {
    std::string out;
    out.reserve(s.size() + 8);
    for (const char c : s) {
        switch (c) {
        case '&':
            out += "&amp;";
            break;
        case '<':
            out += "&lt;";
            break;
        case '>':
            out += "&gt;";
            break;
        case '"':
            out += "&quot;";
            break;
        case '\'':
            out += "&#39;";
            break;
        default:
            out += c;
        }
    }
    return out;
}

} // namespace ag
