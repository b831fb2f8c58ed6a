#include "ag/map_io.hpp"

#include "ag/errors.hpp"
#include "ag/fs_util.hpp"
#include "netpbm.hpp"
#include "yaml_util.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <yaml-cpp/yaml.h>

namespace ag::embedded {
extern const unsigned char kDefaultMapPgm[];
extern const std::size_t kDefaultMapPgmSize;
extern const unsigned char kDefaultMapYaml[];
extern const std::size_t kDefaultMapYamlSize;
} // namespace ag::embedded

namespace ag {

namespace fs = std::filesystem;

namespace {

/// Rough upper bound of the whole pipeline's peak memory per map cell. Measured peak RSS: ~42 bytes/cell on
/// Freiburg101 scaled x2 (4.3 MP, 179 MB), ~160 bytes/cell on 1 MP of 30 % random obstacle noise (190 MB).
constexpr double kPeakBytesPerCell = 200.0;

/// Grey value written into `OccupancyGrid::grey` for transparent pixels (map_server's unknown grey).

enum class Mode { kTrinary, kScale, kRaw };

struct Thresholds {
    bool negate = false;
    double occupied = 0.65;
    double free = 0.196;
    Mode mode = Mode::kTrinary;
};

std::string err(const std::string &file, const std::string &what) {
    return "map_io: " + file + ": " + what;
}

// ---------------------------------------------------------------------------------------------- image headers

enum class Format { kPng, kPnm, kUnknown };

Format sniff(const std::string &bytes) {
    static const char kPngMagic[] = "\x89PNG\r\n\x1a\n";
    if (bytes.size() >= 8 && std::memcmp(bytes.data(), kPngMagic, 8) == 0) {
        return Format::kPng;
    }
    if (bytes.size() >= 2 && bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '6') {
        return Format::kPnm;
    }
    return Format::kUnknown;
}

uint32_t be32(const std::string &b, size_t off) {
    return (static_cast<uint32_t>(static_cast<unsigned char>(b[off])) << 24) |
           (static_cast<uint32_t>(static_cast<unsigned char>(b[off + 1])) << 16) |
           (static_cast<uint32_t>(static_cast<unsigned char>(b[off + 2])) << 8) |
           static_cast<uint32_t>(static_cast<unsigned char>(b[off + 3]));
}

std::string be32Text(uint32_t v) {
    return {static_cast<char>(v >> 24), static_cast<char>((v >> 16) & 0xFFU), static_cast<char>((v >> 8) & 0xFFU),
            static_cast<char>(v & 0xFFU)};
}

uint32_t crc32(const char *data, size_t n, uint32_t crc = 0) {
    static const std::array<uint32_t, 256> table = [] {
        std::array<uint32_t, 256> t{};
        for (uint32_t i = 0; i < 256; ++i) {
            uint32_t c = i;
            for (int k = 0; k < 8; ++k) {
                c = (c & 1U) != 0 ? 0xEDB88320U ^ (c >> 1) : c >> 1;
            }
            t[i] = c;
        }
        return t;
    }();
    crc = ~crc;
    for (size_t i = 0; i < n; ++i) {
        crc = table[(crc ^ static_cast<unsigned char>(data[i])) & 0xFFU] ^ (crc >> 8);
    }
    return ~crc;
}

struct Header {
    long long width = 0;
    long long height = 0;
};

void checkSize(long long width, long long height, const std::string &name, const MapParams &p);

/// A strict zlib/DEFLATE decoder used only to validate PNG image data before libpng sees it: libpng reports
/// corrupt streams by printing to stderr, and a crafted stream must never reach it. Follows RFC 1950/1951.
class Inflater {
  public:
    Inflater(const std::string &in, size_t limit) : in_(in), limit_(limit) { out_.reserve(limit); }

    /// Inflates the whole stream. @return an error text, empty when the stream is valid.
    std::string run() {
        if (in_.size() < 2) {
            return "no compressed data";
        }
        const auto cmf = static_cast<unsigned char>(in_[0]);
        const auto flg = static_cast<unsigned char>(in_[1]);
        if ((cmf & 0x0FU) != 8 || (cmf >> 4) > 7 || ((cmf << 8) | flg) % 31 != 0 || (flg & 0x20U) != 0) {
            return "bad zlib header";
        }
        pos_ = 2;
        int last = 0;
        do {
            last = static_cast<int>(bits(1));
            const uint32_t type = bits(2);
            std::string e;
            if (type == 0) {
                e = stored();
            } else if (type == 1) {
                e = fixed();
            } else if (type == 2) {
                e = dynamic();
            } else {
                e = "invalid block type";
            }
            if (!e.empty()) {
                return e;
            }
            if (overrun_) {
                return "compressed data ends early";
            }
        } while (last == 0);
        // Adler-32 follows, byte aligned.
        bitCount_ = 0;
        if (pos_ + 4 > in_.size()) {
            return "compressed data ends before its checksum";
        }
        // Adler-32 with the modulo taken once per 5552 bytes (the largest run that cannot overflow 32 bits).
        uint32_t a = 1;
        uint32_t b = 0;
        for (size_t i = 0; i < out_.size();) {
            const size_t end = std::min(out_.size(), i + 5552);
            for (; i < end; ++i) {
                a += out_[i];
                b += a;
            }
            a %= 65521U;
            b %= 65521U;
        }
        uint32_t stored = 0;
        for (int i = 0; i < 4; ++i) {
            stored = (stored << 8) | static_cast<unsigned char>(in_[pos_ + static_cast<size_t>(i)]);
        }
        if (stored != ((b << 16) | a)) {
            return "checksum mismatch in image data";
        }
        return {};
    }
    [[nodiscard]] const std::vector<uint8_t> &out() const { return out_; }
    /// Bytes of the input the stream occupies (valid after a successful run()).
    [[nodiscard]] size_t consumed() const { return pos_ + 4; }

