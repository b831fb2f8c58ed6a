#pragma once
/// @file image_io.hpp
/// PNG reading and writing for every part of the tool (maps, labels, figures, thumbnails), on libspng: errors are
/// codes turned into one message naming the file, nothing is printed, sizes are checked before pixels are inflated.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace ag {

/// A raster: row-major, interleaved samples; 16-bit samples are host-endian uint16 (2 bytes each).
struct Image {
    int width = 0;
    int height = 0;
    int channels = 0;          ///< 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA
    int bitDepth = 8;          ///< 8 or 16
    std::vector<uint8_t> data; ///< width * height * channels * bitDepth / 8 bytes
    bool operator==(const Image &) const = default;
};

/// Decodes a PNG of any colour type, bit depth and interlacing: grey (1 to 16 bit, scaled to 8 or kept at 16),
/// grey + alpha, RGB, RGBA, palettes (as RGB, or RGBA with tRNS); transparency chunks become an alpha channel.
/// Ancillary chunks are ignored (one with a bad CRC too); gamma is not applied.
/// @param[in] name the file name the error messages start with
/// @param[in] checkSize called with the header's width and height before any pixel is decoded (may throw)
/// @throws InputError "<name>: ..." for anything that is not a complete, valid PNG
Image decodePng(const std::string &bytes, const std::string &name,
                const std::function<void(long long, long long)> &checkSize = {});

/// Encodes an image as PNG. @param[in] compressionLevel zlib level 0-9 @param[in] filterUp one filter (Up) for
/// every row instead of the adaptive choice (fast for flat figures) @throws InternalError on a malformed image.
std::string encodePng(const Image &img, int compressionLevel = 6, bool filterUp = false);

/// Encodes an 8-bit image of `channels` (1-4 as Image) row by row, never holding it whole: row(y, dst) fills row y
/// (width * channels bytes). Same bytes as encodePng of the whole image. @throws InternalError on a bad shape.
std::string encodePngRows(int width, int height, int channels, const std::function<void(int, uint8_t *)> &row,
                          int compressionLevel = 6, bool filterUp = false);

/// Encodes an indexed PNG: `img` (1 channel, 8 bit) holds indices into `paletteRgba` (4 bytes an entry, RGBA, at
/// most 256 entries; a tRNS chunk is written when an entry is not opaque). Parameters as encodePng.
/// @throws InternalError on a malformed image or palette, or an index past the palette.
std::string encodeIndexedPng(const Image &img, const std::vector<uint8_t> &paletteRgba, int compressionLevel = 6,
                             bool filterUp = false);

} // namespace ag
