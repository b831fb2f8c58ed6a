// ag_floorgen: determinism, ground-truth consistency, size limits and feature coverage over the first 40 maps.
#include "floorgen.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <map>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>

namespace {

constexpr int kMaps = 40;
constexpr double kMaxMp = 2.0;

const std::vector<floorgen::GeneratedMap> &firstMaps() {
    static const std::vector<floorgen::GeneratedMap> maps = [] {
        std::vector<floorgen::GeneratedMap> v;
        for (int i = 0; i < kMaps; ++i)
            v.push_back(floorgen::generate(1, i, "", kMaxMp));
        return v;
    }();
    return maps;
}

bool sameMat(const cv::Mat &a, const cv::Mat &b) {
    return a.size() == b.size() && a.type() == b.type() && cv::countNonZero(a != b) == 0;
}

std::string slurp(const std::filesystem::path &p) {
    std::ifstream f(p, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

TEST(Floorgen, SameSeedAndIndexGiveIdenticalFiles) {
    const auto dir = std::filesystem::temp_directory_path() / "ag_floorgen_test";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir / "a");
    std::filesystem::create_directories(dir / "b");
    for (int i : {3, 12}) {
        const auto m1 = floorgen::generate(7, i);
        const auto m2 = floorgen::generate(7, i);
        floorgen::write(m1, dir / "a");
        floorgen::write(m2, dir / "b");
        for (const char *suffix : {".pgm", ".yaml", "_gt.png", "_gt.json"}) {
            const std::string a = slurp(dir / "a" / (m1.name + suffix)), b = slurp(dir / "b" / (m2.name + suffix));
            EXPECT_FALSE(a.empty()) << m1.name << suffix;
            EXPECT_EQ(a, b) << m1.name << suffix;
        }
    }
    // map i depends on (seed, i) only: the same as in the 40-map set, and different for another seed
    const auto m = floorgen::generate(1, 5);
    std::vector<floorgen::GeneratedMap> before;
    for (int i = 0; i < 5; ++i)
        before.push_back(floorgen::generate(1, i));
    const auto again = floorgen::generate(1, 5);
    EXPECT_TRUE(sameMat(m.pgm, again.pgm));
    EXPECT_TRUE(sameMat(m.gt, again.gt));
    EXPECT_EQ(m.meta.dump(), again.meta.dump());
    EXPECT_FALSE(sameMat(floorgen::generate(2, 5).pgm, m.pgm));
    EXPECT_EQ(m.name, "gen_s1_0005_" + m.family);
    std::filesystem::remove_all(dir);
}

TEST(Floorgen, YamlIsAMapServerDescription) {
    const auto m = floorgen::generate(1, 0);
    const std::string y = floorgen::yamlText(m);
    EXPECT_NE(y.find("image: " + m.name + ".pgm\n"), std::string::npos);
    EXPECT_NE(y.find("origin: [0.0, 0.0, 0.0]\n"), std::string::npos);
    EXPECT_NE(y.find("free_thresh: 0.196\n"), std::string::npos);
    EXPECT_NE(y.find("mode: trinary\n"), std::string::npos);
    const std::string p = floorgen::pgmBytes(m.pgm);
    EXPECT_EQ(p.rfind("P5\n" + std::to_string(m.pgm.cols) + " " + std::to_string(m.pgm.rows) + "\n255\n", 0), 0u);
}

void groundTruthRoomsAreOneComponentEach() {
    for (const auto &m : firstMaps()) {
        SCOPED_TRACE(m.name);
        ASSERT_EQ(m.pgm.type(), CV_8U);
        ASSERT_EQ(m.gt.size(), m.pgm.size());
        EXPECT_LE(static_cast<double>(m.pgm.total()), kMaxMp * 1e6);
        EXPECT_EQ(m.meta["width"], m.pgm.cols);
        EXPECT_EQ(m.meta["height"], m.pgm.rows);
        // only the three occupancy values; GT only 0/255; GT white only on free cells
        const int n = static_cast<int>(m.pgm.total());
        EXPECT_EQ(cv::countNonZero(m.pgm == 0) + cv::countNonZero(m.pgm == 254) + cv::countNonZero(m.pgm == 205), n);
        EXPECT_EQ(cv::countNonZero(m.gt == 0) + cv::countNonZero(m.gt == 255), n);
        EXPECT_EQ(cv::countNonZero((m.gt == 255) & (m.pgm != 254)), 0);
        // rooms touch in the map only through their doors (no wall leaks from rasterising or noise)
        EXPECT_EQ(m.meta["checks"]["unplanned_room_contacts"], 0);
        // and every room and corridor is reachable through doors from the others
        EXPECT_EQ(m.meta["checks"]["disconnected_parts"], 0);
        // walls at least 2 px
        EXPECT_GE(m.meta["features"]["wall_thickness_m"].get<double>() / m.resolution, 2.0);

        cv::Mat comp, stats, cents;
        const int nc = cv::connectedComponentsWithStats(m.gt >= 250, comp, stats, cents, 8, CV_32S);
        const auto &rooms = m.meta["rooms"];
        ASSERT_GE(rooms.size(), 2u);
        EXPECT_EQ(static_cast<int>(rooms.size()), nc - 1);
        std::set<int> seen;
        for (const auto &r : rooms) {
            const int x = r["point_px"][0], y = r["point_px"][1];
            ASSERT_TRUE(x >= 0 && y >= 0 && x < m.gt.cols && y < m.gt.rows);
            EXPECT_EQ(m.gt.at<std::uint8_t>(y, x), 255);
            const int k = comp.at<int>(y, x);
            EXPECT_TRUE(seen.insert(k).second) << "two rooms in one component";
            EXPECT_GT(stats.at<int>(k, cv::CC_STAT_AREA), 100); // areagraph eval keeps rooms over 100 px
            EXPECT_NEAR(r["area_m2"].get<double>(), stats.at<int>(k, cv::CC_STAT_AREA) * m.resolution * m.resolution,
                        1e-2);
            const std::string kind = r["kind"];
            EXPECT_TRUE(kind == "room" || kind == "corridor");
        }
    }
}

void cracksAreFreeButJoinNoRooms() {
    int cracks = 0;
    for (const auto &m : firstMaps()) {
        SCOPED_TRACE(m.name);
        cv::Mat comp;
        cv::connectedComponents(m.gt >= 250, comp, 8, CV_32S);
        const double wall = m.meta["features"]["outer_wall_thickness_m"].get<double>() / m.resolution;
        for (const auto &c : m.meta["features"]["cracks"]) {
            ++cracks;
            const int x = c["point_px"][0], y = c["point_px"][1];
            ASSERT_TRUE(x >= 0 && y >= 0 && x < m.gt.cols && y < m.gt.rows);
            EXPECT_EQ(m.pgm.at<std::uint8_t>(y, x), 254);
            EXPECT_EQ(m.gt.at<std::uint8_t>(y, x), 0);
            // free cells near the crack reach two different GT rooms: the crack opens the wall, the GT stays split
            const int R = static_cast<int>(wall) + 6;
            std::set<int> rooms;
            std::vector<cv::Point> todo{{x, y}};
            cv::Mat seen(m.gt.size(), CV_8U, cv::Scalar(0));
            seen.at<std::uint8_t>(y, x) = 1;
            while (!todo.empty()) {
                const cv::Point q = todo.back();
                todo.pop_back();
                if (comp.at<int>(q) > 0)
                    rooms.insert(comp.at<int>(q));
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) {
                        const cv::Point r{q.x + dx, q.y + dy};
                        if (std::abs(r.x - x) > R || std::abs(r.y - y) > R || r.x < 0 || r.y < 0 || r.x >= m.gt.cols ||
                            r.y >= m.gt.rows || seen.at<std::uint8_t>(r) || m.pgm.at<std::uint8_t>(r) != 254)
                            continue;
                        seen.at<std::uint8_t>(r) = 1;
                        todo.push_back(r);
                    }
            }
            EXPECT_GE(rooms.size(), 2u) << "crack at " << x << "," << y;
        }
    }
    EXPECT_GT(cracks, 0);
}

void familiesAndFeaturesAllOccur() {
    std::map<std::string, int> fam;
    std::set<double> res;
    int rotated = 0, cracked = 0, jagged = 0, specks = 0, patches = 0, rays = 0, furniture = 0, open = 0, full = 0,
        neighbour = 0, exterior = 0, racks = 0, partitions = 0, corridors = 0;
    double dmin = 1e9, dmax = 0, cmin = 1e9, cmax = 0, smin = 1e9, smax = 0;
    for (const auto &m : firstMaps()) {
        const auto &f = m.meta["features"];
        ++fam[m.family];
        res.insert(m.resolution);
        const double rot = f["rotation_deg"];
        rotated += std::fmod(rot, 90.0) != 0.0;
        cracked += !f["cracks"].empty();
        jagged += f["noise"]["jagged"].get<bool>();
        specks += f["noise"]["specks"].get<int>() > 0;
        patches += f["noise"]["unknown_patches"].get<int>() > 0;
        rays += f["rays"].get<int>() > 0;
        furniture += f["furniture"].get<int>() > 0;
        open += f["open_sides"].get<int>();
        full += f["full_width_doors"].get<int>();
        neighbour += f["neighbour_doors"].get<int>();
        exterior += f["exterior_doors"].get<int>();
        racks += f["racks"].get<int>();
        partitions += f["partitions"].get<int>();
        for (double w : f["door_widths_m"]) {
            dmin = std::min(dmin, w);
            dmax = std::max(dmax, w);
            EXPECT_GE(w, 0.55) << m.name;
            EXPECT_LE(w, 2.0 + 1e-9) << m.name;
        }
        for (double w : f["corridor_widths_m"])
            cmin = std::min(cmin, w), cmax = std::max(cmax, w);
        smin = std::min(smin, f["rect_room_side_m"][0].get<double>());
        smax = std::max(smax, f["rect_room_side_m"][1].get<double>());
        for (const auto &r : m.meta["rooms"])
            corridors += r["kind"] == "corridor";
    }
    EXPECT_EQ(fam.size(), floorgen::families().size());
    for (const auto &name : floorgen::families())
        EXPECT_GE(fam[name], 1) << name;
    EXPECT_GE(res.size(), 4u);
    for (int c : {rotated, cracked, jagged, specks, patches, rays, furniture, open, full, neighbour, exterior, racks,
                  partitions, corridors})
        EXPECT_GT(c, 0);
    EXPECT_LT(dmin, 0.75);
    EXPECT_GE(dmax, 1.6);
    EXPECT_LT(cmin, 1.4);
    EXPECT_GT(cmax, 3.0);
    EXPECT_LE(smin, 2.5);
    EXPECT_GE(smax, 15.0);
}

// The first 40 maps of seed 1, generated once: ground truth, cracks, feature coverage.
TEST(Floorgen, FirstFortyMaps) {
    {
        SCOPED_TRACE("ground truth rooms are one component each");
        groundTruthRoomsAreOneComponentEach();
    }
    {
        SCOPED_TRACE("cracks are free but join no rooms");
        cracksAreFreeButJoinNoRooms();
    }
    {
        SCOPED_TRACE("families and features all occur");
        familiesAndFeaturesAllOccur();
    }
}

TEST(Floorgen, MaxMegapixelsIsRespectedAndBadInputsThrow) {
    const auto m = floorgen::generate(1, 5, "warehouse", 0.3);
    EXPECT_LE(static_cast<double>(m.pgm.total()), 0.3e6);
    EXPECT_EQ(m.family, "warehouse");
    EXPECT_THROW(floorgen::generate(1, 0, "castle"), std::invalid_argument);
    EXPECT_THROW(floorgen::generate(1, 0, "", 0.0), std::invalid_argument);
}

} // namespace
