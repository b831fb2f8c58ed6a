#include "ag/errors.hpp"
#include "ag/params.hpp"
#include "unit/builders.hpp"

#include <filesystem>
#include <gtest/gtest.h>
#include <set>

namespace ag {
namespace {

namespace fs = std::filesystem;

/// Expects a UsageError whose message contains every part.
template <class F> void expectUsage(F f, std::initializer_list<std::string> parts) {
    try {
        f();
        ADD_FAILURE() << "no exception thrown";
    } catch (const UsageError &e) {
        const std::string msg = e.what();
        for (const std::string &p : parts) {
            EXPECT_NE(msg.find(p), std::string::npos) << "message '" << msg << "' lacks '" << p << "'";
        }
    } catch (const std::exception &e) {
        ADD_FAILURE() << "wrong exception type: " << e.what();
    }
}

class ParamsYaml : public ::testing::Test {
  protected:
    void SetUp() override { dir_ = test::tempDir("params"); }
    void TearDown() override { fs::remove_all(dir_); }
    std::string config(const std::string &body) {
        const std::string p = dir_ + "/c" + std::to_string(n_++) + ".yaml";
        test::writeBytes(p, body);
        return p;
    }
    std::string dir_;
    int n_ = 0;
    Params p_;
};

TEST(Params, TableKeysAreUniqueAndDotted) {
    Params p;
    std::set<std::string> keys;
    for (const ParamInfo &info : paramTable(p)) {
        EXPECT_TRUE(keys.insert(info.key).second) << info.key;
        EXPECT_NE(info.key.find('.'), std::string::npos) << info.key;
    }
    EXPECT_GE(keys.size(), 20U);
}

TEST(Params, SetParamParsesEachType) {
    Params p;
    setParam(p, "voronoi.clearance_m", "0.25");
    setParam(p, "voronoi.dead_end_rounds", "7");
    setParam(p, "areas.split_corridors", "true");
    EXPECT_DOUBLE_EQ(p.voronoi.clearanceM, 0.25);
    EXPECT_EQ(p.voronoi.deadEndRounds, 7);
    EXPECT_TRUE(p.areas.splitCorridors);
    expectUsage([&] { setParam(p, "voronoi.nope", "1"); }, {"voronoi.nope"});
    expectUsage([&] { setParam(p, "voronoi.clearance_m", "abc"); }, {"voronoi.clearance_m"});
    expectUsage([&] { setParam(p, "voronoi.clearance_m", "0"); }, {"voronoi.clearance_m", "range"});
    expectUsage([&] { setParam(p, "voronoi.dead_end_rounds", "2.5"); }, {"voronoi.dead_end_rounds"});
    expectUsage([&] { setParam(p, "areas.split_corridors", "maybe"); }, {"areas.split_corridors"});
    EXPECT_DOUBLE_EQ(p.voronoi.clearanceM, 0.25); // failed sets change nothing
    // Planning's tuning constants are parameters too (issue 14), with their ranges.
    setParam(p, "plan.link_candidates", "12");
    setParam(p, "areas.contact_span_px", "20");
    EXPECT_EQ(p.plan.linkCandidates, 12);
    EXPECT_DOUBLE_EQ(p.areas.contactSpanPx, 20.0);
    // The contact keys moved from plan.* to areas.* (contact passages are part of the Area Graph): the old names
    // still set them.
    setParam(p, "plan.contact_span_px", "30");
    EXPECT_DOUBLE_EQ(p.areas.contactSpanPx, 30.0);
    EXPECT_EQ(currentParamKey("plan.contact_node_px"), "areas.contact_node_px");
    EXPECT_EQ(currentParamKey("plan.link_candidates"), "plan.link_candidates");
    expectUsage([&] { setParam(p, "plan.link_candidates", "65"); }, {"plan.link_candidates", "range"});
    expectUsage([&] { setParam(p, "areas.contact_span_px", "0"); }, {"areas.contact_span_px", "range"});
    expectUsage([&] { setParam(p, "plan.contact_span_px", "0"); }, {"areas.contact_span_px", "range"});
    expectUsage([&] { setParam(p, "plan.straight_slack", "0.9"); }, {"plan.straight_slack", "range"});
}

TEST(Params, ValidateReportsEveryProblem) {
    Params p;
    EXPECT_NO_THROW(validate(p));
    p.voronoi.clearanceM = -1;
    p.rooms.neckRatio = 3;
    p.map.freeThresh = 0.9;
    p.map.occupiedThresh = 0.5;
    expectUsage([&] { validate(p); }, {"voronoi.clearance_m", "rooms.neck_ratio", "map.free_thresh"});
}

TEST(Params, ValuesRoundTripThroughSetParam) {
    Params p;
    p.voronoi.clearanceM = 0.3;
    p.plan.shorten = false;
    Params q;
    for (const auto &[key, value] : paramValues(p)) {
        setParam(q, key, value);
    }
    EXPECT_EQ(paramValues(q), paramValues(p));
}

TEST_F(ParamsYaml, LoadsSectionsOnTopOfDefaults) {
    const std::string c = config("voronoi:\n  clearance_m: 0.2\n  dead_end_rounds: 5\n"
                                 "areas: {split_corridors: True}\nrooms:\n# nothing here\n"
                                 "plan.robot_radius_m: 0.3\n");
    loadParamsYaml(p_, c);
    EXPECT_DOUBLE_EQ(p_.voronoi.clearanceM, 0.2);
    EXPECT_EQ(p_.voronoi.deadEndRounds, 5);
    EXPECT_TRUE(p_.areas.splitCorridors);
    EXPECT_DOUBLE_EQ(p_.plan.robotRadiusM, 0.3);
    EXPECT_DOUBLE_EQ(p_.voronoi.boundaryAlphaM, Params{}.voronoi.boundaryAlphaM); // untouched keys keep defaults
}

TEST_F(ParamsYaml, EmptyConfigChangesNothing) {
    loadParamsYaml(p_, config(""));
    loadParamsYaml(p_, config("# only a comment\n"));
    EXPECT_EQ(paramValues(p_), paramValues(Params{}));
}

TEST_F(ParamsYaml, EveryKeyOfTheTableIsAccepted) {
    Params ref;
    std::string body;
    std::string section;
    for (const auto &[key, value] : paramValues(ref)) {
        const std::string s = key.substr(0, key.find('.'));
        if (s != section) {
            body += s + ":\n";
            section = s;
        }
        body += "  " + key.substr(key.find('.') + 1) + ": " + value + "\n";
    }
    EXPECT_NO_THROW(loadParamsYaml(p_, config(body)));
    EXPECT_EQ(paramValues(p_), paramValues(ref));
}

TEST_F(ParamsYaml, UnknownSectionOrKey) {
    const std::string a = config("voronio:\n  clearance_m: 0.2\n");
    expectUsage([&] { loadParamsYaml(p_, a); }, {"config " + a, "'voronio'"});
    const std::string b = config("voronoi:\n  clearence_m: 0.2\n");
    expectUsage([&] { loadParamsYaml(p_, b); }, {"config " + b, "'voronoi.clearence_m'"});
    const std::string c = config("voronoi.nope: 1\n");
    expectUsage([&] { loadParamsYaml(p_, c); }, {"config " + c, "'voronoi.nope'"});
}

TEST_F(ParamsYaml, WrongTypes) {
    const std::string a = config("voronoi:\n  clearance_m: {value: 0.2}\n");
    expectUsage([&] { loadParamsYaml(p_, a); }, {"config " + a, "'voronoi.clearance_m'", "a map"});
    const std::string b = config("voronoi:\n  clearance_m: [0.2]\n");
    expectUsage([&] { loadParamsYaml(p_, b); }, {"config " + b, "'voronoi.clearance_m'", "a list"});
    const std::string c = config("voronoi:\n  clearance_m: wide\n");
    expectUsage([&] { loadParamsYaml(p_, c); }, {"config " + c, "'voronoi.clearance_m'"});
    const std::string d = config("voronoi: 0.2\n");
    expectUsage([&] { loadParamsYaml(p_, d); }, {"config " + d, "'voronoi'"});
    const std::string e = config("areas:\n  split_corridors: sometimes\n");
    expectUsage([&] { loadParamsYaml(p_, e); }, {"config " + e, "'areas.split_corridors'"});
    const std::string f = config("voronoi:\n  dead_end_rounds: 1.5\n");
    expectUsage([&] { loadParamsYaml(p_, f); }, {"config " + f, "'voronoi.dead_end_rounds'"});
    const std::string g = config("- voronoi\n");
    expectUsage([&] { loadParamsYaml(p_, g); }, {"config " + g});
}

TEST_F(ParamsYaml, OutOfRange) {
    const std::string a = config("voronoi:\n  clearance_m: -0.5\n");
    expectUsage([&] { loadParamsYaml(p_, a); }, {"config " + a, "'voronoi.clearance_m'", "range"});
    const std::string b = config("rooms:\n  neck_ratio: 1.5\n");
    expectUsage([&] { loadParamsYaml(p_, b); }, {"config " + b, "'rooms.neck_ratio'", "range"});
    const std::string c = config("voronoi:\n  dead_end_rounds: 1000\n");
    expectUsage([&] { loadParamsYaml(p_, c); }, {"config " + c, "'voronoi.dead_end_rounds'"});
    const std::string d = config("voronoi:\n  clearance_m: .nan\n");
    expectUsage([&] { loadParamsYaml(p_, d); }, {"config " + d, "'voronoi.clearance_m'"});
}

TEST_F(ParamsYaml, MissingFileAndBadSyntax) {
    const std::string missing = dir_ + "/none.yaml";
    expectUsage([&] { loadParamsYaml(p_, missing); }, {"config " + missing, "not found"});
    expectUsage([&] { loadParamsYaml(p_, dir_); }, {"config " + dir_});
    const std::string bad = config("voronoi: {clearance_m: 0.2\n");
    expectUsage([&] { loadParamsYaml(p_, bad); }, {"config " + bad, "YAML"});
}

TEST(ParamsYamlData, ShippedConfigsBehave) {
    Params p;
    loadParamsYaml(p, AG_SOURCE_DIR "/tests/data/good/config.yaml");
    EXPECT_DOUBLE_EQ(p.voronoi.clearanceM, 0.2);
    int checked = 0;
    for (const auto &e : fs::directory_iterator(AG_SOURCE_DIR "/tests/data/bad")) {
        const std::string name = e.path().filename().string();
        if (name.rfind("config_", 0) != 0) {
            continue;
        }
        ++checked;
        Params q;
        expectUsage([&] { loadParamsYaml(q, e.path().string()); }, {"config " + e.path().string(), "'"});
    }
    EXPECT_GE(checked, 6);
}

} // namespace
} // namespace ag
