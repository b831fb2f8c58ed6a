// Netpbm (PBM, PGM, PPM; P1-P6) decoding, hand-written: Debian's libnetpbm ends the process on a bad file, and
// cv::imdecode does not rescale maxval != 255 and picks its decoder by content, so a damaged PNM could reach an
// unrelated codec. Every error is an InputError naming the file.
#include "netpbm.hpp"

#include "ag/errors.hpp"

#include <cctype>
#include <limits>
#include <string>

namespace ag::netpbm {

namespace {

std::string err(const std::string &file, const std::string &what) {
    return "map_io: " + file + ": " + what; // the map loader's prefix: PNM files are read only as maps
}

} // namespace

PnmHeader parsePnm(const std::string &b, const std::string &name) {
    PnmHeader h;
    h.kind = b[1];
    // Netpbm requires whitespace after the magic number; without it the file is not PNM at all.
    if (b.size() < 3 || std::isspace(static_cast<unsigned char>(b[2])) == 0) {
        throw InputError(
            err(name, "corrupt PNM header: no whitespace after the magic number P" + std::string(1, h.kind)));
    }
    size_t pos = 2;
    auto token = [&](const char *what) -> long long {
        // Skip whitespace and comments.
        while (pos < b.size()) {
            const char c = b[pos];
            if (c == '#') {
                while (pos < b.size() && b[pos] != '\n' && b[pos] != '\r') {
                    ++pos;
                }
            } else if (std::isspace(static_cast<unsigned char>(c)) != 0) {
                ++pos;
            } else {
                break;
            }
        }
        long long v = 0;
        size_t digits = 0;
        while (pos < b.size() && std::isdigit(static_cast<unsigned char>(b[pos])) != 0) {
            if (v > 1000000000LL) {
                throw InputError(err(name, std::string("corrupt PNM header: ") + what + " too large"));
            }
            v = v * 10 + (b[pos] - '0');
            ++pos;
            ++digits;
        }
        if (digits == 0) {
            throw InputError(err(name, std::string("corrupt or truncated PNM header: no ") + what));
        }
        return v;
    };
    h.width = token("width");
    h.height = token("height");
    h.maxval = (h.kind == '1' || h.kind == '4') ? 1 : token("maxval");
    if (h.width <= 0 || h.height <= 0 || h.width > std::numeric_limits<int>::max() ||
        h.height > std::numeric_limits<int>::max()) {
        throw InputError(err(name, "corrupt PNM header: invalid size " + std::to_string(h.width) + " x " +
                                       std::to_string(h.height)));
    }
    if (h.maxval <= 0 || h.maxval > 65535) {
        throw InputError(err(name, "corrupt PNM header: maxval " + std::to_string(h.maxval) + " not in 1..65535"));
    }
    // Exactly one whitespace character separates the header from the pixel data.
    if (pos >= b.size()) {
        throw InputError(err(name, "truncated PNM: no pixel data"));
    }
    if (std::isspace(static_cast<unsigned char>(b[pos])) == 0) {
        throw InputError(err(name, "corrupt PNM header: unexpected character after the header"));
    }
    h.dataOffset = pos + 1;
    return h;
}

cv::Mat decodePnm(const std::string &b, const std::string &name) {
    const PnmHeader h = parsePnm(b, name);
    const int w = static_cast<int>(h.width);
    const int ht = static_cast<int>(h.height);
    const bool colour = h.kind == '3' || h.kind == '6';
    const int ch = colour ? 3 : 1;
    cv::Mat out(ht, w, colour ? CV_8UC3 : CV_8UC1);
    const size_t n = static_cast<size_t>(w) * static_cast<size_t>(ht) * static_cast<size_t>(ch);
    auto scale = [&](long long v) -> uint8_t {
        if (v > h.maxval) {
            throw InputError(err(name, "corrupt PNM: sample value " + std::to_string(v) + " above maxval " +
                                           std::to_string(h.maxval)));
        }
        return static_cast<uint8_t>(h.maxval == 255 ? v : (v * 255 + h.maxval / 2) / h.maxval);
    };
    uint8_t *dst = out.ptr<uint8_t>();
    // Sample i of the file goes to byte `at(i)` of `out`: colour files store RGB, OpenCV's order is BGR.
    auto at = [&](size_t i) { return colour ? i - i % 3 + (2 - i % 3) : i; };
    const auto *src = reinterpret_cast<const unsigned char *>(b.data() + h.dataOffset);
    if (h.kind == '4') {
        const size_t rowBytes = (static_cast<size_t>(w) + 7) / 8;
        for (int r = 0; r < ht; ++r) {
            for (int c = 0; c < w; ++c) {
                const unsigned bit =
                    (src[static_cast<size_t>(r) * rowBytes + static_cast<size_t>(c) / 8] >> (7 - c % 8)) & 1U;
                dst[static_cast<size_t>(r) * static_cast<size_t>(w) + static_cast<size_t>(c)] = bit != 0 ? 0 : 255;
            }
        }
        return out;
    }
    if (h.kind == '5' || h.kind == '6') {
        if (h.maxval <= 255) {
            for (size_t i = 0; i < n; ++i) {
                dst[at(i)] = scale(src[i]);
            }
        } else {
            for (size_t i = 0; i < n; ++i) {
                dst[at(i)] = scale((static_cast<long long>(src[2 * i]) << 8) | src[2 * i + 1]);
            }
        }
        return out;
    }
    // P1, P2, P3: ASCII samples; P1's bits need no separating whitespace.
    const bool bits = h.kind == '1';
    size_t pos = h.dataOffset;
    for (size_t i = 0; i < n; ++i) {
        while (pos < b.size() && (std::isspace(static_cast<unsigned char>(b[pos])) != 0 || b[pos] == '#')) {
            if (b[pos] == '#') {
                while (pos < b.size() && b[pos] != '\n') {
                    ++pos;
                }
            } else {
                ++pos;
            }
        }
        long long v = 0;
        size_t digits = 0;
        while (pos < b.size() && std::isdigit(static_cast<unsigned char>(b[pos])) != 0 && digits < (bits ? 1U : 7U)) {
            v = v * 10 + (b[pos] - '0');
            ++pos;
            ++digits;
        }
        if (digits == 0) {
            throw InputError(err(name, "truncated or corrupt PNM: sample " + std::to_string(i) + " of " +
                                           std::to_string(n) + " missing"));
        }
        if (bits) {
            if (v > 1) {
                throw InputError(err(name, "corrupt PBM: bit value " + std::to_string(v)));
            }
            dst[i] = v != 0 ? 0 : 255;
        } else {
            dst[at(i)] = scale(v);
        }
    }
    return out;
}

} // namespace ag::netpbm
