// The figures' PNG writer: PNG chunks around a deflate stream of runs (png_writer.hpp).
#include "png_writer.hpp"

#include "ag/errors.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>
#include <queue>
#include <utility>
#include <zlib.h>

namespace ag::render::detail {

namespace {

// Deflate (RFC 1951) in the one form this writer uses: literals and matches at distance 1 (runs of the byte before).
constexpr int kLitLenSymbols = 286; // 0-255 literals, 256 end of block, 257-285 lengths
constexpr int kDistanceSymbols = 30;
constexpr int kMaxCodeBits = 15;
constexpr int kMaxCodeLengthBits = 7;
constexpr size_t kBlockTokens = size_t{1} << 15; // tokens a block: its own Huffman codes for its part of the image
constexpr int kMinRun = 3;
constexpr int kMaxRun = 258;

/// A match length's symbol (257-285) and extra bits, as RFC 1951 3.2.5 gives them.
struct LengthCode {
    uint16_t symbol = 0;
    uint8_t extraBits = 0;
    uint16_t extra = 0;
};

const std::array<LengthCode, kMaxRun + 1> &lengthCodes() {
    static const std::array<LengthCode, kMaxRun + 1> table = [] {
        static constexpr std::array<int, 29> kBase = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                                                      31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
        static constexpr std::array<int, 29> kExtra = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                                       2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
        std::array<LengthCode, kMaxRun + 1> t{};
        for (int len = kMinRun; len <= kMaxRun; ++len) {
            int c = 28;
            while (kBase[static_cast<size_t>(c)] > len) {
                --c;
            }
            const auto k = static_cast<size_t>(c);
            t[static_cast<size_t>(len)] = {static_cast<uint16_t>(257 + c), static_cast<uint8_t>(kExtra[k]),
                                           static_cast<uint16_t>(len - kBase[k])};
        }
        return t;
    }();
    return table;
}

uint32_t reverseBits(uint32_t code, int bits) {
    uint32_t r = 0;
    for (int i = 0; i < bits; ++i) {
        r = (r << 1) | (code & 1U);
        code >>= 1;
    }
    return r;
}

/// Huffman code lengths of at most `limit` bits for the symbols with a count (others 0). Where the plain Huffman
/// tree is deeper, the counts are halved (each kept at least 1) until it fits. Ties go by symbol, so the same
/// counts always give the same lengths.
std::vector<uint8_t> codeLengths(const std::vector<uint64_t> &counts, int limit) {
    const size_t n = counts.size();
    std::vector<uint8_t> lengths(n, 0);
    std::vector<uint64_t> freq = counts;
    std::vector<int> used;
    for (size_t s = 0; s < n; ++s) {
        if (freq[s] > 0) {
            used.push_back(static_cast<int>(s));
        }
    }
    if (used.size() == 1) {
        lengths[static_cast<size_t>(used[0])] = 1;
    }
    if (used.size() < 2) {
        return lengths;
    }
    for (;;) {
        // Nodes: the used symbols (0..m-1), then the inner nodes; parent[] gives each node's depth.
        const size_t m = used.size();
        std::vector<int> parent(2 * m - 1, -1);
        using Item = std::pair<uint64_t, int>;
        std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
        for (size_t k = 0; k < m; ++k) {
            heap.emplace(freq[static_cast<size_t>(used[k])], static_cast<int>(k));
        }
        int next = static_cast<int>(m);
        while (heap.size() > 1) {
            const Item a = heap.top();
            heap.pop();
            const Item b = heap.top();
            heap.pop();
            parent[static_cast<size_t>(a.second)] = next;
            parent[static_cast<size_t>(b.second)] = next;
            heap.emplace(a.first + b.first, next);
            ++next;
        }
        // Inner nodes come after their children, so depths fill from the root (the last node) down.
        std::vector<int> depth(2 * m - 1, 0);
        for (int v = next - 2; v >= 0; --v) {
            depth[static_cast<size_t>(v)] = depth[static_cast<size_t>(parent[static_cast<size_t>(v)])] + 1;
        }
        int deepest = 0;
        for (size_t k = 0; k < m; ++k) {
            deepest = std::max(deepest, depth[k]);
        }
        if (deepest <= limit) {
            for (size_t k = 0; k < m; ++k) {
                lengths[static_cast<size_t>(used[k])] = static_cast<uint8_t>(depth[k]);
            }
            return lengths;
        }
        for (const int s : used) {
            freq[static_cast<size_t>(s)] = (freq[static_cast<size_t>(s)] + 1) / 2;
        }
    }
}

/// Canonical codes for `lengths` (RFC 1951 3.2.2), bit-reversed for a stream written low bit first.
std::vector<uint32_t> canonicalCodes(const std::vector<uint8_t> &lengths) {
    std::array<uint32_t, kMaxCodeBits + 2> count{};
    for (const uint8_t l : lengths) {
        ++count[l];
    }
    count[0] = 0;
    std::array<uint32_t, kMaxCodeBits + 2> nextCode{};
    uint32_t code = 0;
    for (size_t bits = 1; bits <= kMaxCodeBits; ++bits) {
        code = (code + count[bits - 1]) << 1;
        nextCode[bits] = code;
    }
    std::vector<uint32_t> codes(lengths.size(), 0);
    for (size_t s = 0; s < lengths.size(); ++s) {
        if (lengths[s] > 0) {
            codes[s] = reverseBits(nextCode[lengths[s]]++, lengths[s]);
        }
    }
    return codes;
}

/// Bits written low bit first into a string, 32 at a time.
class BitWriter {
  public:
    explicit BitWriter(std::string &out) : out_(out) {}
    void put(uint32_t value, int bits) {
        acc_ |= static_cast<uint64_t>(value) << used_;
        used_ += bits;
        if (used_ >= 32) {
            const auto word = static_cast<uint32_t>(acc_);
            const std::array<char, 4> b = {static_cast<char>(word & 0xffU), static_cast<char>((word >> 8) & 0xffU),
                                           static_cast<char>((word >> 16) & 0xffU),
                                           static_cast<char>((word >> 24) & 0xffU)};
            out_.append(b.data(), b.size());
            acc_ >>= 32;
            used_ -= 32;
        }
    }
    /// Pads to a whole byte.
    void flush() {
        while (used_ > 0) {
            out_.push_back(static_cast<char>(acc_ & 0xffU));
            acc_ >>= 8;
            used_ -= 8;
        }
        used_ = 0;
        acc_ = 0;
    }

