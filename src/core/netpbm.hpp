#pragma once
// Netpbm (P1-P6) header parsing and decoding for map_io (private to src/core; netpbm.cpp says why by hand).
#include <cstddef>
#include <opencv2/core.hpp>
#include <string>

namespace ag::netpbm {

/// The header of a PNM file: kind ('1'..'6'), size, maxval and where the samples start.
struct PnmHeader {
    char kind = '5';
    long long width = 0;
    long long height = 0;
    long long maxval = 1;
    size_t dataOffset = 0;
};

/// Parses and checks the header of `b` (a file starting with P1..P6). @throws InputError naming `name`.
PnmHeader parsePnm(const std::string &b, const std::string &name);

/// Decodes every PNM kind. @return 8-bit grey (P1, P2, P4, P5) or 8-bit BGR (P3, P6), maxval rescaled to 255,
/// bitmaps' 1 = black. @throws InputError naming `name` on a bad header, a missing or out-of-range sample.
cv::Mat decodePnm(const std::string &b, const std::string &name);

} // namespace ag::netpbm
