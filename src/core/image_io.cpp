// PNG on libspng (issue 16): one decoder and one encoder for the whole tool.
#include "ag/image_io.hpp"

#include "ag/errors.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <spng.h>
#include <utility>
#include <zlib.h>

namespace ag {

namespace {

struct CtxDeleter {
    void operator()(spng_ctx *c) const { spng_ctx_free(c); }
};
using Ctx = std::unique_ptr<spng_ctx, CtxDeleter>;

uint32_t be32(const std::string &b, size_t off) {
    return (static_cast<uint32_t>(static_cast<unsigned char>(b[off])) << 24) |
           (static_cast<uint32_t>(static_cast<unsigned char>(b[off + 1])) << 16) |
           (static_cast<uint32_t>(static_cast<unsigned char>(b[off + 2])) << 8) |
           static_cast<uint32_t>(static_cast<unsigned char>(b[off + 3]));
}

/// The chunks of a PNG in order (type and offset of its length field), read from the length fields only, to
/// name a chunk in a message; `complete` when the walk ends with an IEND inside the file.
struct Chunks {
    std::vector<std::pair<std::string, size_t>> list;
    bool complete = false;
};

Chunks chunksOf(const std::string &b) {
    Chunks out;
    for (size_t at = 8; at + 12 <= b.size();) {
        const uint32_t len = be32(b, at);
        if (len > b.size() - at - 12) {
            break;
        }
        out.list.emplace_back(b.substr(at + 4, 4), at);
        if (b.compare(at + 4, 4, "IEND") == 0) {
            out.complete = true;
            break;
        }
        at += 12 + len;
    }
    return out;
}

/// The first chunk whose CRC does not match, or "".
std::string badCrcChunk(const std::string &b, const Chunks &c) {
    for (const auto &[type, at] : c.list) {
        const uint32_t len = be32(b, at);
        const auto *data = reinterpret_cast<const Bytef *>(b.data() + at + 4);
        if (static_cast<uint32_t>(crc32(0L, data, len + 4)) != be32(b, at + 8 + len)) {
            return type;
        }
    }
    return {};
}

std::string message(int rc, const std::string &b) {
    const Chunks c = chunksOf(b);
    // libspng checks some CRCs only after inflating: a chunk with a wrong CRC is the first thing to name.
    if (const std::string t = badCrcChunk(b, c); !t.empty() && rc != SPNG_ESIGNATURE) {
        return "corrupt PNG: " + t + " chunk CRC mismatch";
    }
    switch (rc) {
    case SPNG_ESIGNATURE:
        return "not a PNG (bad signature)";
    case SPNG_IO_EOF:
    case SPNG_IO_ERROR:
        return "truncated PNG (the file ends before IEND)";
    case SPNG_EWIDTH:
    case SPNG_EHEIGHT:
        return "corrupt PNG: invalid size " + std::to_string(be32(b, 16)) + " x " + std::to_string(be32(b, 20));
    case SPNG_ECHUNK_CRC:
        return "corrupt PNG: chunk CRC mismatch";
    case SPNG_ECHUNK_UNKNOWN_CRITICAL:
        for (const auto &[t, at] : c.list) {
            if (t[0] >= 'A' && t[0] <= 'Z' && t != "IHDR" && t != "PLTE" && t != "IDAT" && t != "IEND") {
                return "corrupt PNG: unknown critical chunk '" + t + "'";
            }
        }
        return "corrupt PNG: unknown critical chunk";
    default:
        break;
    }
    if (!c.complete) {
        return "truncated PNG (the file ends before IEND)";
    }
    return std::string("corrupt PNG: ") + spng_strerror(rc);
}

} // namespace

Image decodePng(const std::string &bytes, const std::string &name,
                const std::function<void(long long, long long)> &checkSize) {
    auto fail = [&](const std::string &what) { return InputError(name + ": " + what); };
    if (bytes.size() < 8 || std::memcmp(bytes.data(), "\x89PNG\r\n\x1a\n", 8) != 0) {
        throw fail("not a PNG (bad signature)");
    }
    if (bytes.size() < 8 + 25) {
        throw fail("truncated PNG (" + std::to_string(bytes.size()) + " bytes, no complete header)");
    }
    const Ctx ctx(spng_ctx_new(0));
    if (!ctx) {
        throw InternalError("image_io: cannot create a PNG decoder");
    }
    spng_set_crc_action(ctx.get(), SPNG_CRC_ERROR, SPNG_CRC_DISCARD);
    spng_set_image_limits(ctx.get(), 0x7FFFFFFFU, 0x7FFFFFFFU);
    spng_set_png_buffer(ctx.get(), bytes.data(), bytes.size());
    spng_ihdr ihdr{};
    if (const int rc = spng_get_ihdr(ctx.get(), &ihdr); rc != 0) {
        throw fail(message(rc, bytes));
    }
    if (checkSize) {
        checkSize(ihdr.width, ihdr.height);
    }
    // Structure first, so a truncated file or a missing palette gets its own message (libspng stops at IDAT).
    const Chunks chunks = chunksOf(bytes);
    if (!chunks.complete) {
        throw fail("truncated PNG (the file ends before IEND)");
    }
    if (ihdr.color_type == SPNG_COLOR_TYPE_INDEXED &&
        std::none_of(chunks.list.begin(), chunks.list.end(), [](const auto &t) { return t.first == "PLTE"; })) {
        throw fail("corrupt PNG: palette image without a PLTE chunk");
    }
    spng_trns trns{};
    const int trnsRc = spng_get_trns(ctx.get(), &trns);
    if (trnsRc != 0 && trnsRc != SPNG_ECHUNKAVAIL) {
        throw fail(message(trnsRc, bytes));
    }
    const bool hasTrns = trnsRc == 0;
    const bool deep = ihdr.bit_depth == 16;
    Image img;
    img.width = static_cast<int>(ihdr.width);
    img.height = static_cast<int>(ihdr.height);
    img.bitDepth = deep ? 16 : 8;
    int fmt = SPNG_FMT_RGBA8;
    int keep = 4; // channels kept from the decoded format (the first ones, plus alpha when `alphaLast`)
    bool greyFromRgba = false;
    switch (ihdr.color_type) {
    case SPNG_COLOR_TYPE_GRAYSCALE:
        if (!hasTrns && ihdr.bit_depth >= 8) {
            fmt = SPNG_FMT_PNG;
            keep = 1;
        } else {
            fmt = deep ? SPNG_FMT_RGBA16 : SPNG_FMT_RGBA8;
            keep = hasTrns ? 2 : 1;
            greyFromRgba = true;
        }
        break;
    case SPNG_COLOR_TYPE_GRAYSCALE_ALPHA:
        fmt = deep ? SPNG_FMT_RGBA16 : SPNG_FMT_RGBA8;
        keep = 2;
        greyFromRgba = true;
        break;
    case SPNG_COLOR_TYPE_TRUECOLOR:
    case SPNG_COLOR_TYPE_INDEXED:
        if (hasTrns) {
            fmt = deep ? SPNG_FMT_RGBA16 : SPNG_FMT_RGBA8;
            keep = 4;
        } else {
            fmt = deep ? SPNG_FMT_PNG : SPNG_FMT_RGB8;
            keep = 3;
        }
        break;
    default:
        fmt = deep ? SPNG_FMT_RGBA16 : SPNG_FMT_RGBA8;
        keep = 4;
        break;
    }
    size_t len = 0;
    if (const int rc = spng_decoded_image_size(ctx.get(), fmt, &len); rc != 0) {
        throw fail(message(rc, bytes));
    }
    std::vector<uint8_t> out(len);
    if (const int rc = spng_decode_image(ctx.get(), out.data(), len, fmt, hasTrns ? SPNG_DECODE_TRNS : 0); rc != 0) {
        throw fail(message(rc, bytes));
    }
    img.channels = keep;
    if (!greyFromRgba) {
        img.data = std::move(out);
        return img;
    }
    // Grey below 8 bit, with tRNS or with alpha was decoded as RGBA: keep R (and A).
    const size_t bps = deep ? 2 : 1;
    const size_t n = static_cast<size_t>(img.width) * static_cast<size_t>(img.height);
    img.data.resize(n * keep * bps);
    for (size_t i = 0; i < n; ++i) {
        std::memcpy(&img.data[i * keep * bps], &out[i * 4 * bps], bps);
        if (keep == 2) {
            std::memcpy(&img.data[(i * keep + 1) * bps], &out[(i * 4 + 3) * bps], bps);
        }
    }
    return img;
}

namespace {

/// `img`'s pixels, or with `rows` (img.data empty) each row as rows(y, dst) fills it, encoded progressively.
std::string encodeWith(const Image &img, int compressionLevel, bool filterUp, const std::vector<uint8_t> *palette,
                       const std::function<void(int, uint8_t *)> *rows = nullptr) {
    const size_t bps = img.bitDepth == 16 ? 2 : 1;
    const size_t rowBytes = static_cast<size_t>(std::max(0, img.width)) * static_cast<size_t>(img.channels) * bps;
    if (img.width <= 0 || img.height <= 0 || img.channels < 1 || img.channels > 4 ||
        (img.bitDepth != 8 && img.bitDepth != 16) ||
        (rows == nullptr && img.data.size() != rowBytes * static_cast<size_t>(img.height))) {
        throw InternalError("image_io: encodePng: malformed " + std::to_string(img.width) + " x " +
                            std::to_string(img.height) + " image");
    }
    const Ctx ctx(spng_ctx_new(SPNG_CTX_ENCODER));
    if (!ctx) {
        throw InternalError("image_io: cannot create a PNG encoder");
    }
    spng_set_option(ctx.get(), SPNG_ENCODE_TO_BUFFER, 1);
    spng_set_option(ctx.get(), SPNG_IMG_COMPRESSION_LEVEL, compressionLevel);
    if (filterUp) {
        spng_set_option(ctx.get(), SPNG_FILTER_CHOICE, SPNG_FILTER_CHOICE_UP);
    }
    static const uint8_t kColour[5] = {0, SPNG_COLOR_TYPE_GRAYSCALE, SPNG_COLOR_TYPE_GRAYSCALE_ALPHA,
                                       SPNG_COLOR_TYPE_TRUECOLOR, SPNG_COLOR_TYPE_TRUECOLOR_ALPHA};
    spng_ihdr ihdr{};
    ihdr.width = static_cast<uint32_t>(img.width);
    ihdr.height = static_cast<uint32_t>(img.height);
    ihdr.bit_depth = static_cast<uint8_t>(img.bitDepth);
    ihdr.color_type = kColour[img.channels];
    if (palette != nullptr) {
        ihdr.color_type = SPNG_COLOR_TYPE_INDEXED;
    }
    spng_set_ihdr(ctx.get(), &ihdr);
    if (palette != nullptr) {
        spng_plte plte{};
        spng_trns trns{};
        plte.n_entries = static_cast<uint32_t>(palette->size() / 4);
        bool translucent = false;
        for (uint32_t k = 0; k < plte.n_entries; ++k) {
            plte.entries[k].red = (*palette)[4 * k];
            plte.entries[k].green = (*palette)[4 * k + 1];
            plte.entries[k].blue = (*palette)[4 * k + 2];
            trns.type3_alpha[k] = (*palette)[4 * k + 3];
            translucent = translucent || trns.type3_alpha[k] != 255;
        }
        spng_set_plte(ctx.get(), &plte);
        if (translucent) {
            trns.n_type3_entries = plte.n_entries;
            spng_set_trns(ctx.get(), &trns);
        }
    }
    // SPNG_FMT_PNG takes the samples as the IHDR says, 16-bit ones host-endian.
    int rc = 0;
    if (rows == nullptr) {
        rc = spng_encode_image(ctx.get(), img.data.data(), img.data.size(), SPNG_FMT_PNG, SPNG_ENCODE_FINALIZE);
    } else {
        // Row by row: the image is never held whole (a figure's layer is 10+ MB as RGBA).
        rc = spng_encode_image(ctx.get(), nullptr, 0, SPNG_FMT_PNG, SPNG_ENCODE_PROGRESSIVE | SPNG_ENCODE_FINALIZE);
        std::vector<uint8_t> line(rowBytes);
        for (int y = 0; y < img.height && rc == 0; ++y) {
            (*rows)(y, line.data());
            rc = spng_encode_row(ctx.get(), line.data(), line.size());
            if (rc == SPNG_EOI && y + 1 == img.height) {
                rc = 0;
            }
        }
    }
    if (rc != 0) {
        throw InternalError(std::string("image_io: PNG encoding failed: ") + spng_strerror(rc));
    }
    size_t size = 0;
    void *buf = spng_get_png_buffer(ctx.get(), &size, &rc);
    if (buf == nullptr || rc != 0) {
        throw InternalError(std::string("image_io: PNG encoding failed: ") + spng_strerror(rc));
    }
    std::string out(static_cast<const char *>(buf), size);
    std::free(buf);
    return out;
}

} // namespace

std::string encodePng(const Image &img, int compressionLevel, bool filterUp) {
    return encodeWith(img, compressionLevel, filterUp, nullptr);
}

std::string encodePngRows(int width, int height, int channels, const std::function<void(int, uint8_t *)> &row,
                          int compressionLevel, bool filterUp) {
    Image shape;
    shape.width = width;
    shape.height = height;
    shape.channels = channels;
    return encodeWith(shape, compressionLevel, filterUp, nullptr, &row);
}

std::string encodeIndexedPng(const Image &img, const std::vector<uint8_t> &paletteRgba, int compressionLevel,
                             bool filterUp) {
    const size_t entries = paletteRgba.size() / 4;
    const bool bad = img.channels != 1 || img.bitDepth != 8 || paletteRgba.size() % 4 != 0 || entries == 0 ||
                     entries > 256 ||
                     std::any_of(img.data.begin(), img.data.end(), [&](uint8_t v) { return v >= entries; });
    if (bad) {
        throw InternalError("image_io: encodeIndexedPng: malformed " + std::to_string(img.width) + " x " +
                            std::to_string(img.height) + " image or palette of " + std::to_string(entries) +
                            " entries");
    }
    return encodeWith(img, compressionLevel, filterUp, &paletteRgba);
}

} // namespace ag