  private:
    std::string &out_;
    uint64_t acc_ = 0;
    int used_ = 0;
};

/// A distance's code (0-29) and extra bits (RFC 1951 3.2.5): distance 1 + x with x of b bits and b >= 2 has the code
/// 2 (b - 1) + the bit below x's highest, and b - 2 extra bits.
struct DistanceCode {
    uint32_t code;
    int extraBits;
    uint32_t extra;
};

DistanceCode distanceCode(uint32_t distance) {
    const uint32_t x = distance - 1;
    if (x < 4) {
        return {x, 0, 0};
    }
    const int b = std::bit_width(x) - 1; // x's highest bit
    return {static_cast<uint32_t>(2 * b) + ((x >> static_cast<unsigned>(b - 1)) & 1U), b - 1,
            x & ((1U << static_cast<unsigned>(b - 1)) - 1U)};
}

/// A zlib stream fed in pieces. Each piece is split into literals, runs of the byte before (distance 1, found eight
/// bytes a step) and, where there is no run, a match found through a table of the last position of each 4-byte
/// hash (one candidate, as LZ4 does); every kBlockTokens of them are written as one block with its own codes.
class RunDeflater {
  public:
    explicit RunDeflater(std::string &out) : bits_(out), head_(kHashSize, -1) {
        bits_.put(0x78, 8); // deflate, 32 KiB window
        bits_.put(0x01, 8); // no dictionary, fastest (the header check makes 0x7801 a multiple of 31)
        tokens_.reserve(kBlockTokens + kMaxRun);
    }

    void feed(const uint8_t *data, size_t n) {
        adler_ = adler32_z(adler_, data, n);
        // The window: at least the last kWindow bytes fed before, then this piece (moved down now and then, not
        // for every piece).
        if (window_.size() > 4 * kWindow) {
            const size_t drop = window_.size() - kWindow;
            window_.erase(window_.begin(), window_.begin() + static_cast<std::ptrdiff_t>(drop));
            windowStart_ += static_cast<int64_t>(drop);
        }
        const size_t from = window_.size();
        window_.insert(window_.end(), data, data + n);
        const uint8_t *d = window_.data();
        const size_t end = window_.size();
        size_t i = from;
        while (i < end) {
            if (i > 0) {
                const uint8_t prev = d[i - 1];
                const size_t run = runLength(d, i, std::min(end, i + kMaxRun), prev);
                if (run >= kMinRun) {
                    push(kMatch | (1U << kDistanceShift) | static_cast<uint32_t>(run));
                    i += run;
                    continue;
                }
            }
            if (i + 4 <= end) {
                uint32_t w = 0;
                std::memcpy(&w, d + i, 4);
                const uint32_t h = (w * 2654435761U) >> (32U - kHashBits);
                const int64_t here = windowStart_ + static_cast<int64_t>(i);
                const int64_t cand = head_[h];
                head_[h] = here;
                if (cand >= windowStart_ && here - cand <= static_cast<int64_t>(kWindow)) {
                    const size_t c = static_cast<size_t>(cand - windowStart_);
                    const size_t limit = std::min(end - i, static_cast<size_t>(kMaxRun));
                    size_t len = 0;
                    while (len < limit && d[c + len] == d[i + len]) {
                        ++len;
                    }
                    if (len >= 4) {
                        push(kMatch | (static_cast<uint32_t>(here - cand) << kDistanceShift) |
                             static_cast<uint32_t>(len));
                        i += len;
                        continue;
                    }
                }
            }
            push(d[i]);
            ++i;
        }
    }

