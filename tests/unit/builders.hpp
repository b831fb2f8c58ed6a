#pragma once
/// @file builders.hpp
/// Helpers for unit tests: occupancy grids from ASCII art, tiny PNG/PGM encoders (no OpenCV needed in tests)
/// and scratch directories.
#include "ag/types.hpp"

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

namespace ag::test {

/// Builds a grid from ASCII art rows: '#' occupied, '.' free, '?' unknown (any other character throws).
/// Every row must have the same length. `grey` is filled as map_server would show it (0 / 254 / 205).
inline OccupancyGrid gridFromAscii(const std::vector<std::string> &rows, double resolutionM = 0.05,
                                   Point2 originM = {}) {
    OccupancyGrid g;
    g.meta.name = "ascii";
    g.meta.height = static_cast<int>(rows.size());
    g.meta.width = rows.empty() ? 0 : static_cast<int>(rows[0].size());
    g.meta.resolutionM = resolutionM;
    g.meta.originM = originM;
    for (const std::string &row : rows) {
        if (static_cast<int>(row.size()) != g.meta.width) {
            throw std::invalid_argument("gridFromAscii: rows of different length");
        }
        for (char c : row) {
            switch (c) {
            case '#':
                g.cells.push_back(Cell::kOccupied);
                g.grey.push_back(0);
                break;
            case '.':
                g.cells.push_back(Cell::kFree);
                g.grey.push_back(254);
                break;
            case '?':
                g.cells.push_back(Cell::kUnknown);
                g.grey.push_back(205);
                break;
            default:
                throw std::invalid_argument(std::string("gridFromAscii: unknown character '") + c + "'");
            }
        }
    }
    return g;
}

/// The grid back as ASCII art (for readable assertion messages).
inline std::vector<std::string> asciiFromGrid(const OccupancyGrid &g) {
    std::vector<std::string> rows;
    for (int r = 0; r < g.meta.height; ++r) {
        std::string row;
        for (int c = 0; c < g.meta.width; ++c) {
            const Cell v = g.at(c, r);
            row += v == Cell::kOccupied ? '#' : (v == Cell::kFree ? '.' : '?');
        }
        rows.push_back(row);
    }
    return rows;
}

/// A fresh, empty scratch directory under the system temp dir, unique per process and name.
inline std::string tempDir(const std::string &name) {
    const auto dir = std::filesystem::temp_directory_path() / ("ag_test_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir.string();
}

inline void writeBytes(const std::string &path, const std::string &bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) {
        throw std::runtime_error("writeBytes: cannot write " + path);
    }
}

inline uint32_t crc32(const std::string &data) {
    uint32_t crc = 0xFFFFFFFFU;
    for (unsigned char ch : data) {
        crc ^= ch;
        for (int k = 0; k < 8; ++k) {
            crc = (crc & 1U) != 0 ? 0xEDB88320U ^ (crc >> 1) : crc >> 1;
        }
    }
    return ~crc;
}

inline std::string be32(uint32_t v) {
    return {static_cast<char>(v >> 24), static_cast<char>((v >> 16) & 0xFF), static_cast<char>((v >> 8) & 0xFF),
            static_cast<char>(v & 0xFF)};
}

/// One PNG chunk with its length and CRC.
inline std::string pngChunk(const std::string &type, const std::string &payload) {
    const std::string body = type + payload;
    return be32(static_cast<uint32_t>(payload.size())) + body + be32(crc32(body));
}

/// zlib stream of stored (uncompressed) deflate blocks.
inline std::string zlibStored(const std::string &raw) {
    std::string out = "\x78\x01";
    size_t pos = 0;
    do {
        const size_t len = std::min<size_t>(65535, raw.size() - pos);
        const bool last = pos + len == raw.size();
        out += static_cast<char>(last ? 1 : 0);
        out += static_cast<char>(len & 0xFF);
        out += static_cast<char>(len >> 8);
        out += static_cast<char>(~len & 0xFF);
        out += static_cast<char>((~len >> 8) & 0xFF);
        out.append(raw, pos, len);
        pos += len;
    } while (pos < raw.size());
    uint32_t a = 1;
    uint32_t b = 0;
    for (unsigned char ch : raw) {
        a = (a + ch) % 65521U;
        b = (b + a) % 65521U;
    }
    return out + be32((b << 16) | a);
}

/// The IHDR chunk alone (for hand-made headers, e.g. a huge claimed size).
inline std::string pngIhdr(uint32_t width, uint32_t height, int bitDepth, int colourType) {
    std::string ihdr = be32(width) + be32(height);
    ihdr += static_cast<char>(bitDepth);
    ihdr += static_cast<char>(colourType);
    ihdr += std::string(3, '\0');
    return pngChunk("IHDR", ihdr);
}

/// Encodes a PNG. `samples` holds width*height*channels values (row-major, interleaved); colour type from
/// channels: 1 grey, 2 grey+alpha, 3 RGB, 4 RGBA. bitDepth 8 or 16 (16-bit samples written big-endian).
/// `interlaced` writes the seven Adam7 passes. `extraChunks` go between IHDR and IDAT (e.g. PLTE, tRNS, tEXt);
/// `colourType` >= 0 overrides the type derived from channels (3 = palette, with 1 channel of indices).
inline std::string encodePng(int width, int height, int channels, int bitDepth, const std::vector<uint16_t> &samples,
                             bool interlaced = false, const std::string &extraChunks = "", int colourType = -1) {
    static const std::array<int, 5> kColourType = {0, 0, 4, 2, 6};
    std::string raw;
    const auto px = [&](int c, int r, int k) {
        return samples[(static_cast<size_t>(r) * static_cast<size_t>(width) + static_cast<size_t>(c)) *
                           static_cast<size_t>(channels) +
                       static_cast<size_t>(k)];
    };
    const auto pass = [&](int x0, int y0, int dx, int dy) {
        if (x0 >= width || y0 >= height) {
            return;
        }
        for (int r = y0; r < height; r += dy) {
            raw += '\0'; // filter: none
            for (int c = x0; c < width; c += dx) {
                for (int k = 0; k < channels; ++k) {
                    const uint16_t v = px(c, r, k);
                    if (bitDepth == 16) {
                        raw += static_cast<char>(v >> 8);
                    }
                    raw += static_cast<char>(v & 0xFF);
                }
            }
        }
    };
    if (interlaced) {
        pass(0, 0, 8, 8);
        pass(4, 0, 8, 8);
        pass(0, 4, 4, 8);
        pass(2, 0, 4, 4);
        pass(0, 2, 2, 4);
        pass(1, 0, 2, 2);
        pass(0, 1, 1, 2);
    } else {
        pass(0, 0, 1, 1);
    }
    std::string ihdr = be32(static_cast<uint32_t>(width)) + be32(static_cast<uint32_t>(height));
    ihdr += static_cast<char>(bitDepth);
    ihdr += static_cast<char>(colourType >= 0 ? colourType : kColourType[static_cast<size_t>(channels)]);
    ihdr += std::string(2, '\0');
    ihdr += static_cast<char>(interlaced ? 1 : 0);
    return std::string("\x89PNG\r\n\x1a\n", 8) + pngChunk("IHDR", ihdr) + extraChunks +
           pngChunk("IDAT", zlibStored(raw)) + pngChunk("IEND", "");
}

/// 8-bit grey PNG from values.
inline std::string greyPng(int width, int height, const std::vector<uint8_t> &values) {
    return encodePng(width, height, 1, 8, std::vector<uint16_t>(values.begin(), values.end()));
}

/// Binary PGM (P5) with maxval 255.
inline std::string greyPgm(int width, int height, const std::vector<uint8_t> &values) {
    return "P5\n" + std::to_string(width) + " " + std::to_string(height) + "\n255\n" +
           std::string(values.begin(), values.end());
}

/// A map_server style grey image from ASCII art: '#' -> 0, '.' -> 254, '?' -> 205.
inline std::vector<uint8_t> greyFromAscii(const std::vector<std::string> &rows) {
    std::vector<uint8_t> v;
    for (const std::string &row : rows) {
        for (char c : row) {
            v.push_back(c == '#' ? 0 : (c == '.' ? 254 : 205));
        }
    }
    return v;
}

} // namespace ag::test
