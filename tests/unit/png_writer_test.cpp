// The figures' PNG writer (src/render/png_writer.hpp): every stream it writes inflates to its input, every PNG
// decodes to the pixels it was given, the same pixels give the same bytes, and a flat figure's runs cost little.
#include "ag/errors.hpp"
#include "ag/image_io.hpp"
#include "render/png_writer.hpp"

#include <cstring>
#include <gtest/gtest.h>
#include <random>
#include <string>
#include <vector>
#include <zlib.h>

namespace {

using ag::render::detail::writePngRows;
using ag::render::detail::zlibRuns;

std::vector<uint8_t> inflateAll(const std::string &z, size_t size) {
    std::vector<uint8_t> out(size + 1);
    uLongf got = out.size();
    const int rc = uncompress(out.data(), &got, reinterpret_cast<const Bytef *>(z.data()), z.size());
    EXPECT_EQ(rc, Z_OK);
    out.resize(got);
    return out;
}

std::vector<uint8_t> noise(size_t n, uint32_t seed) {
    std::mt19937 rng(seed);
    std::vector<uint8_t> v(n);
    for (uint8_t &b : v) {
        b = static_cast<uint8_t>(rng() & 0xffU);
    }
    return v;
}

ag::Image image(int w, int h, int channels, const std::vector<uint8_t> &data) {
    ag::Image img;
    img.width = w;
    img.height = h;
    img.channels = channels;
    img.data = data;
    return img;
}

std::string png(const ag::Image &img, const std::vector<uint8_t> *palette = nullptr) {
    const size_t rowBytes = static_cast<size_t>(img.width) * static_cast<size_t>(img.channels);
    return writePngRows(
        img.width, img.height, img.channels,
        [&](int y, uint8_t *dst) { std::memcpy(dst, img.data.data() + rowBytes * static_cast<size_t>(y), rowBytes); },
        palette);
}

TEST(PngWriter, StreamsInflateToTheirInput) {
    std::vector<std::vector<uint8_t>> inputs;
    inputs.emplace_back();                          // empty
    inputs.push_back({42});                         // one byte
    inputs.emplace_back(1 << 20, 0);                // one long run
    inputs.push_back(noise(200000, 1));             // literals only, several blocks
    std::vector<uint8_t> periodic = noise(1000, 2); // matches 1000 back
    std::vector<uint8_t> far = noise(40000, 3);     // repeats beyond the 32 KiB window
    std::vector<uint8_t> mixed;
    for (int k = 0; k < 60; ++k) {
        periodic.insert(periodic.end(), periodic.begin(), periodic.begin() + 1000);
        mixed.insert(mixed.end(), static_cast<size_t>(k * 37 % 300), static_cast<uint8_t>(k));
        mixed.insert(mixed.end(), far.begin() + k * 100, far.begin() + k * 100 + 50);
    }
    far.insert(far.end(), far.begin(), far.end());
    inputs.push_back(periodic);
    inputs.push_back(far);
    inputs.push_back(mixed);
    for (size_t k = 0; k < inputs.size(); ++k) {
        const std::vector<uint8_t> &in = inputs[k];
        const std::string z = zlibRuns(in.data(), in.size());
        EXPECT_EQ(inflateAll(z, in.size()), in) << "input " << k;
        EXPECT_EQ(zlibRuns(in.data(), in.size()), z) << "input " << k << ": the same bytes every time";
    }
    const std::vector<uint8_t> &run = inputs[2];
    EXPECT_LT(zlibRuns(run.data(), run.size()).size(), 6000U) << "a run of 1 MiB is a few bytes per 258";
    EXPECT_LT(zlibRuns(periodic.data(), periodic.size()).size(), 6000U) << "a period of 1000 bytes is found";
}

TEST(PngWriter, PngsDecodeToTheirPixels) {
    for (int channels = 1; channels <= 4; ++channels) {
        for (const auto &[w, h] : std::vector<std::pair<int, int>>{{1, 1}, {17, 9}, {300, 200}, {9000, 3}}) {
            // Noise, then flat bands with edges: literals, runs and matches in one image.
            std::vector<uint8_t> data = noise(static_cast<size_t>(w * h * channels), static_cast<uint32_t>(w));
            for (size_t i = data.size() / 3; i < data.size(); ++i) {
                data[i] = static_cast<uint8_t>((i / static_cast<size_t>(channels * 7)) % 5 * 50);
            }
            const ag::Image img = image(w, h, channels, data);
            const std::string bytes = png(img);
            EXPECT_EQ(ag::decodePng(bytes, "x.png"), img) << w << " x " << h << ", " << channels << " channels";
            EXPECT_EQ(png(img), bytes);
        }
    }
}

TEST(PngWriter, IndexedPngDecodesToItsPaletteColours) {
    const int w = 40;
    const int h = 30;
    std::vector<uint8_t> idx(static_cast<size_t>(w * h));
    for (size_t i = 0; i < idx.size(); ++i) {
        idx[i] = static_cast<uint8_t>(i / 50 % 3);
    }
    const std::vector<uint8_t> palette = {10, 20, 30, 255, 200, 100, 0, 255, 1, 2, 3, 0};
    const ag::Image back = ag::decodePng(png(image(w, h, 1, idx), &palette), "x.png");
    ASSERT_EQ(back.channels, 4) << "a translucent entry gives an alpha channel";
    for (size_t i = 0; i < idx.size(); ++i) {
        for (size_t k = 0; k < 4; ++k) {
            ASSERT_EQ(back.data[4 * i + k], palette[4 * idx[i] + k]) << "pixel " << i;
        }
    }
    const std::vector<uint8_t> opaque = {10, 20, 30, 255, 200, 100, 0, 255, 1, 2, 3, 255};
    EXPECT_EQ(ag::decodePng(png(image(w, h, 1, idx), &opaque), "x.png").channels, 3);
    const std::vector<uint8_t> two = {1, 2, 3, 255, 4, 5, 6, 255};
    EXPECT_THROW(png(image(w, h, 1, idx), &two), ag::InternalError) << "index 2 past 2 entries";
    EXPECT_THROW(png(image(4, 4, 3, std::vector<uint8_t>(48)), &opaque), ag::InternalError) << "not one channel";
}

TEST(PngWriter, AFlatFigureIsSmall) {
    // 1000 x 1000 RGB: two colours split by a slanted edge, as a figure's filled area.
    const int w = 1000;
    std::vector<uint8_t> data(static_cast<size_t>(w * w * 3));
    for (int y = 0; y < w; ++y) {
        for (int x = 0; x < w; ++x) {
            const bool in = x > y / 2;
            uint8_t *p = &data[static_cast<size_t>((y * w + x) * 3)];
            p[0] = in ? 200 : 255;
            p[1] = in ? 120 : 255;
            p[2] = in ? 40 : 255;
        }
    }
    const ag::Image img = image(w, w, 3, data);
    const std::string bytes = png(img);
    EXPECT_EQ(ag::decodePng(bytes, "x.png"), img);
    EXPECT_LT(bytes.size(), 30000U) << "3 MB of flat colour";
}

TEST(PngWriter, MalformedImagesThrow) {
    const auto none = [](int, uint8_t *) {};
    EXPECT_THROW(writePngRows(0, 4, 3, none), ag::InternalError);
    EXPECT_THROW(writePngRows(4, -1, 3, none), ag::InternalError);
    EXPECT_THROW(writePngRows(4, 4, 5, none), ag::InternalError);
    const std::vector<uint8_t> empty;
    EXPECT_THROW(writePngRows(4, 4, 1, none, &empty), ag::InternalError);
    const std::vector<uint8_t> ragged = {1, 2, 3};
    EXPECT_THROW(writePngRows(4, 4, 1, none, &ragged), ag::InternalError);
}

} // namespace
