#include "html_util.hpp"

#include "ag/xml_escape.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

namespace ag::report::detail {

std::string esc(const std::string &s) {
    return escapeXml(s);
}

std::string urlPath(const std::string &relPath) {
    static const char *kHex = "0123456789ABCDEF";
    std::string out;
    for (const char ch : relPath) {
        const auto c = static_cast<unsigned char>(ch);
        if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '/' || c == '.' ||
            c == '-' || c == '_' || c == '~') {
            out += static_cast<char>(c);
        } else {
            out += '%';
            out += kHex[c >> 4];
            out += kHex[c & 15];
        }
    }
    return out;
}

std::string scriptJson(const nlohmann::json &j) {
    const std::string raw = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    std::string out;
    out.reserve(raw.size());
    for (size_t i = 0; i < raw.size(); ++i) {
        // "<" only occurs inside JSON strings, where the escape \u003c means the same character.
        if (raw[i] == '<') {
            out += "\\u003c";
        } else {
            out += raw[i];
        }
    }
    return out;
}

std::string num(double v, int decimals) {
    if (!std::isfinite(v)) {
        return "";
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return buf;
}

std::string text(const nlohmann::json &v) {
    if (v.is_string()) {
        return v.get<std::string>();
    }
    if (v.is_boolean()) {
        return v.get<bool>() ? "true" : "false";
    }
    if (v.is_number_integer()) {
        return std::to_string(v.get<long long>());
    }
    if (v.is_number()) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.6g", v.get<double>());
        return buf;
    }
    if (v.is_null()) {
        return "";
    }
    return v.dump();
}

const nlohmann::json &field(const nlohmann::json &j, const std::string &key) {
    static const nlohmann::json kNull;
    if (!j.is_object()) {
        return kNull;
    }
    const auto it = j.find(key);
    return it == j.end() ? kNull : *it;
}

std::string dataUri(const std::string &mime, const std::string &bytes) {
    static const char *kTable = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out = "data:" + mime + ";base64,";
    out.reserve(out.size() + (bytes.size() + 2) / 3 * 4);
    size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const uint32_t n = (static_cast<uint32_t>(static_cast<uint8_t>(bytes[i])) << 16) |
                           (static_cast<uint32_t>(static_cast<uint8_t>(bytes[i + 1])) << 8) |
                           static_cast<uint8_t>(bytes[i + 2]);
        for (int shift : {18, 12, 6, 0}) {
            out += kTable[(n >> shift) & 63U];
        }
    }
    if (i < bytes.size()) {
        uint32_t n = static_cast<uint32_t>(static_cast<uint8_t>(bytes[i])) << 16;
        if (i + 1 < bytes.size()) {
            n |= static_cast<uint32_t>(static_cast<uint8_t>(bytes[i + 1])) << 8;
        }
        out += kTable[(n >> 18) & 63U];
        out += kTable[(n >> 12) & 63U];
        out += i + 1 < bytes.size() ? kTable[(n >> 6) & 63U] : '=';
        out += '=';
    }
    return out;
}

std::string relativePath(const std::string &path, const std::string &base) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
    const fs::path b = fs::weakly_canonical(fs::absolute(base, ec), ec);
    fs::path rel = p.lexically_relative(b);
    if (rel.empty()) {
        return path;
    }
    return rel.generic_string();
}

} // namespace ag::report::detail
