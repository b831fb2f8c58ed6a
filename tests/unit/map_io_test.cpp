#include "ag/errors.hpp"
#include "ag/fs_util.hpp"
#include "ag/map_io.hpp"
#include "unit/builders.hpp"

#include <filesystem>
#include <gtest/gtest.h>
#include <string>

namespace ag {
namespace {

namespace fs = std::filesystem;
using test::gridFromAscii;

/// Runs `f`, expects an exception of type E whose message contains every one of `parts`.
template <class E, class F> void expectError(F f, std::initializer_list<std::string> parts) {
    try {
        f();
        ADD_FAILURE() << "no exception thrown";
    } catch (const E &e) {
        const std::string msg = e.what();
        for (const std::string &p : parts) {
            EXPECT_NE(msg.find(p), std::string::npos) << "message '" << msg << "' lacks '" << p << "'";
        }
        EXPECT_EQ(msg.find('\n'), std::string::npos) << "message spans several lines: " << msg;
    } catch (const std::exception &e) {
        ADD_FAILURE() << "wrong exception type: " << e.what();
    }
}

class MapIo : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = test::tempDir(std::string("map_io_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    }
    void TearDown() override { fs::remove_all(dir_); }
    std::string file(const std::string &name, const std::string &bytes) const {
        const std::string p = dir_ + "/" + name;
        test::writeBytes(p, bytes);
        return p;
    }
    /// A 3x2 PGM next to a YAML with the given body (image line included by the caller).
    std::string yaml(const std::string &body) const {
        file("m.pgm", test::greyPgm(3, 2, {0, 254, 205, 254, 254, 0}));
        return file("m.yaml", body);
    }
    std::string dir_;
    MapParams p_;
};

const std::string kGoodYamlTail = "resolution: 0.1\norigin: [1.5, -2.0, 0.25]\nnegate: 0\noccupied_thresh: 0.65\n"
                                  "free_thresh: 0.196\nmode: trinary\n";

// ------------------------------------------------------------------------------------------- good inputs

TEST_F(MapIo, LoadsRosYamlWithRelativeImage) {
    fs::create_directories(dir_ + "/sub");
    file("sub/m.pgm", test::greyPgm(3, 2, {0, 254, 205, 254, 254, 0}));
    const std::string y = file("sub/m.yaml", "image: m.pgm\n" + kGoodYamlTail);
    const OccupancyGrid g = loadMap(y, p_);
    EXPECT_EQ(g.meta.width, 3);
    EXPECT_EQ(g.meta.height, 2);
    EXPECT_DOUBLE_EQ(g.meta.resolutionM, 0.1);
    EXPECT_DOUBLE_EQ(g.meta.originM.x, 1.5);
    EXPECT_DOUBLE_EQ(g.meta.originM.y, -2.0);
    EXPECT_DOUBLE_EQ(g.meta.originYawRad, 0.25);
    EXPECT_EQ(g.meta.name, "m");
    EXPECT_EQ(g.meta.sourcePath, y);
    EXPECT_EQ(test::asciiFromGrid(g), (std::vector<std::string>{"#.?", "..#"}));
    EXPECT_EQ(g.grey, (std::vector<uint8_t>{0, 254, 205, 254, 254, 0}));
}

TEST_F(MapIo, OriginYawRotatesWorldCoordinatesAboutTheLowerLeftCorner) {
    // map_server: origin [1.5, -2.0, 0.785] is the pose of the image's lower-left corner; the 3 x 2 image (0.1 m
    // cells) is turned by 0.785 rad (about 45 degrees) counter-clockwise about that corner. Expected values rotated
    // by hand: corner + (u cos - v sin, u sin + v cos) with u = x * 0.1, v = (2 - y) * 0.1, cos 0.785 = 0.70738827,
    // sin 0.785 = 0.70682518.
    const std::string y =
        yaml("image: m.pgm\nresolution: 0.1\norigin: [1.5, -2.0, 0.785]\nnegate: 0\noccupied_thresh: 0.65\n"
             "free_thresh: 0.196\n");
    const OccupancyGrid g = loadMap(y, p_);
    EXPECT_DOUBLE_EQ(g.meta.originYawRad, 0.785);
    struct Case {
        Point2 px;
        Point2 world;
    };
    for (const Case &c : std::vector<Case>{
             {{0.0, 2.0}, {1.5, -2.0}},                 // lower-left corner: the origin itself
             {{3.0, 2.0}, {1.712216481, -1.787952446}}, // lower-right corner: 0.3 m along the rotated x axis
             {{0.0, 0.0}, {1.358634964, -1.858522346}}, // upper-left corner: 0.2 m along the rotated y axis
             {{3.0, 0.0}, {1.570851445, -1.646474792}}, // upper-right corner
             {{0.5, 1.5}, {1.500028154, -1.929289327}}, // centre of cell (0, 1)
         }) {
        const Point2 w = g.meta.toWorld(c.px);
        EXPECT_NEAR(w.x, c.world.x, 1e-8) << c.px.x << "," << c.px.y;
        EXPECT_NEAR(w.y, c.world.y, 1e-8) << c.px.x << "," << c.px.y;
        const Point2 back = g.meta.toPixel(c.world);
        EXPECT_NEAR(back.x, c.px.x, 1e-6) << c.px.x << "," << c.px.y;
        EXPECT_NEAR(back.y, c.px.y, 1e-6) << c.px.x << "," << c.px.y;
    }
    // A quarter turn: the image's x axis points north, its y axis west.
    MapMeta q = g.meta;
    q.originYawRad = 1.5707963267948966;
    EXPECT_NEAR(q.toWorld({3.0, 2.0}).x, 1.5, 1e-12);
    EXPECT_NEAR(q.toWorld({3.0, 2.0}).y, -1.7, 1e-12);
    EXPECT_NEAR(q.toWorld({0.0, 0.0}).x, 1.3, 1e-12);
    EXPECT_NEAR(q.toWorld({0.0, 0.0}).y, -2.0, 1e-12);
    // Yaw 0 is exactly the unrotated formula.
    MapMeta z = g.meta;
    z.originYawRad = 0.0;
    EXPECT_EQ(z.toWorld({0.5, 1.5}), (Point2{1.5 + 0.5 * 0.1, -2.0 + (2 - 1.5) * 0.1}));
    EXPECT_EQ(z.toPixel({1.55, -1.95}), (Point2{(1.55 - 1.5) / 0.1, 2 - (-1.95 - -2.0) / 0.1}));
}

TEST_F(MapIo, OriginMustHaveThreeElements) {
    // nav2's map_server refuses a 2-element origin; so does this loader, naming the key.
    for (const std::string origin : {"[1.0, 2.0]", "[1.0]", "[]"}) {
        const std::string y = yaml("image: m.pgm\nresolution: 0.05\norigin: " + origin + "\n");
        expectError<InputError>([&] { loadMap(y, p_); },
                                {"map_io: " + y + ": key 'origin' must have 3 elements [x, y, yaw]"});
    }
}

TEST_F(MapIo, NegateInvertsTheProbability) {
    const std::string y = yaml("image: m.pgm\nresolution: 0.05\nnegate: 1\n");
    const OccupancyGrid g = loadMap(y, p_);
    EXPECT_EQ(test::asciiFromGrid(g), (std::vector<std::string>{".##", "##."})); // 205 -> p = 0.8
}

TEST_F(MapIo, RawModeReadsPercentages) {
    file("r.pgm", test::greyPgm(4, 1, {0, 100, 50, 255}));
    const std::string y = file("r.yaml", "image: r.pgm\nresolution: 0.05\nmode: raw\n");
    EXPECT_EQ(test::asciiFromGrid(loadMap(y, p_)), (std::vector<std::string>{".#??"}));
}

TEST_F(MapIo, ScaleModeKeepsThresholds) {
    file("s.pgm", test::greyPgm(3, 1, {0, 128, 254}));
    const std::string y = file("s.yaml", "image: s.pgm\nresolution: 0.05\nmode: scale\n");
    EXPECT_EQ(test::asciiFromGrid(loadMap(y, p_)), (std::vector<std::string>{"#?."}));
}

TEST_F(MapIo, BarePgmUsesDefaultOrGivenResolution) {
    const std::string img = file("bare.pgm", test::greyPgm(2, 1, {0, 255}));
    const OccupancyGrid g = loadMap(img, p_);
    EXPECT_DOUBLE_EQ(g.meta.resolutionM, 0.05);
    EXPECT_EQ(g.meta.name, "bare");
    EXPECT_EQ(test::asciiFromGrid(g), (std::vector<std::string>{"#."}));
    EXPECT_DOUBLE_EQ(loadMap(img, p_, 0.02).meta.resolutionM, 0.02);
}

TEST_F(MapIo, PgmWithCommentsAndOtherMaxval) {
    // maxval 100: 100 is white, 0 black, 80 -> 204 (unknown band).
    const std::string bytes = std::string("P5\n# made by hand\n3 1\n# another\n100\n") + '\0' + '\x64' + '\x50';
    const OccupancyGrid g = loadMap(file("c.pgm", bytes), p_);
    EXPECT_EQ(test::asciiFromGrid(g), (std::vector<std::string>{"#.?"}));
    EXPECT_EQ(g.grey[2], 204);
}

TEST_F(MapIo, AsciiPgm) {
    const OccupancyGrid g = loadMap(file("a.pgm", "P2\n2 2\n255\n0 255\n205 254\n"), p_);
    EXPECT_EQ(test::asciiFromGrid(g), (std::vector<std::string>{"#.", "?."}));
}

TEST_F(MapIo, SixteenBitPgm) {
    const std::string bytes = std::string("P5\n2 1\n65535\n") + '\0' + '\0' + '\xff' + '\xff';
    EXPECT_EQ(test::asciiFromGrid(loadMap(file("w.pgm", bytes), p_)), (std::vector<std::string>{"#."}));
}

TEST_F(MapIo, EveryPnmKindDecodesTheSameMap) {
    // One 3 x 2 map (black, white, unknown / white, black, white) in all six Netpbm kinds. Bitmaps have no unknown:
    // their 1 is black, 0 white.
    const std::vector<std::string> grey = {"#.?", ".#."};
    const std::vector<std::string> bitmap = {"#..", ".#."};
    const std::string rgb = std::string("P6\n3 2\n255\n") + std::string("\0\0\0", 3) + "\xff\xff\xff" + "\xcd\xcd\xcd" +
                            "\xff\xff\xff" + std::string("\0\0\0", 3) + "\xff\xff\xff";
    EXPECT_EQ(test::asciiFromGrid(loadMap(file("p2.pgm", "P2 3 2 255 0 255 205 255 0 255\n"), p_)), grey);
    EXPECT_EQ(test::asciiFromGrid(loadMap(file("p5.pgm", test::greyPgm(3, 2, {0, 255, 205, 255, 0, 255})), p_)), grey);
    EXPECT_EQ(test::asciiFromGrid(loadMap(file("p3.ppm", "P3\n3 2\n255\n0 0 0 255 255 255 205 205 205\n"
                                                         "255 255 255 0 0 0 255 255 255\n"),
                                          p_)),
              grey);
    EXPECT_EQ(test::asciiFromGrid(loadMap(file("p6.ppm", rgb), p_)), grey);
    // P1 bits need no whitespace between them; P4 rows are padded to whole bytes.
    EXPECT_EQ(test::asciiFromGrid(loadMap(file("p1.pbm", "P1\n3 2\n100\n0 1 0\n"), p_)), bitmap);
    EXPECT_EQ(test::asciiFromGrid(loadMap(file("p4.pbm", std::string("P4\n3 2\n") + '\x80' + '\x40'), p_)), bitmap);
}

TEST_F(MapIo, ColourPnmChannelsAreRgb) {
    // The file stores RGB: by luminance pure red is 76 and pure blue 29, the other way round if read as BGR.
    const std::string ppm = std::string("P6\n2 1\n255\n") + '\xff' + '\0' + '\0' + '\0' + '\0' + '\xff';
    int w = 0;
    int h = 0;
    EXPECT_EQ(loadGreyImage(file("rb.ppm", ppm), w, h), (std::vector<uint8_t>{76, 29}));
}

TEST_F(MapIo, DamagedPnmNeverReachesAnotherDecoder) {
    // Found by fuzz_map_image: "P44" (no whitespace after the magic) followed by bytes that put "DICM" at offset 128.
    // OpenCV then chose its DICOM decoder, which aborts on such input. A PNM must be refused or decoded by us.
    std::string bytes = "P44\n1\n";
    bytes.resize(128, '\xff');
    bytes += "DICM";
    bytes.resize(200, '\0');
    const std::string f = file("dicm.pgm", bytes);
    expectError<InputError>([&] { loadMap(f, p_); }, {f, "whitespace after the magic number"});
    const std::string bad = file("bits.pbm", "P1\n2 1\n1 2\n");
    expectError<InputError>([&] { loadMap(bad, p_); }, {bad, "bit value 2"});
    const std::string hi = file("hi.ppm", "P3\n1 1\n100\n0 101 0\n");
    expectError<InputError>([&] { loadMap(hi, p_); }, {hi, "above maxval"});
}

TEST_F(MapIo, GreyPng) {
    const std::string img = file("g.png", test::greyPng(3, 1, {0, 255, 205}));
    EXPECT_EQ(test::asciiFromGrid(loadMap(img, p_)), (std::vector<std::string>{"#.?"}));
}

TEST_F(MapIo, SixteenBitPng) {
    const std::string img = file("g16.png", test::encodePng(3, 1, 1, 16, {0, 65535, 205 * 257}));
    const OccupancyGrid g = loadMap(img, p_);
    EXPECT_EQ(test::asciiFromGrid(g), (std::vector<std::string>{"#.?"}));
    EXPECT_EQ(g.grey, (std::vector<uint8_t>{0, 255, 205}));
}

TEST_F(MapIo, GreyAlphaPngTransparentIsUnknown) {
    // (grey, alpha) pairs: black opaque, white transparent, white opaque.
    const std::string img = file("ga.png", test::encodePng(3, 1, 2, 8, {0, 255, 255, 0, 255, 255}));
    const OccupancyGrid g = loadMap(img, p_);
    EXPECT_EQ(test::asciiFromGrid(g), (std::vector<std::string>{"#?."}));
    EXPECT_EQ(g.grey[1], 205);
}

TEST_F(MapIo, RgbPngIsAveraged) {
    // (255, 255, 0) averages to 170: p = 0.33 -> unknown; white -> free; (0, 0, 30) -> occupied.
    const std::string img = file("rgb.png", test::encodePng(3, 1, 3, 8, {255, 255, 0, 255, 255, 255, 0, 0, 30}));
    const OccupancyGrid g = loadMap(img, p_);
    EXPECT_EQ(test::asciiFromGrid(g), (std::vector<std::string>{"?.#"}));
    EXPECT_EQ(g.grey[0], 170);
}

TEST_F(MapIo, RgbaPng16Bit) {
    const std::vector<uint16_t> s = {0, 0, 0, 65535, 65535, 65535, 65535, 0, 65535, 65535, 65535, 65535};
    const OccupancyGrid g = loadMap(file("rgba.png", test::encodePng(3, 1, 4, 16, s)), p_);
    EXPECT_EQ(test::asciiFromGrid(g), (std::vector<std::string>{"#?."}));
}

TEST_F(MapIo, InterlacedPngMatchesPlain) {
    std::vector<uint16_t> v;
    for (int i = 0; i < 11 * 9; ++i) {
        v.push_back(static_cast<uint16_t>((i * 37) % 3 == 0 ? 0 : ((i * 37) % 3 == 1 ? 254 : 205)));
    }
    const OccupancyGrid plain = loadMap(file("p.png", test::encodePng(11, 9, 1, 8, v)), p_);
    const OccupancyGrid inter = loadMap(file("i.png", test::encodePng(11, 9, 1, 8, v, true)), p_);
    EXPECT_EQ(plain.cells, inter.cells);
    EXPECT_EQ(plain.grey, inter.grey);
}

TEST_F(MapIo, PalettePngWithAncillaryChunks) {
    // Palette: 0 black, 1 white, 2 grey 205; a text chunk and a gamma chunk that must be ignored.
    const std::string plte = test::pngChunk("PLTE", std::string("\0\0\0\xff\xff\xff\xcd\xcd\xcd", 9));
    const std::string extra = test::pngChunk("tEXt", std::string("Comment\0hand made", 17)) +
                              test::pngChunk("gAMA", test::be32(45455)) + plte;
    const std::string img = file("pal.png", test::encodePng(3, 1, 1, 8, {1, 0, 2}, false, extra, 3));
    EXPECT_EQ(test::asciiFromGrid(loadMap(img, p_)), (std::vector<std::string>{".#?"}));
    // A palette image without PLTE is corrupt.
    const std::string bad = file("nopal.png", test::encodePng(3, 1, 1, 8, {1, 0, 2}, false, "", 3));
    expectError<InputError>([&] { loadMap(bad, p_); }, {bad, "PLTE"});
}

TEST_F(MapIo, UnknownCriticalChunkIsRefused) {
    const std::string img = file("crit.png", test::encodePng(1, 1, 1, 8, {0}, false, test::pngChunk("ABCD", "x")));
    expectError<InputError>([&] { loadMap(img, p_); }, {img, "ABCD"});
}

TEST_F(MapIo, CorruptCompressedDataNeverCrashes) {
    // A real zlib stream (OpenCV's encoder), then single-byte corruptions of IDAT with the CRC made valid again:
    // every variant must load or give an InputError, never crash or print.
    std::vector<uint16_t> labels(64 * 48);
    for (size_t i = 0; i < labels.size(); ++i) {
        labels[i] = static_cast<uint16_t>((i / 7) % 5 == 0 ? 0 : 65535);
    }
    const std::string good = encodeLabelPng(labels, 64, 48);
    const size_t idat = good.find("IDAT");
    ASSERT_NE(idat, std::string::npos);
    const uint32_t len = (static_cast<uint32_t>(static_cast<unsigned char>(good[idat - 4])) << 24) |
                         (static_cast<uint32_t>(static_cast<unsigned char>(good[idat - 3])) << 16) |
                         (static_cast<uint32_t>(static_cast<unsigned char>(good[idat - 2])) << 8) |
                         static_cast<uint32_t>(static_cast<unsigned char>(good[idat - 1]));
    int refused = 0;
    uint32_t x = 7;
    for (int round = 0; round < 150; ++round) {
        std::string bad = good;
        x = x * 1664525U + 1013904223U;
        const size_t at = idat + 4 + (x >> 8) % len;
        bad[at] = static_cast<char>(bad[at] ^ static_cast<char>(1 + (x >> 24) % 255));
        const std::string crc = test::be32(test::crc32(bad.substr(idat, 4 + len)));
        bad.replace(idat + 4 + len, 4, crc);
        try {
            decodeMapImage(bad, "fz.png", p_, 0.05, false, 0.65, 0.196);
        } catch (const InputError &) {
            ++refused;
        }
    }
    EXPECT_GT(refused, 100); // nearly every corruption breaks the checksum or the stream
}

TEST_F(MapIo, OnePixelMapLoads) {
    const OccupancyGrid g = loadMap(file("one.png", test::greyPng(1, 1, {255})), p_);
    EXPECT_EQ(g.meta.width, 1);
    EXPECT_EQ(g.meta.height, 1);
    EXPECT_EQ(g.cells, std::vector<Cell>{Cell::kFree});
}

TEST(MapIoDefault, EmbeddedOfficeMap) {
    const OccupancyGrid g = defaultMap(MapParams{});
    EXPECT_EQ(g.meta.name, "office");
    EXPECT_EQ(g.meta.sourcePath, "<embedded>/office.yaml");
    EXPECT_EQ(g.meta.width, 800);
    EXPECT_EQ(g.meta.height, 500);
    EXPECT_DOUBLE_EQ(g.meta.resolutionM, 0.05);
    EXPECT_DOUBLE_EQ(g.meta.originM.x, -5.0);
    EXPECT_DOUBLE_EQ(g.meta.originM.y, -3.0);
    EXPECT_EQ(g.at(0, 0), Cell::kUnknown);     // outside the building
    EXPECT_EQ(g.at(12, 100), Cell::kOccupied); // outer wall
    EXPECT_EQ(g.at(400, 250), Cell::kFree);    // corridor
    EXPECT_EQ(g.grey.size(), g.cells.size());
}

TEST(MapIoDefault, ProjectMapsMatchTheEmbeddedOne) {
    const OccupancyGrid file = loadMap(AG_SOURCE_DIR "/maps/office.yaml", MapParams{});
    const OccupancyGrid embedded = defaultMap(MapParams{});
    EXPECT_EQ(file.cells, embedded.cells);
    const OccupancyGrid cl = loadMap(AG_SOURCE_DIR "/maps/cluttered.yaml", MapParams{});
    EXPECT_EQ(cl.meta.width, 600);
    EXPECT_EQ(cl.meta.height, 450);
    int w = 0;
    int h = 0;
    const std::vector<uint8_t> gt = loadGreyImage(AG_SOURCE_DIR "/maps/cluttered_gt.png", w, h);
    EXPECT_EQ(w, 600);
    EXPECT_EQ(h, 450);
    EXPECT_EQ(gt.size(), 600U * 450U);
}

TEST_F(MapIo, LabelPngRoundTrip) {
    const std::vector<uint16_t> labels = {0, 1, 2, 65535, 300, 0};
    const std::string png = encodeLabelPng(labels, 3, 2);
    int w = 0;
    int h = 0;
    EXPECT_EQ(loadLabelImage(file("l.png", png), w, h), labels);
    EXPECT_EQ(w, 3);
    EXPECT_EQ(h, 2);
    // An 8-bit label image is accepted too.
    EXPECT_EQ(loadLabelImage(file("l8.png", test::greyPng(2, 1, {0, 7})), w, h), (std::vector<uint16_t>{0, 7}));
    // 16-bit PNG header: bit depth 16, grey.
    EXPECT_EQ(static_cast<int>(png[24]), 16);
    EXPECT_EQ(static_cast<int>(png[25]), 0);
    EXPECT_THROW(encodeLabelPng(labels, 4, 2), InternalError);
}

TEST_F(MapIo, LabelImageMustBeSingleChannel) {
    const std::string img = file("rgb.png", test::encodePng(1, 1, 3, 8, {1, 2, 3}));
    int w = 0;
    int h = 0;
    expectError<InputError>([&] { loadLabelImage(img, w, h); }, {img, "one channel"});
}

TEST_F(MapIo, GreyImageFlattensColourAndAlpha) {
    const std::string img =
        file("gt.png", test::encodePng(3, 1, 4, 8, {255, 255, 255, 255, 255, 255, 255, 0, 0, 0, 0, 255}));
    int w = 0;
    int h = 0;
    EXPECT_EQ(loadGreyImage(img, w, h), (std::vector<uint8_t>{255, 0, 0}));
}

// ------------------------------------------------------------------------------------------- bad inputs

TEST_F(MapIo, MissingFile) {
    const std::string f = dir_ + "/nope.yaml";
    expectError<InputError>([&] { loadMap(f, p_); }, {f, "not found"});
}

TEST_F(MapIo, Directory) {
    expectError<InputError>([&] { loadMap(dir_, p_); }, {dir_, "directory"});
}

TEST_F(MapIo, EmptyFile) {
    const std::string f = file("empty.png", "");
    expectError<InputError>([&] { loadMap(f, p_); }, {f, "empty"});
    const std::string y = file("empty.yaml", "");
    expectError<InputError>([&] { loadMap(y, p_); }, {y, "empty"});
}

TEST_F(MapIo, RandomBytes) {
    std::string bytes;
    uint32_t x = 12345;
    for (int i = 0; i < 4096; ++i) {
        x = x * 1103515245U + 12345U;
        bytes += static_cast<char>(x >> 24);
    }
    const std::string f = file("noise.png", bytes);
    expectError<InputError>([&] { loadMap(f, p_); }, {f});
    const std::string g = file("noise", bytes);
    expectError<InputError>([&] { loadMap(g, p_); }, {g});
}

TEST_F(MapIo, TruncatedPng) {
    const std::string full = test::greyPng(40, 40, std::vector<uint8_t>(1600, 254));
    for (size_t cut : {size_t{10}, size_t{30}, size_t{60}, full.size() / 2, full.size() - 5}) {
        const std::string f = file("cut.png", full.substr(0, cut));
        expectError<InputError>([&] { loadMap(f, p_); }, {f, "PNG"});
    }
}

TEST_F(MapIo, CorruptPngCrc) {
    std::string bytes = test::greyPng(4, 4, std::vector<uint8_t>(16, 254));
    bytes[45] = static_cast<char>(bytes[45] ^ 0x55); // inside IDAT
    const std::string f = file("crc.png", bytes);
    expectError<InputError>([&] { loadMap(f, p_); }, {f, "CRC"});
    // The header's own CRC too (fuzz_map_image found libpng printing "IHDR: CRC error" to stderr).
    std::string head = test::greyPng(4, 4, std::vector<uint8_t>(16, 254));
    head[30] = static_cast<char>(head[30] ^ 0x01);
    const std::string h = file("ihdr.png", head);
    ::testing::internal::CaptureStderr();
    expectError<InputError>([&] { loadMap(h, p_); }, {h, "IHDR chunk CRC"});
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

TEST_F(MapIo, CorruptPngPixelDataWithValidCrc) {
    // IDAT holds no valid zlib stream, but its CRC is right: only the decoder can notice.
    const std::string bytes = std::string("\x89PNG\r\n\x1a\n", 8) + test::pngIhdr(4, 4, 8, 0) +
                              test::pngChunk("IDAT", "garbage!") + test::pngChunk("IEND", "");
    const std::string f = file("z.png", bytes);
    expectError<InputError>([&] { loadMap(f, p_); }, {f});
}

TEST_F(MapIo, TextFileNamedPng) {
    const std::string f = file("text.png", "hello, I am not an image\n");
    expectError<InputError>([&] { loadMap(f, p_); }, {f, "not a PNG"});
}

TEST_F(MapIo, HugeHeaderRefusedBeforeDecoding) {
    // The header claims 100000 x 100000; the file is tiny. Must be refused on the header's word.
    const std::string bytes = std::string("\x89PNG\r\n\x1a\n", 8) + test::pngIhdr(100000, 100000, 8, 0) +
                              test::pngChunk("IDAT", test::zlibStored(std::string(100, '\0'))) +
                              test::pngChunk("IEND", "");
    const std::string f = file("huge.png", bytes);
    expectError<TooLargeError>([&] { loadMap(f, p_); }, {f, "100000 x 100000", "map.max_megapixels"});
    const std::string g = file("huge.pgm", "P5\n100000 100000\n255\n");
    expectError<TooLargeError>([&] { loadMap(g, p_); }, {g, "map.max_megapixels"});
}

TEST_F(MapIo, MemoryLimitRefusesCleanly) {
    MapParams small;
    small.maxMemoryGiB = 0.001; // ~5000 cells at the estimate
    const std::string f = file("m.png", test::greyPng(100, 100, std::vector<uint8_t>(10000, 254)));
    expectError<TooLargeError>([&] { loadMap(f, small); }, {f, "map.max_memory_gib"});
    MapParams fewMp;
    fewMp.maxMegapixels = 0.005;
    expectError<TooLargeError>([&] { loadMap(f, fewMp); }, {f, "map.max_megapixels"});
    EXPECT_NO_THROW(loadMap(f, p_));
}

TEST_F(MapIo, TruncatedPgm) {
    const std::string f = file("t.pgm", "P5\n10 10\n255\n" + std::string(50, 'x'));
    expectError<InputError>([&] { loadMap(f, p_); }, {f, "truncated"});
    const std::string g = file("t2.pgm", "P5\n10 ");
    expectError<InputError>([&] { loadMap(g, p_); }, {g});
    const std::string h = file("t3.pgm", "P2\n2 2\n255\n0 1 2\n");
    expectError<InputError>([&] { loadMap(h, p_); }, {h});
}

TEST_F(MapIo, ZeroSizePng) {
    const std::string bytes =
        std::string("\x89PNG\r\n\x1a\n", 8) + test::pngIhdr(0, 5, 8, 0) + test::pngChunk("IEND", "");
    const std::string f = file("zero.png", bytes);
    expectError<InputError>([&] { loadMap(f, p_); }, {f, "size"});
}

TEST_F(MapIo, YamlWithoutImage) {
    const std::string y = yaml("resolution: 0.05\n");
    expectError<InputError>([&] { loadMap(y, p_); }, {y, "'image'"});
}

TEST_F(MapIo, YamlImageMissing) {
    const std::string y = file("m.yaml", "image: gone.pgm\nresolution: 0.05\n");
    expectError<InputError>([&] { loadMap(y, p_); }, {y, "gone.pgm", "not found"});
}

TEST_F(MapIo, YamlImageCorrupt) {
    file("bad.pgm", "this is no image");
    const std::string y = file("m.yaml", "image: bad.pgm\nresolution: 0.05\n");
    expectError<InputError>([&] { loadMap(y, p_); }, {"bad.pgm"});
}

TEST_F(MapIo, YamlBadResolution) {
    for (const std::string v : {"-0.05", "0", "nan", ".nan", "NaN", "abc", "[1, 2]", "{a: 1}", "''", ".inf"}) {
        const std::string y = yaml("image: m.pgm\nresolution: " + v + "\n");
        expectError<InputError>([&] { loadMap(y, p_); }, {y, "'resolution'"});
    }
    const std::string y = yaml("image: m.pgm\n");
    expectError<InputError>([&] { loadMap(y, p_); }, {y, "'resolution'", "missing"});
}

TEST_F(MapIo, YamlUnknownMode) {
    const std::string y = yaml("image: m.pgm\nresolution: 0.05\nmode: fancy\n");
    expectError<InputError>([&] { loadMap(y, p_); }, {y, "'mode'", "fancy"});
}

TEST_F(MapIo, YamlThresholdsOutOfRangeOrCrossed) {
    for (const std::string line :
         {"occupied_thresh: 1.5", "occupied_thresh: -0.1", "free_thresh: 2", "free_thresh: -1"}) {
        const std::string y = yaml("image: m.pgm\nresolution: 0.05\n" + line + "\n");
        expectError<InputError>([&] { loadMap(y, p_); }, {y, line.substr(0, line.find(':')), "[0, 1]"});
    }
    const std::string y = yaml("image: m.pgm\nresolution: 0.05\noccupied_thresh: 0.2\nfree_thresh: 0.6\n");
    expectError<InputError>([&] { loadMap(y, p_); }, {y, "'free_thresh'", "'occupied_thresh'"});
}

TEST_F(MapIo, YamlWrongTypes) {
    struct Case {
        std::string body;
        std::string key;
    };
    for (const Case &c : std::vector<Case>{
             {"image: [a, b]\nresolution: 0.05\n", "'image'"},
             {"image: m.pgm\nresolution: 0.05\norigin: abc\n", "'origin'"},
             {"image: m.pgm\nresolution: 0.05\norigin: [1, x, 0]\n", "'origin[1]'"},
             {"image: m.pgm\nresolution: 0.05\norigin: [1, 2, 3, 4]\n", "'origin'"},
             {"image: m.pgm\nresolution: 0.05\nnegate: [1]\n", "'negate'"},
             {"image: m.pgm\nresolution: 0.05\nnegate: 2\n", "'negate'"},
             {"image: m.pgm\nresolution: 0.05\nmode: {a: 1}\n", "'mode'"},
             {"image: m.pgm\nresolution: 0.05\nfree_thresh: low\n", "'free_thresh'"},
         }) {
        const std::string y = yaml(c.body);
        expectError<InputError>([&] { loadMap(y, p_); }, {y, c.key});
    }
}

TEST_F(MapIo, YamlSyntaxErrorAndNonMap) {
    const std::string y = yaml("image: m.pgm\nresolution: [0.05\n");
    expectError<InputError>([&] { loadMap(y, p_); }, {y, "YAML"});
    const std::string z = yaml("- just\n- a list\n");
    expectError<InputError>([&] { loadMap(z, p_); }, {z});
}

TEST_F(MapIo, ImageFileErrorsInGtAndLabels) {
    int w = 0;
    int h = 0;
    const std::string f = dir_ + "/missing_gt.png";
    expectError<InputError>([&] { loadGreyImage(f, w, h); }, {f});
    const std::string t = file("t.png", "text");
    expectError<InputError>([&] { loadLabelImage(t, w, h); }, {t});
}

// ------------------------------------------------------------------------------------------- tests/data

TEST(MapIoData, GoodInputsLoad) {
    const std::string dir = AG_SOURCE_DIR "/tests/data/good/";
    const OccupancyGrid y = loadMap(dir + "two_rooms.yaml", MapParams{});
    EXPECT_EQ(y.meta.width, 40);
    EXPECT_EQ(y.meta.height, 20);
    EXPECT_DOUBLE_EQ(y.meta.resolutionM, 0.1);
    EXPECT_EQ(y.at(20, 10), Cell::kFree); // the door
    EXPECT_EQ(y.at(20, 5), Cell::kOccupied);
    EXPECT_EQ(y.at(0, 0), Cell::kUnknown);
    EXPECT_EQ(loadMap(dir + "two_rooms.png", MapParams{}, 0.1).cells, y.cells);
}

TEST(MapIoData, EveryBadMapIsRefusedNamingTheFile) {
    int checked = 0;
    for (const auto &e : fs::directory_iterator(AG_SOURCE_DIR "/tests/data/bad")) {
        const std::string path = e.path().string();
        const std::string name = e.path().filename().string();
        if (name.rfind("config_", 0) == 0) {
            continue;
        }
        ++checked;
        try {
            loadMap(path, MapParams{});
            ADD_FAILURE() << name << " was accepted";
        } catch (const TooLargeError &err) {
            EXPECT_NE(name.find("huge"), std::string::npos) << name << ": " << err.what();
            EXPECT_NE(std::string(err.what()).find(path), std::string::npos) << err.what();
        } catch (const InputError &err) {
            EXPECT_EQ(name.find("huge"), std::string::npos) << name << ": " << err.what();
            EXPECT_NE(std::string(err.what()).find(path), std::string::npos) << err.what();
        }
    }
    EXPECT_GE(checked, 20);
}

// ------------------------------------------------------------------------------------------- fs_util

TEST_F(MapIo, WriteFileAtomicLeavesNoTemporary) {
    const std::string f = dir_ + "/out.json";
    writeFileAtomic(f, "first");
    writeFileAtomic(f, "second");
    EXPECT_EQ(readFile(f), "second");
    int entries = 0;
    for (const auto &e : fs::directory_iterator(dir_)) {
        (void)e;
        ++entries;
    }
    EXPECT_EQ(entries, 1);
    writeFileAtomic(dir_ + "/empty", "");
    EXPECT_EQ(readFile(dir_ + "/empty"), "");
}

TEST_F(MapIo, WriteFileAtomicFailuresNameThePath) {
    const std::string blocker = file("plain_file", "x");
    const std::string under = blocker + "/out.json";
    expectError<OutputError>([&] { writeFileAtomic(under, "data"); }, {under, "not a directory"});
    expectError<OutputError>([&] { writeFileAtomic(dir_, "data"); }, {dir_, "directory"});
    const std::string gone = dir_ + "/no/such/dir/out.json";
    expectError<OutputError>([&] { writeFileAtomic(gone, "data"); }, {gone});
    EXPECT_EQ(readFile(blocker), "x");
}

TEST_F(MapIo, WriteFileAtomicUnwritableDirectory) {
    if (::geteuid() == 0) {
        GTEST_SKIP() << "running as root: permissions are not enforced";
    }
    const std::string ro = dir_ + "/ro";
    fs::create_directories(ro);
    fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
    expectError<OutputError>([&] { writeFileAtomic(ro + "/x", "data"); }, {ro + "/x"});
    expectError<OutputError>([&] { ensureDir(ro); }, {ro});
    fs::permissions(ro, fs::perms::owner_all);
}

TEST_F(MapIo, EnsureDir) {
    const std::string nested = dir_ + "/a/b/c";
    ensureDir(nested);
    EXPECT_TRUE(fs::is_directory(nested));
    ensureDir(nested); // exists: fine
    const std::string f = file("f", "x");
    expectError<OutputError>([&] { ensureDir(f); }, {f});
    expectError<OutputError>([&] { ensureDir(f + "/sub"); }, {f + "/sub", "not a directory"});
}

TEST_F(MapIo, ReadFileErrors) {
    expectError<InputError>([&] { readFile(dir_ + "/none"); }, {dir_ + "/none", "not found"});
    expectError<InputError>([&] { readFile(dir_); }, {dir_, "directory"});
    EXPECT_EQ(readFile(file("bin", std::string("a\0b", 3))), std::string("a\0b", 3));
}

} // namespace
} // namespace ag
