// Gallery thumbnails (issue 16): read through ag/image_io.hpp like every other PNG, fitted into the box, never
// enlarged, transparency composited on white; an unreadable image gives no thumbnail instead of an error.
#include "ag/fs_util.hpp"
#include "ag/image_io.hpp"
#include "report/thumbnail.hpp"

#include <cstring>
#include <filesystem>
#include <gtest/gtest.h>

namespace {

namespace fs = std::filesystem;
using ag::Image;
using ag::report::detail::makeThumbnail;

class Thumbnail : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("ag_thumb_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    std::string path(const std::string &name) const { return (dir_ / name).string(); }
    Image thumbOf(const Image &src, int maxW, int maxH) {
        ag::writeFileAtomic(path("src.png"), ag::encodePng(src));
        EXPECT_TRUE(makeThumbnail(path("src.png"), path("thumb.png"), maxW, maxH));
        return ag::decodePng(ag::readFile(path("thumb.png")), "thumb.png");
    }
    fs::path dir_;
};

TEST_F(Thumbnail, FitsTheBoxAndCompositesTransparencyOnWhite) {
    // 400 x 200 RGBA: the left half transparent, the right half opaque red.
    Image src{400, 200, 4, 8, std::vector<uint8_t>(400 * 200 * 4, 0)};
    for (int y = 0; y < 200; ++y) {
        for (int x = 200; x < 400; ++x) {
            uint8_t *p = &src.data[(static_cast<size_t>(y) * 400 + x) * 4];
            p[0] = 255;
            p[3] = 255;
        }
    }
    const Image t = thumbOf(src, 100, 100);
    ASSERT_EQ(t.width, 100);
    ASSERT_EQ(t.height, 50);
    ASSERT_EQ(t.channels, 3);
    const uint8_t *left = &t.data[(25 * 100 + 10) * 3];
    const uint8_t *right = &t.data[(25 * 100 + 90) * 3];
    EXPECT_EQ((std::vector<int>{left[0], left[1], left[2]}), (std::vector<int>{255, 255, 255}));
    EXPECT_EQ((std::vector<int>{right[0], right[1], right[2]}), (std::vector<int>{255, 0, 0}));
}

TEST_F(Thumbnail, SixteenBitGreyAndGreyAlphaBecomeEightBitRgbAndAreNotEnlarged) {
    Image grey16{10, 6, 1, 16, std::vector<uint8_t>(10 * 6 * 2)};
    for (size_t i = 0; i < grey16.data.size(); i += 2) {
        const uint16_t v = 0x8080;
        std::memcpy(&grey16.data[i], &v, 2); // host-endian samples, as image_io.hpp defines them
    }
    const Image t = thumbOf(grey16, 100, 100);
    EXPECT_EQ(t.width, 10);
    EXPECT_EQ(t.height, 6);
    ASSERT_EQ(t.channels, 3);
    EXPECT_EQ(t.data[0], 128);
    EXPECT_EQ(t.data[1], 128);

    // Grey 0 at half opacity over white: 128.
    const Image ga =
        thumbOf(Image{4, 4, 2, 8, std::vector<uint8_t>{0, 128, 0, 128, 0, 128, 0, 128, 0, 128, 0, 128, 0, 128, 0, 128,
                                                       0, 128, 0, 128, 0, 128, 0, 128, 0, 128, 0, 128, 0, 128, 0, 128}},
                8, 8);
    ASSERT_EQ(ga.channels, 3);
    EXPECT_EQ(ga.data[0], 127);
}

TEST_F(Thumbnail, AnUnreadableImageGivesNoThumbnail) {
    ag::writeFileAtomic(path("broken.png"), std::string("\x89PNG\r\n\x1a\n broken", 16));
    EXPECT_FALSE(makeThumbnail(path("broken.png"), path("thumb.png"), 100, 100));
    EXPECT_FALSE(makeThumbnail(path("missing.png"), path("thumb.png"), 100, 100));
    EXPECT_FALSE(fs::exists(path("thumb.png")));
}

} // namespace