    /// The last block, the Adler-32 check; the stream is complete after it.
    void finish() {
        writeBlock(true);
        bits_.flush();
        for (int shift = 24; shift >= 0; shift -= 8) {
            bits_.put(static_cast<uint32_t>(adler_ >> static_cast<unsigned>(shift)) & 0xffU, 8);
        }
    }

  private:
    static constexpr uint32_t kMatch = 1U << 31; // a token: a literal (< 256) or kMatch | distance << 9 | length
    static constexpr unsigned kDistanceShift = 9;
    static constexpr uint32_t kLengthMask = (1U << kDistanceShift) - 1;
    static constexpr size_t kWindow = 32768;
    static constexpr unsigned kHashBits = 14;
    static constexpr size_t kHashSize = size_t{1} << kHashBits;

    /// How many bytes from i (before `limit`) equal `b`, eight at a time.
    static size_t runLength(const uint8_t *d, size_t i, size_t limit, uint8_t b) {
        size_t j = i;
        const uint64_t pattern = 0x0101010101010101ULL * b;
        while (j + 8 <= limit) {
            uint64_t w = 0;
            std::memcpy(&w, d + j, 8);
            const uint64_t diff = w ^ pattern;
            if (diff != 0) {
                // The first differing byte: the lowest set bit on a little-endian machine, the highest on a
                // big-endian one.
                if constexpr (std::endian::native == std::endian::little) {
                    return j - i + (static_cast<size_t>(std::countr_zero(diff)) >> 3U);
                } else {
                    return j - i + (static_cast<size_t>(std::countl_zero(diff)) >> 3U);
                }
            }
            j += 8;
        }
        while (j < limit && d[j] == b) {
            ++j;
        }
        return j - i;
    }

    void push(uint32_t token) {
        tokens_.push_back(token);
        if (tokens_.size() >= kBlockTokens) {
            writeBlock(false);
        }
    }

    /// The code lengths of both codes, run-length coded with symbols 16 (repeat the last 3-6 times), 17 and 18
    /// (3-10 and 11-138 zeros), then their own code, and all of it written as a dynamic block's header.
    void writeHeader(bool last, const std::vector<uint8_t> &litLen, int hlit, const std::vector<uint8_t> &dist,
                     int hdist) {
        std::vector<uint8_t> all(litLen.begin(), litLen.begin() + hlit);
        all.insert(all.end(), dist.begin(), dist.begin() + hdist);
        struct ClSymbol {
            uint8_t symbol;
            uint8_t extraBits;
            uint8_t extra;
        };
        std::vector<ClSymbol> cl;
        for (size_t i = 0; i < all.size();) {
            const uint8_t v = all[i];
            size_t run = 1;
            while (i + run < all.size() && all[i + run] == v) {
                ++run;
            }
            size_t left = run;
            if (v == 0) {
                while (left >= 11) {
                    const size_t k = std::min<size_t>(left, 138);
                    cl.push_back({18, 7, static_cast<uint8_t>(k - 11)});
                    left -= k;
                }
                if (left >= 3) {
                    cl.push_back({17, 3, static_cast<uint8_t>(left - 3)});
                    left = 0;
                }
            } else {
                cl.push_back({v, 0, 0});
                --left;
                while (left >= 3) {
                    const size_t k = std::min<size_t>(left, 6);
                    cl.push_back({16, 2, static_cast<uint8_t>(k - 3)});
                    left -= k;
                }
            }
            for (; left > 0; --left) {
                cl.push_back({v, 0, 0});
            }
            i += run;
        }
        std::vector<uint64_t> clCounts(19, 0);
        for (const ClSymbol &s : cl) {
            ++clCounts[s.symbol];
        }
        if (std::count_if(clCounts.begin(), clCounts.end(), [](uint64_t c) { return c > 0; }) < 2) {
            // A code of one symbol would be incomplete, which inflate refuses for the code lengths' code.
            ++clCounts[clCounts[0] == 0 ? 0 : 1];
        }
        const std::vector<uint8_t> clLengths = codeLengths(clCounts, kMaxCodeLengthBits);
        const std::vector<uint32_t> clCodes = canonicalCodes(clLengths);
        static constexpr std::array<uint8_t, 19> kOrder = {16, 17, 18, 0, 8,  7, 9,  6, 10, 5,
                                                           11, 4,  12, 3, 13, 2, 14, 1, 15};
        int hclen = 19;
        while (hclen > 4 && clLengths[kOrder[static_cast<size_t>(hclen - 1)]] == 0) {
            --hclen;
        }
        bits_.put(last ? 1U : 0U, 1);
        bits_.put(2, 2); // dynamic Huffman codes
        bits_.put(static_cast<uint32_t>(hlit - 257), 5);
        bits_.put(static_cast<uint32_t>(hdist - 1), 5);
        bits_.put(static_cast<uint32_t>(hclen - 4), 4);
        for (int k = 0; k < hclen; ++k) {
            bits_.put(clLengths[kOrder[static_cast<size_t>(k)]], 3);
        }
        for (const ClSymbol &s : cl) {
            bits_.put(clCodes[s.symbol], clLengths[s.symbol]);
            if (s.extraBits > 0) {
                bits_.put(s.extra, s.extraBits);
            }
        }
    }

