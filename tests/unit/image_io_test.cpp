// image_io (issue 16): the one PNG encoder and decoder round-trip every layout they write, and refuse bad input
// with one message naming the file, printing nothing.
#include "ag/errors.hpp"
#include "ag/image_io.hpp"

#include <cstring>
#include <gtest/gtest.h>
#include <string>

namespace ag {
namespace {

Image pattern(int w, int h, int channels, int depth) {
    Image img;
    img.width = w;
    img.height = h;
    img.channels = channels;
    img.bitDepth = depth;
    img.data.resize(static_cast<size_t>(w) * h * channels * (depth / 8));
    for (size_t i = 0; i < img.data.size(); ++i) {
        img.data[i] = static_cast<uint8_t>((i * 37 + i / 7) & 0xff);
    }
    return img;
}

TEST(ImageIo, EveryLayoutRoundTrips) {
    for (int channels = 1; channels <= 4; ++channels) {
        for (int depth : {8, 16}) {
            for (bool up : {false, true}) {
                SCOPED_TRACE(std::to_string(channels) + " channels, " + std::to_string(depth) + " bit");
                const Image img = pattern(13, 7, channels, depth);
                const Image back = decodePng(encodePng(img, up ? 2 : 6, up), "x.png");
                EXPECT_EQ(back, img);
            }
        }
    }
}

TEST(ImageIo, BadInputNamesTheFileAndPrintsNothing) {
    const std::string good = encodePng(pattern(8, 8, 1, 8));
    ::testing::internal::CaptureStderr();
    for (const std::string &bad : {std::string("not a png"), good.substr(0, good.size() / 2), good.substr(0, 20)}) {
        try {
            decodePng(bad, "bad.png");
            ADD_FAILURE() << "accepted a bad PNG";
        } catch (const InputError &e) {
            EXPECT_EQ(std::string(e.what()).rfind("bad.png: ", 0), 0U) << e.what();
        }
    }
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

TEST(ImageIo, SizeIsCheckedBeforeDecoding) {
    const std::string png = encodePng(pattern(30, 20, 3, 8));
    long long seenW = 0;
    long long seenH = 0;
    EXPECT_THROW(decodePng(png, "big.png",
                           [&](long long w, long long h) {
                               seenW = w;
                               seenH = h;
                               throw TooLargeError("too large");
                           }),
                 TooLargeError);
    EXPECT_EQ(seenW, 30);
    EXPECT_EQ(seenH, 20);
}

TEST(ImageIo, RowByRowEncodingGivesTheSameBytes) {
    for (int channels = 1; channels <= 4; ++channels) {
        const Image img = pattern(17, 9, channels, 8);
        const size_t rowBytes = static_cast<size_t>(17 * channels);
        const std::string rows = encodePngRows(
            17, 9, channels,
            [&](int y, uint8_t *dst) {
                std::memcpy(dst, img.data.data() + rowBytes * static_cast<size_t>(y), rowBytes);
            },
            2, true);
        EXPECT_EQ(rows, encodePng(img, 2, true)) << channels << " channels";
        EXPECT_EQ(decodePng(rows, "x.png"), img);
    }
    EXPECT_THROW(encodePngRows(0, 4, 3, [](int, uint8_t *) {}), InternalError);
}

TEST(ImageIo, IndexedPngDecodesToItsPaletteColours) {
    Image idx = pattern(11, 5, 1, 8);
    for (uint8_t &v : idx.data) {
        v = static_cast<uint8_t>(v % 3);
    }
    const std::vector<uint8_t> palette = {10, 20, 30, 255, 200, 100, 0, 255, 1, 2, 3, 0};
    const Image back = decodePng(encodeIndexedPng(idx, palette, 2, true), "x.png");
    ASSERT_EQ(back.channels, 4) << "a translucent entry gives an alpha channel";
    for (size_t i = 0; i < idx.data.size(); ++i) {
        for (size_t k = 0; k < 4; ++k) {
            EXPECT_EQ(back.data[4 * i + k], palette[4 * idx.data[i] + k]) << "pixel " << i;
        }
    }
    const std::vector<uint8_t> opaque = {10, 20, 30, 255, 200, 100, 0, 255, 1, 2, 3, 255};
    EXPECT_EQ(decodePng(encodeIndexedPng(idx, opaque), "x.png").channels, 3);
    EXPECT_THROW(encodeIndexedPng(idx, {1, 2, 3, 255, 4, 5, 6, 255}), InternalError) << "index 2 past 2 entries";
    EXPECT_THROW(encodeIndexedPng(pattern(4, 4, 3, 8), opaque), InternalError) << "not one channel";
}

TEST(ImageIo, MalformedImageIsAnInternalError) {
    Image img = pattern(4, 4, 3, 8);
    img.data.pop_back();
    EXPECT_THROW(encodePng(img), InternalError);
}

} // namespace
} // namespace ag