  private:
    struct Huffman {
        std::array<uint16_t, 16> count{};
        std::vector<uint16_t> symbol;
    };

    uint32_t bits(int need) {
        uint32_t v = bitBuf_;
        while (bitCount_ < need) {
            if (pos_ >= in_.size()) {
                overrun_ = true;
                return 0;
            }
            v |= static_cast<uint32_t>(static_cast<unsigned char>(in_[pos_++])) << bitCount_;
            bitCount_ += 8;
        }
        bitBuf_ = v >> need;
        bitCount_ -= need;
        return v & ((1U << need) - 1U);
    }

    std::string stored() {
        bitBuf_ = 0;
        bitCount_ = 0;
        if (pos_ + 4 > in_.size()) {
            overrun_ = true;
            return {};
        }
        const auto byte = [&](size_t i) { return static_cast<uint32_t>(static_cast<unsigned char>(in_[i])); };
        const uint32_t len = byte(pos_) | (byte(pos_ + 1) << 8);
        const uint32_t nlen = byte(pos_ + 2) | (byte(pos_ + 3) << 8);
        pos_ += 4;
        if (len != (~nlen & 0xFFFFU)) {
            return "bad stored block length";
        }
        if (pos_ + len > in_.size()) {
            overrun_ = true;
            return {};
        }
        if (out_.size() + len > limit_) {
            return "more image data than the header says";
        }
        out_.insert(out_.end(), in_.begin() + static_cast<std::ptrdiff_t>(pos_),
                    in_.begin() + static_cast<std::ptrdiff_t>(pos_ + len));
        pos_ += len;
        return {};
    }

    /// Builds a canonical code; @return < 0 over-subscribed, 0 complete, > 0 incomplete.
    static int build(Huffman &h, const uint16_t *lengths, int n) {
        h.count.fill(0);
        for (int i = 0; i < n; ++i) {
            ++h.count[lengths[i]];
        }
        if (h.count[0] == n) {
            h.symbol.clear();
            return 0;
        }
        int left = 1;
        for (size_t len = 1; len < 16; ++len) {
            left <<= 1;
            left -= h.count[len];
            if (left < 0) {
                return left;
            }
        }
        std::array<uint16_t, 16> offs{};
        for (size_t len = 1; len < 15; ++len) {
            offs[len + 1] = static_cast<uint16_t>(offs[len] + h.count[len]);
        }
        h.symbol.assign(static_cast<size_t>(n), 0);
        for (int sym = 0; sym < n; ++sym) {
            if (lengths[sym] != 0) {
                h.symbol[offs[lengths[sym]]++] = static_cast<uint16_t>(sym);
            }
        }
        return left;
    }

    int decode(const Huffman &h) {
        int code = 0;
        int first = 0;
        int index = 0;
        for (size_t len = 1; len < 16; ++len) {
            code |= static_cast<int>(bits(1));
            if (overrun_) {
                return -1;
            }
            const int count = h.count[len];
            if (code - count < first) {
                return h.symbol[static_cast<size_t>(index + (code - first))];
            }
            index += count;
            first += count;
            first <<= 1;
            code <<= 1;
        }
        return -2;
    }