    void writeBlock(bool last) {
        if (tokens_.empty()) {
            // Nothing left: an empty block of the fixed codes (end of block is seven zero bits).
            bits_.put(last ? 1U : 0U, 1);
            bits_.put(1, 2);
            bits_.put(0, 7);
            return;
        }
        const auto &lc = lengthCodes();
        std::vector<uint64_t> counts(kLitLenSymbols, 0);
        std::vector<uint64_t> distCounts(kDistanceSymbols, 0);
        for (const uint32_t t : tokens_) {
            if ((t & kMatch) == 0) {
                ++counts[t];
            } else {
                ++counts[lc[t & kLengthMask].symbol];
                ++distCounts[distanceCode((t & ~kMatch) >> kDistanceShift).code];
            }
        }
        counts[256] = 1;
        if (std::all_of(distCounts.begin(), distCounts.end(), [](uint64_t c) { return c == 0; })) {
            distCounts[0] = 1; // all literals: one unused distance code (one of one bit is allowed alone)
        }
        const std::vector<uint8_t> lengths = codeLengths(counts, kMaxCodeBits);
        const std::vector<uint32_t> codes = canonicalCodes(lengths);
        const std::vector<uint8_t> distLengths = codeLengths(distCounts, kMaxCodeBits);
        const std::vector<uint32_t> distCodes = canonicalCodes(distLengths);
        int hlit = kLitLenSymbols;
        while (hlit > 257 && lengths[static_cast<size_t>(hlit - 1)] == 0) {
            --hlit;
        }
        int hdist = kDistanceSymbols;
        while (hdist > 1 && distLengths[static_cast<size_t>(hdist - 1)] == 0) {
            --hdist;
        }
        writeHeader(last, lengths, hlit, distLengths, hdist);

        // A literal as its code; a match as its length's code and extra bits, then its distance's.
        struct Emit {
            uint32_t value;
            int bits;
        };
        std::array<Emit, kMaxRun + 1> lengthEmit{};
        for (size_t len = kMinRun; len <= kMaxRun; ++len) {
            const LengthCode &c = lc[len];
            const int codeBits = lengths[c.symbol];
            lengthEmit[len] = {codes[c.symbol] | (static_cast<uint32_t>(c.extra) << codeBits), codeBits + c.extraBits};
        }
        const Emit runDistance = {distCodes[0], distLengths[0]}; // distance 1, no extra bits
        for (const uint32_t t : tokens_) {
            if ((t & kMatch) == 0) {
                bits_.put(codes[t], lengths[t]);
                continue;
            }
            const Emit &le = lengthEmit[t & kLengthMask];
            bits_.put(le.value, le.bits);
            const uint32_t distance = (t & ~kMatch) >> kDistanceShift;
            if (distance == 1) {
                bits_.put(runDistance.value, runDistance.bits);
            } else {
                const DistanceCode dc = distanceCode(distance);
                bits_.put(distCodes[dc.code] | (dc.extra << distLengths[dc.code]), distLengths[dc.code] + dc.extraBits);
            }
        }
        bits_.put(codes[256], lengths[256]);
        tokens_.clear();
    }

