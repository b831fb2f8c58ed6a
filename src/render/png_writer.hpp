// The figures' PNG writer (issue 14): figures are flat colours whose rows, after the PNG "up" filter, are mostly
// runs of one byte. zlib's deflate (even at level 1 or with Z_RLE) spends most of its time looking for matches that
// here are only ever runs, so this writer finds the runs itself (distance 1, eight bytes a step) and gives each
// block of the stream its own Huffman codes. About 4x faster than zlib at level 2 on a default run's figures, files
// about as large (README, "Session 13, whole run"). Any PNG decoder reads them; the same pixels always give the same
// bytes.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace ag::render::detail {

/// A PNG of `width` x `height` 8-bit pixels of `channels` samples each (1 grey, 3 RGB, 4 RGBA), or with
/// `paletteRgba` (4 bytes an entry, at most 256 entries) an indexed PNG of one byte a pixel. Each row is filled by
/// row(y, dst) into `width * channels` bytes, in order, so the image is never held whole. Throws InternalError on a
/// bad size or palette.
std::string writePngRows(int width, int height, int channels, const std::function<void(int, uint8_t *)> &row,
                         const std::vector<uint8_t> *paletteRgba = nullptr);

/// `data` (any bytes) as a zlib stream (RFC 1950) of run-length matches and per-block Huffman codes, as
/// writePngRows compresses; exposed for its tests.
std::string zlibRuns(const uint8_t *data, size_t size);

} // namespace ag::render::detail