    std::string codes(const Huffman &lit, const Huffman &dist) {
        static constexpr std::array<uint16_t, 29> kLenBase = {3,  4,  5,  6,   7,   8,   9,   10,  11, 13,
                                                              15, 17, 19, 23,  27,  31,  35,  43,  51, 59,
                                                              67, 83, 99, 115, 131, 163, 195, 227, 258};
        static constexpr std::array<uint8_t, 29> kLenExtra = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                                              2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
        static constexpr std::array<uint16_t, 30> kDistBase = {
            1,   2,   3,   4,   5,   7,    9,    13,   17,   25,   33,   49,   65,    97,    129,
            193, 257, 385, 513, 769, 1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
        static constexpr std::array<uint8_t, 30> kDistExtra = {0, 0, 0, 0, 1, 1, 2, 2,  3,  3,  4,  4,  5,  5,  6,
                                                               6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};
        while (true) {
            int sym = decode(lit);
            if (overrun_) {
                return {};
            }
            if (sym < 0) {
                return "invalid literal/length code";
            }
            if (sym < 256) {
                if (out_.size() >= limit_) {
                    return "more image data than the header says";
                }
                out_.push_back(static_cast<uint8_t>(sym));
                continue;
            }
            if (sym == 256) {
                return {};
            }
            sym -= 257;
            if (sym >= 29) {
                return "invalid length code";
            }
            const size_t len = kLenBase[static_cast<size_t>(sym)] + bits(kLenExtra[static_cast<size_t>(sym)]);
            const int dsym = decode(dist);
            if (overrun_) {
                return {};
            }
            if (dsym < 0 || dsym >= 30) {
                return "invalid distance code";
            }
            const size_t d = kDistBase[static_cast<size_t>(dsym)] + bits(kDistExtra[static_cast<size_t>(dsym)]);
            if (d > out_.size()) {
                return "distance too far back";
            }
            if (out_.size() + len > limit_) {
                return "more image data than the header says";
            }
            const size_t from = out_.size() - d;
            for (size_t i = 0; i < len; ++i) {
                out_.push_back(out_[from + i]);
            }
        }
    }

    std::string fixed() {
        if (!fixedBuilt_) {
            std::array<uint16_t, 320> l{};
            size_t s = 0;
            for (; s < 144; ++s) {
                l[s] = 8;
            }
            for (; s < 256; ++s) {
                l[s] = 9;
            }
            for (; s < 280; ++s) {
                l[s] = 7;
            }
            for (; s < 288; ++s) {
                l[s] = 8;
            }
            build(fixedLit_, l.data(), 288);
            for (s = 0; s < 30; ++s) {
                l[s] = 5;
            }
            build(fixedDist_, l.data(), 30);
            fixedBuilt_ = true;
        }
        return codes(fixedLit_, fixedDist_);
    }

    std::string dynamic() {
        static constexpr std::array<uint8_t, 19> kOrder = {16, 17, 18, 0, 8,  7, 9,  6, 10, 5,
                                                           11, 4,  12, 3, 13, 2, 14, 1, 15};
        const int nlen = static_cast<int>(bits(5)) + 257;
        const int ndist = static_cast<int>(bits(5)) + 1;
        const int ncode = static_cast<int>(bits(4)) + 4;
        if (overrun_) {
            return {};
        }
        if (nlen > 286 || ndist > 30) {
            return "bad code counts";
        }
        std::array<uint16_t, 320> lengths{};
        for (int i = 0; i < ncode; ++i) {
            lengths[kOrder[static_cast<size_t>(i)]] = static_cast<uint16_t>(bits(3));
        }
        Huffman lencode;
        if (build(lencode, lengths.data(), 19) != 0) {
            return "incomplete code-length code";
        }
        int index = 0;
        while (index < nlen + ndist) {
            int sym = decode(lencode);
            if (overrun_) {
                return {};
            }
            if (sym < 0) {
                return "invalid code-length code";
            }
            if (sym < 16) {
                lengths[static_cast<size_t>(index++)] = static_cast<uint16_t>(sym);
                continue;
            }
            uint16_t len = 0;
            int repeat = 0;
            if (sym == 16) {
                if (index == 0) {
                    return "repeat with no first length";
                }
                len = lengths[static_cast<size_t>(index - 1)];
                repeat = 3 + static_cast<int>(bits(2));
            } else if (sym == 17) {
                repeat = 3 + static_cast<int>(bits(3));
            } else {
                repeat = 11 + static_cast<int>(bits(7));
            }
            if (index + repeat > nlen + ndist) {
                return "too many code lengths";
            }
            while (repeat-- > 0) {
                lengths[static_cast<size_t>(index++)] = len;
            }
        }
        if (lengths[256] == 0) {
            return "no end-of-block code";
        }
        Huffman lit;
        Huffman dist;
        int e = build(lit, lengths.data(), nlen);
        if (e < 0 || (e > 0 && nlen - lit.count[0] != 1)) {
            return "bad literal/length code";
        }
        e = build(dist, lengths.data() + nlen, ndist);
        if (e < 0 || (e > 0 && ndist - dist.count[0] != 1)) {
            return "bad distance code";
        }
        return codes(lit, dist);
    }

    const std::string &in_;
    size_t limit_;
    size_t pos_ = 0;
    uint32_t bitBuf_ = 0;
    int bitCount_ = 0;
    bool overrun_ = false;
    std::vector<uint8_t> out_;
    Huffman fixedLit_;
    Huffman fixedDist_;
    bool fixedBuilt_ = false;
};

struct PngInfo {
    Header size;
    std::string clean; ///< signature + critical chunks (+ valid tRNS): what is handed to the decoder
};

/// Validates a PNG completely without libpng: chunk structure and CRCs, IHDR fields, PLTE/tRNS, the zlib stream
/// of the image data and every row's filter byte. Ancillary chunks are dropped from `clean`, so libpng never has a
/// reason to print a warning either. Huge maps are refused on the header's word, before anything is inflated.
PngInfo checkPng(const std::string &b, const std::string &name, const MapParams &p) {
    if (b.size() < 8 + 25) {
        throw InputError(err(name, "truncated PNG (" + std::to_string(b.size()) + " bytes, no complete header)"));
    }
    if (be32(b, 8) != 13 || b.compare(12, 4, "IHDR") != 0) {
        throw InputError(err(name, "corrupt PNG: first chunk is not IHDR"));
    }
    PngInfo info;
    Header &h = info.size;
    h.width = be32(b, 16);
    h.height = be32(b, 20);
    const int depth = static_cast<unsigned char>(b[24]);
    const int colour = static_cast<unsigned char>(b[25]);
    const int interlace = static_cast<unsigned char>(b[28]);
    if (h.width == 0 || h.height == 0 || h.width > 0x7FFFFFFFLL || h.height > 0x7FFFFFFFLL) {
        throw InputError(
            err(name, "corrupt PNG: invalid size " + std::to_string(h.width) + " x " + std::to_string(h.height)));
    }
    const bool okDepth = (colour == 0 && (depth == 1 || depth == 2 || depth == 4 || depth == 8 || depth == 16)) ||
                         (colour == 3 && (depth == 1 || depth == 2 || depth == 4 || depth == 8)) ||
                         ((colour == 2 || colour == 4 || colour == 6) && (depth == 8 || depth == 16));
    if (!okDepth) {
        throw InputError(err(name, "corrupt PNG: invalid colour type " + std::to_string(colour) + " / bit depth " +
                                       std::to_string(depth)));
    }
    if (b[26] != 0 || b[27] != 0 || interlace > 1) {
        throw InputError(err(name, "corrupt PNG: unknown compression, filter or interlace method"));
    }
    // Refuse huge maps on the header's word, before reading (or letting libpng allocate) anything else.
    checkSize(h.width, h.height, name, p);
    if (crc32(b.data() + 12, 17) != be32(b, 29)) {
        throw InputError(err(name, "corrupt PNG: IHDR chunk CRC mismatch"));
    }
    info.clean.assign(b, 0, 8 + 25);
    std::string idat;
    size_t off = 8 + 25;
    long paletteEntries = -1;
    bool sawIdat = false;
    bool idatDone = false;
    while (true) {
        if (off + 12 > b.size()) {
            throw InputError(err(name, "truncated PNG (ends before the IEND chunk)"));
        }
        const uint32_t len = be32(b, off);
        const std::string type = b.substr(off + 4, 4);
        if (len > 0x7FFFFFFFU || off + 12 + static_cast<size_t>(len) > b.size()) {
            throw InputError(err(name, "truncated PNG (chunk '" + type + "' runs past the end of the file)"));
        }
        for (char c : type) {
            if (std::isalpha(static_cast<unsigned char>(c)) == 0) {
                throw InputError(err(name, "corrupt PNG: bad chunk type at byte " + std::to_string(off + 4)));
            }
        }
        const uint32_t stored = be32(b, off + 8 + len);
        if (crc32(b.data() + off + 4, 4 + static_cast<size_t>(len)) != stored) {
            throw InputError(err(name, "corrupt PNG: CRC mismatch in chunk '" + type + "'"));
        }
        const std::string chunk = b.substr(off, 12 + static_cast<size_t>(len));
        off += 12 + static_cast<size_t>(len);
        if (type == "IEND") {
            break;
        }
        if (type == "IDAT") {
            if (idatDone) {
                throw InputError(err(name, "corrupt PNG: image data chunks are not consecutive"));
            }
            if (colour == 3 && paletteEntries < 0) {
                throw InputError(err(name, "corrupt PNG: palette image without PLTE before the image data"));
            }
            sawIdat = true;
            idat.append(chunk, 8, len);
            continue;
        }
        idatDone = sawIdat;
        if (type == "IHDR") {
            throw InputError(err(name, "corrupt PNG: second IHDR chunk"));
        }
        if (type == "PLTE") {
            if (paletteEntries >= 0 || sawIdat || len % 3 != 0 || len == 0 || len > 768) {
                throw InputError(err(name, "corrupt PNG: bad or misplaced PLTE chunk"));
            }
            paletteEntries = static_cast<long>(len / 3);
            if (colour == 2 || colour == 3 || colour == 6) {
                info.clean += chunk; // a PLTE in truecolour images is only a suggestion; keep it legal
            }
            continue;
        }
        if (type == "tRNS") {
            const bool ok = !sawIdat && ((colour == 0 && len == 2) || (colour == 2 && len == 6) ||
                                         (colour == 3 && paletteEntries >= 0 && len <= paletteEntries));
            if (ok) {
                info.clean += chunk;
            }
            continue;
        }
        if (std::isupper(static_cast<unsigned char>(type[0])) != 0) {
            throw InputError(err(name, "unsupported PNG: unknown critical chunk '" + type + "'"));
        }
        // Ancillary chunks (text, gamma, colour profiles, ...) carry nothing a map needs.
    }
    if (!sawIdat) {
        throw InputError(err(name, "corrupt PNG: no image data (IDAT)"));
    }

    // Size of the filtered image data, per interlace pass.
    const long long channels = colour == 0 || colour == 3 ? 1 : (colour == 4 ? 2 : (colour == 2 ? 3 : 4));
    const long long bitsPerPixel = channels * depth;
    struct Pass {
        long long w;
        long long h;
    };
    std::vector<Pass> passes;
    if (interlace == 0) {
        passes.push_back({h.width, h.height});
    } else {
        static constexpr std::array<int, 7> kX0 = {0, 4, 0, 2, 0, 1, 0};
        static constexpr std::array<int, 7> kY0 = {0, 0, 4, 0, 2, 0, 1};
        static constexpr std::array<int, 7> kDx = {8, 8, 4, 4, 2, 2, 1};
        static constexpr std::array<int, 7> kDy = {8, 8, 8, 4, 4, 2, 2};
        for (size_t i = 0; i < 7; ++i) {
            const long long pw = h.width > kX0[i] ? (h.width - kX0[i] + kDx[i] - 1) / kDx[i] : 0;
            const long long ph = h.height > kY0[i] ? (h.height - kY0[i] + kDy[i] - 1) / kDy[i] : 0;
            if (pw > 0 && ph > 0) {
                passes.push_back({pw, ph});
            }
        }
    }
    long long expected = 0;
    for (const Pass &ps : passes) {
        expected += ps.h * (1 + (ps.w * bitsPerPixel + 7) / 8);
    }
    Inflater inflater(idat, static_cast<size_t>(expected));
    if (const std::string e = inflater.run(); !e.empty()) {
        throw InputError(err(name, "corrupt PNG: " + e));
    }
    // One IDAT holding exactly the zlib stream: bytes after its end would only make libpng print a warning.
    const std::string stream = idat.substr(0, inflater.consumed());
    info.clean += be32Text(static_cast<uint32_t>(stream.size())) + "IDAT" + stream;
    info.clean += be32Text(crc32(("IDAT" + stream).data(), 4 + stream.size()));
    info.clean += b.substr(off - 12, 12); // IEND
    const std::vector<uint8_t> &raw = inflater.out();
    if (static_cast<long long>(raw.size()) != expected) {
        throw InputError(err(name, "corrupt PNG: image data has " + std::to_string(raw.size()) + " of " +
                                       std::to_string(expected) + " bytes"));
    }
    size_t at = 0;
    for (const Pass &ps : passes) {
        const auto rowBytes = static_cast<size_t>(1 + (ps.w * bitsPerPixel + 7) / 8);
        for (long long r = 0; r < ps.h; ++r, at += rowBytes) {
            if (raw[at] > 4) {
                throw InputError(err(name, "corrupt PNG: invalid row filter " + std::to_string(raw[at])));
            }
        }
    }
    return info;
}

void checkSize(long long width, long long height, const std::string &name, const MapParams &p) {
    const double mp = static_cast<double>(width) * static_cast<double>(height) / 1e6;
    if (mp > p.maxMegapixels) {
        std::ostringstream os;
        os << "map of " << width << " x " << height << " = " << mp
           << " MP exceeds map.max_megapixels = " << p.maxMegapixels << " (raise it with --set map.max_megapixels=N)";
        throw TooLargeError(err(name, os.str()));
    }
    const double gib = mp * 1e6 * kPeakBytesPerCell / (1024.0 * 1024.0 * 1024.0);
    if (gib > p.maxMemoryGiB) {
        std::ostringstream os;
        os.precision(3);
        os << "map of " << width << " x " << height << " needs an estimated " << gib
           << " GiB, more than map.max_memory_gib = " << p.maxMemoryGiB
           << " (raise it with --set map.max_memory_gib=N)";
        throw TooLargeError(err(name, os.str()));
    }
}

/// Checks the header, size limits and (for PNG) the whole encoded stream of an image.
/// @return the bytes to hand to the decoder (for PNG without ancillary chunks).
std::string checkImage(const std::string &bytes, const std::string &name, const MapParams &p) {
    if (bytes.empty()) {
        throw InputError(err(name, "empty file"));
    }
    if (bytes.size() > static_cast<size_t>(std::numeric_limits<int>::max())) {
        throw TooLargeError(err(name, "image file larger than 2 GiB"));
    }
    switch (sniff(bytes)) {
    case Format::kPng:
        return checkPng(bytes, name, p).clean;
    case Format::kPnm: {
        const netpbm::PnmHeader ph = netpbm::parsePnm(bytes, name);
        checkSize(ph.width, ph.height, name, p);
        if (ph.kind >= '4') {
            const long long bps = ph.maxval > 255 ? 2 : 1;
            const long long rowBytes = ph.kind == '4' ? (ph.width + 7) / 8 : ph.width * (ph.kind == '6' ? 3 : 1) * bps;
            const long long need = rowBytes * ph.height;
            const long long have = static_cast<long long>(bytes.size()) - static_cast<long long>(ph.dataOffset);
            if (have < need) {
                throw InputError(err(name, "truncated PNM: " + std::to_string(std::max(0LL, have)) + " of " +
                                               std::to_string(need) + " pixel bytes"));
            }
        }
        return bytes;
    }
    case Format::kUnknown:
        break;
    }
    throw InputError(err(name, "not a PNG or PGM image (unrecognised file header)"));
}

cv::Mat decodeRaw(const std::string &bytes, const std::string &name, const MapParams &limits) {
    const std::string clean = checkImage(bytes, name, limits);
    cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
    if (sniff(bytes) == Format::kPnm) {
        return netpbm::decodePnm(bytes, name);
    }
    cv::Mat img;
    try {
        const cv::Mat buf(1, static_cast<int>(clean.size()), CV_8UC1,
                          const_cast<void *>(static_cast<const void *>(clean.data())));
        img = cv::imdecode(buf, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception &e) {
        throw InputError(err(name, std::string("cannot decode image: ") + e.what()));
    }
    if (img.empty()) {
        throw InputError(err(name, "cannot decode image (corrupt or unsupported pixel data)"));
    }
    if (img.depth() != CV_8U && img.depth() != CV_16U) {
        throw InputError(err(name, "unsupported pixel depth (expected 8 or 16 bit)"));
    }
    return img;
}

/// Splits an image into 8-bit grey (colour averaged as map_server does) and an 8-bit alpha (255 if none).
void flatten(const cv::Mat &in, cv::Mat &grey, cv::Mat &alpha, bool luminance) {
    cv::Mat img8;
    if (in.depth() == CV_16U) {
        in.convertTo(img8, CV_8U, 1.0 / 257.0);
    } else {
        img8 = in;
    }
    const int ch = img8.channels();
    std::vector<cv::Mat> planes;
    cv::split(img8, planes);
    alpha = (ch == 2 || ch == 4) ? planes.back() : cv::Mat(img8.size(), CV_8UC1, cv::Scalar(255));
    if (ch <= 2) {
        grey = planes[0];
    } else if (luminance) {
        cv::Mat bgr;
        cv::merge(std::vector<cv::Mat>(planes.begin(), planes.begin() + 3), bgr);
        cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
    } else {
        cv::Mat sum;
        planes[0].convertTo(sum, CV_32S);
        cv::add(sum, planes[1], sum, cv::noArray(), CV_32S);
        cv::add(sum, planes[2], sum, cv::noArray(), CV_32S);
        sum.convertTo(grey, CV_8U, 1.0 / 3.0);
    }
    if (!grey.isContinuous()) {
        grey = grey.clone();
    }
    if (!alpha.isContinuous()) {
        alpha = alpha.clone();
    }
}

OccupancyGrid classify(const cv::Mat &img, const std::string &name, const Thresholds &t) {
    cv::Mat grey;
    cv::Mat alpha;
    flatten(img, grey, alpha, false);
    OccupancyGrid g;
    g.meta.width = grey.cols;
    g.meta.height = grey.rows;
    const size_t n = static_cast<size_t>(grey.cols) * static_cast<size_t>(grey.rows);
    g.cells.resize(n);
    g.grey.resize(n);
    // Per grey value lookup table; the classification depends only on the value.
    std::array<Cell, 256> lut{};
    for (int v = 0; v < 256; ++v) {
        Cell c = Cell::kUnknown;
        if (t.mode == Mode::kRaw) {
            if (v <= 100) {
                const double occ = v / 100.0;
                c = occ > t.occupied ? Cell::kOccupied : (occ < t.free ? Cell::kFree : Cell::kUnknown);
            }
        } else {
            const double occ = t.negate ? v / 255.0 : (255 - v) / 255.0;
            c = occ > t.occupied ? Cell::kOccupied : (occ < t.free ? Cell::kFree : Cell::kUnknown);
        }
        lut[static_cast<size_t>(v)] = c;
    }
    const uint8_t *gp = grey.ptr<uint8_t>();
    const uint8_t *ap = alpha.ptr<uint8_t>();
    for (size_t i = 0; i < n; ++i) {
        if (ap[i] == 0) {
            g.cells[i] = Cell::kUnknown;
            g.grey[i] = kMapUnknownGrey;
        } else {
            g.cells[i] = lut[gp[i]];
            g.grey[i] = gp[i];
        }
    }
    g.meta.name = fs::path(name).stem().string();
    g.meta.sourcePath = name;
    return g;
}

// ---------------------------------------------------------------------------------------------- YAML

struct MapYaml {
    std::string image;
    double resolution = 0.0;
    Point2 origin;
    double yaw = 0.0;
    Thresholds t;
};

double number(const YAML::Node &n, const std::string &file, const std::string &key) {
    if (!n.IsScalar()) {
        throw InputError(err(file, "key '" + key + "': expected a number, got " + detail::yamlKind(n)));
    }
    const std::string &s = n.Scalar();
    const char *c = s.c_str();
    char *end = nullptr;
    double v = std::strtod(c, &end);
    if (s.empty() || *end != '\0') {
        // YAML spellings of special values.
        if (s == ".nan" || s == ".NaN" || s == ".NAN") {
            v = std::nan("");
        } else if (s == ".inf" || s == "+.inf" || s == ".Inf" || s == "-.inf" || s == "-.Inf") {
            v = s[0] == '-' ? -HUGE_VAL : HUGE_VAL;
        } else {
            throw InputError(err(file, "key '" + key + "': expected a number, got '" + s + "'"));
        }
    }
    if (!std::isfinite(v)) {
        throw InputError(err(file, "key '" + key + "': value '" + s + "' is not a finite number"));
    }
    return v;
}

MapYaml parseMapYaml(const std::string &text, const std::string &file) {
    YAML::Node root;
    try {
        root = YAML::Load(text);
    } catch (const YAML::Exception &e) {
        throw InputError(err(file, "invalid YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg));
    }
    if (!root.IsMap()) {
        throw InputError(err(file, "not a map YAML (expected keys image, resolution, origin, ...)"));
    }
    MapYaml y;
    const YAML::Node image = root["image"];
    if (!image) {
        throw InputError(err(file, "key 'image' missing"));
    }
    if (!image.IsScalar() || image.Scalar().empty()) {
        throw InputError(err(file, "key 'image': expected a file name, got " + detail::yamlKind(image)));
    }
    y.image = image.Scalar();
    const YAML::Node res = root["resolution"];
    if (!res) {
        throw InputError(err(file, "key 'resolution' missing"));
    }
    y.resolution = number(res, file, "resolution");
    if (y.resolution <= 0) {
        throw InputError(err(file, "key 'resolution': must be > 0, got " + res.Scalar()));
    }
    if (const YAML::Node o = root["origin"]) {
        if (!o.IsSequence()) {
            throw InputError(err(file, "key 'origin': expected [x, y, yaw], got " + detail::yamlKind(o)));
        }
        // nav2's map_server refuses anything but three elements; a missing yaw is not silently taken as 0.
        if (o.size() != 3) {
            throw InputError(
                err(file, "key 'origin' must have 3 elements [x, y, yaw], got " + std::to_string(o.size())));
        }
        y.origin.x = number(o[0], file, "origin[0]");
        y.origin.y = number(o[1], file, "origin[1]");
        y.yaw = number(o[2], file, "origin[2]");
    }
    if (const YAML::Node n = root["negate"]) {
        if (!n.IsScalar()) {
            throw InputError(err(file, "key 'negate': expected 0 or 1, got " + detail::yamlKind(n)));
        }
        const std::string &s = n.Scalar();
        if (s == "0" || s == "false" || s == "False") {
            y.t.negate = false;
        } else if (s == "1" || s == "true" || s == "True") {
            y.t.negate = true;
        } else {
            throw InputError(err(file, "key 'negate': expected 0 or 1, got '" + s + "'"));
        }
    }
    for (const char *key : {"occupied_thresh", "free_thresh"}) {
        const YAML::Node n = root[key];
        if (!n) {
            continue;
        }
        const double v = number(n, file, key);
        if (v < 0.0 || v > 1.0) {
            throw InputError(err(file, std::string("key '") + key + "': " + n.Scalar() + " is outside [0, 1]"));
        }
        (std::strcmp(key, "free_thresh") == 0 ? y.t.free : y.t.occupied) = v;
    }
    if (y.t.free > y.t.occupied) {
        std::ostringstream os;
        os << "key 'free_thresh' (" << y.t.free << ") exceeds 'occupied_thresh' (" << y.t.occupied << ")";
        throw InputError(err(file, os.str()));
    }
    if (const YAML::Node m = root["mode"]) {
        if (!m.IsScalar()) {
            throw InputError(err(file, "key 'mode': expected trinary, scale or raw, got " + detail::yamlKind(m)));
        }
        const std::string &s = m.Scalar();
        if (s == "trinary") {
            y.t.mode = Mode::kTrinary;
        } else if (s == "scale") {
            y.t.mode = Mode::kScale;
        } else if (s == "raw") {
            y.t.mode = Mode::kRaw;
        } else {
            throw InputError(err(file, "key 'mode': unknown mode '" + s + "' (expected trinary, scale or raw)"));
        }
    }
    return y;
}

OccupancyGrid gridFromYaml(const MapYaml &y, const std::string &imageBytes, const std::string &imageName,
                           const std::string &yamlPath, const MapParams &p) {
    OccupancyGrid g = classify(decodeRaw(imageBytes, imageName, p), imageName, y.t);
    g.meta.name = fs::path(yamlPath).stem().string();
    g.meta.sourcePath = yamlPath;
    g.meta.resolutionM = y.resolution;
    g.meta.originM = y.origin;
    g.meta.originYawRad = y.yaw;
    return g;
}

bool hasExt(const std::string &path, std::initializer_list<const char *> exts) {
    std::string e = fs::path(path).extension().string();
    for (char &c : e) {
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
    for (const char *x : exts) {
        if (e == x) {
            return true;
        }
    }
    return false;
}

Thresholds bareThresholds(const MapParams &p, bool negate, double occ, double fr) {
    Thresholds t;
    t.negate = negate;
    t.occupied = occ;
    t.free = fr;
    if (!(occ >= 0 && occ <= 1 && fr >= 0 && fr <= 1 && fr <= occ)) {
        t.occupied = p.occupiedThresh;
        t.free = p.freeThresh;
    }
    return t;
}

} // namespace

OccupancyGrid decodeMapImage(const std::string &bytes, const std::string &name, const MapParams &p, double resolutionM,
                             bool negate, double occupiedThresh, double freeThresh) {
    OccupancyGrid g = classify(decodeRaw(bytes, name, p), name, bareThresholds(p, negate, occupiedThresh, freeThresh));
    g.meta.resolutionM = resolutionM > 0 ? resolutionM : p.defaultResolutionM;
    return g;
}

OccupancyGrid loadMap(const std::string &path, const MapParams &p, double resolutionM) {
    const std::string bytes = readFile(path);
    if (bytes.empty()) {
        throw InputError(err(path, "empty file"));
    }
    const Format f = sniff(bytes);
    const bool yamlName = hasExt(path, {".yaml", ".yml"});
    if (f == Format::kUnknown && !hasExt(path, {".png", ".pgm", ".pnm", ".ppm", ".pbm"})) {
        if (bytes.find('\0') != std::string::npos && !yamlName) {
            throw InputError(err(path, "not a map YAML or a PNG/PGM image"));
        }
        const MapYaml y = parseMapYaml(bytes, path);
        fs::path img(y.image);
        if (img.is_relative()) {
            img = fs::path(path).parent_path() / img;
        }
        std::error_code ec;
        if (!fs::exists(img, ec)) {
            throw InputError(err(path, "image '" + y.image + "' not found (looked for " + img.string() + ")"));
        }
        if (fs::is_directory(img, ec)) {
            throw InputError(err(path, "image '" + y.image + "' is a directory"));
        }
        // The YAML's resolution wins over `resolutionM`, which is meant for bare images.
        return gridFromYaml(y, readFile(img.string()), img.string(), path, p);
    }
    OccupancyGrid g = decodeMapImage(bytes, path, p, resolutionM, false, p.occupiedThresh, p.freeThresh);
    return g;
}

OccupancyGrid defaultMap(const MapParams &p) {
    const std::string yaml(reinterpret_cast<const char *>(embedded::kDefaultMapYaml), embedded::kDefaultMapYamlSize);
    const std::string pgm(reinterpret_cast<const char *>(embedded::kDefaultMapPgm), embedded::kDefaultMapPgmSize);
    const std::string yamlPath = "<embedded>/office.yaml";
    const MapYaml y = parseMapYaml(yaml, yamlPath);
    OccupancyGrid g = gridFromYaml(y, pgm, "<embedded>/" + y.image, yamlPath, p);
    g.meta.name = "office";
    return g;
}

std::vector<uint8_t> loadGreyImage(const std::string &path, int &width, int &height) {
    const std::string bytes = readFile(path);
    const cv::Mat img = decodeRaw(bytes, path, MapParams{});
    cv::Mat grey;
    cv::Mat alpha;
    flatten(img, grey, alpha, true);
    width = grey.cols;
    height = grey.rows;
    std::vector<uint8_t> out(grey.ptr<uint8_t>(), grey.ptr<uint8_t>() + grey.total());
    // Fully transparent pixels carry no room.
    const uint8_t *ap = alpha.ptr<uint8_t>();
    for (size_t i = 0; i < out.size(); ++i) {
        if (ap[i] == 0) {
            out[i] = 0;
        }
    }
    return out;
}

std::vector<uint16_t> loadLabelImage(const std::string &path, int &width, int &height) {
    const std::string bytes = readFile(path);
    const cv::Mat img = decodeRaw(bytes, path, MapParams{});
    if (img.channels() != 1) {
        throw InputError(
            err(path, "label image must have one channel, this one has " + std::to_string(img.channels())));
    }
    cv::Mat img16;
    if (img.depth() == CV_8U) {
        img.convertTo(img16, CV_16U);
    } else {
        img16 = img.isContinuous() ? img : img.clone();
    }
    width = img16.cols;
    height = img16.rows;
    return {img16.ptr<uint16_t>(), img16.ptr<uint16_t>() + img16.total()};
}

std::string encodeLabelPng(const std::vector<uint16_t> &labels, int width, int height) {
    if (width <= 0 || height <= 0 || labels.size() != static_cast<size_t>(width) * static_cast<size_t>(height)) {
        throw InternalError("map_io: encodeLabelPng: " + std::to_string(labels.size()) + " labels for a " +
                            std::to_string(width) + " x " + std::to_string(height) + " image");
    }
    const cv::Mat m(height, width, CV_16UC1, const_cast<uint16_t *>(labels.data()));
    std::vector<uchar> buf;
    if (!cv::imencode(".png", m, buf)) {
        throw InternalError("map_io: encodeLabelPng: PNG encoding failed");
    }
    return {buf.begin(), buf.end()};
}

} // namespace ag