    BitWriter bits_;
    std::vector<uint32_t> tokens_;
    std::vector<uint8_t> window_;
    int64_t windowStart_ = 0;   ///< the stream position of window_[0]
    std::vector<int64_t> head_; ///< per hash, the stream position it was last seen at (-1: never)
    uLong adler_ = adler32_z(0, nullptr, 0);
};

void appendBigEndian(std::string &out, uint32_t v) {
    const std::array<char, 4> b = {static_cast<char>((v >> 24) & 0xffU), static_cast<char>((v >> 16) & 0xffU),
                                   static_cast<char>((v >> 8) & 0xffU), static_cast<char>(v & 0xffU)};
    out.append(b.data(), b.size());
}

/// A chunk: length, type, data, CRC of type and data.
void appendChunk(std::string &out, const char *type, const char *data, size_t size) {
    appendBigEndian(out, static_cast<uint32_t>(size));
    const size_t at = out.size();
    out.append(type, 4);
    out.append(data, size);
    const uLong crc = crc32_z(0, reinterpret_cast<const Bytef *>(out.data() + at), size + 4);
    appendBigEndian(out, static_cast<uint32_t>(crc));
}

} // namespace

std::string zlibRuns(const uint8_t *data, size_t size) {
    std::string out;
    RunDeflater z(out);
    z.feed(data, size);
    z.finish();
    return out;
}

std::string writePngRows(int width, int height, int channels, const std::function<void(int, uint8_t *)> &row,
                         const std::vector<uint8_t> *paletteRgba) {
    const bool indexed = paletteRgba != nullptr;
    if (width <= 0 || height <= 0 || channels < 1 || channels > 4 || (indexed && channels != 1) ||
        (indexed && (paletteRgba->empty() || paletteRgba->size() % 4 != 0 || paletteRgba->size() > 4 * 256))) {
        throw InternalError("render: writePngRows: malformed " + std::to_string(width) + " x " +
                            std::to_string(height) + " image of " + std::to_string(channels) + " channels");
    }
    std::string png("\x89PNG\r\n\x1a\n", 8);
    std::string ihdr;
    appendBigEndian(ihdr, static_cast<uint32_t>(width));
    appendBigEndian(ihdr, static_cast<uint32_t>(height));
    static constexpr std::array<char, 5> kColour = {0, 0, 4, 2, 6}; // grey, grey+alpha, RGB, RGBA by channels
    ihdr += {8, indexed ? '\3' : kColour[static_cast<size_t>(channels)], 0, 0, 0};
    appendChunk(png, "IHDR", ihdr.data(), ihdr.size());
    if (indexed) {
        std::string plte;
        std::string trns;
        bool translucent = false;
        for (size_t k = 0; k < paletteRgba->size(); k += 4) {
            plte.append(reinterpret_cast<const char *>(paletteRgba->data() + k), 3);
            trns.push_back(static_cast<char>((*paletteRgba)[k + 3]));
            translucent = translucent || (*paletteRgba)[k + 3] != 255;
        }
        appendChunk(png, "PLTE", plte.data(), plte.size());
        if (translucent) {
            appendChunk(png, "tRNS", trns.data(), trns.size());
        }
    }
    // Every row "up" filtered (its difference from the row above): a flat figure's rows become runs of zeros.
    const size_t rowBytes = static_cast<size_t>(width) * static_cast<size_t>(channels);
    std::vector<uint8_t> cur(rowBytes);
    std::vector<uint8_t> prev(rowBytes, 0);
    std::vector<uint8_t> line(rowBytes + 1);
    line[0] = 2;
    std::string stream;
    RunDeflater z(stream);
    for (int y = 0; y < height; ++y) {
        row(y, cur.data());
        if (indexed && std::any_of(cur.begin(), cur.end(), [&](uint8_t v) { return 4U * v >= paletteRgba->size(); })) {
            throw InternalError("render: writePngRows: row " + std::to_string(y) + " has an index past the " +
                                std::to_string(paletteRgba->size() / 4) + " palette entries");
        }
        for (size_t i = 0; i < rowBytes; ++i) {
            line[i + 1] = static_cast<uint8_t>(cur[i] - prev[i]);
        }
        z.feed(line.data(), line.size());
        std::swap(cur, prev);
    }
    z.finish();
    // IDAT chunks of at most 1 GiB (a chunk's length is below 2^31).
    constexpr size_t kIdatMax = size_t{1} << 30;
    for (size_t at = 0; at < stream.size(); at += kIdatMax) {
        appendChunk(png, "IDAT", stream.data() + at, std::min(kIdatMax, stream.size() - at));
    }
    appendChunk(png, "IEND", "", 0);
    return png;
}

} // namespace ag::render::detail
