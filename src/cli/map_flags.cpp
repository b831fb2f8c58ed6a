// The shared map and parameter flags (map_flags.hpp) and the default output folder.
#include "map_flags.hpp"

#include "ag/errors.hpp"
#include "ag/map_io.hpp"
#include "cli_util.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace ag::cli {

namespace {

namespace fs = std::filesystem;

void checkValue(const char *flag, double v, bool allowZero) {
    if (!std::isfinite(v) || v < 0.0 || (!allowZero && v == 0.0)) {
        throw UsageError(std::string(flag) + ": value " + fmt(v, 6) + " must be " + (allowZero ? ">= 0" : "> 0"));
    }
}

/// The option's value as the user wrote it (CLI11 keeps the text), else the parsed number.
std::string given(const CLI::Option *o, double v) {
    const std::vector<std::string> &r = o->results();
    return r.empty() ? fmt(v, 9) : r.back();
}

/// True when `a` and `b` name the same map file (same text, or the same existing file).
bool sameSource(const std::string &a, const std::string &b) {
    if (a == b) {
        return true;
    }
    std::error_code ec;
    return fs::exists(a, ec) && fs::exists(b, ec) && fs::equivalent(a, b, ec) && !ec;
}

} // namespace

void addMapFlags(CLI::App *cmd, MapFlags &f, const std::string &setExample) {
    f.setExample = setExample;
    cmd->add_option("--config", f.config, "YAML configuration mirroring the parameter structs");
    cmd->add_option("--set", f.sets,
                    "override one parameter, KEY=VALUE (e.g. " + setExample +
                        "); repeatable, applied in order after --config")
        ->allow_extra_args(false);
    f.resolutionOpt =
        cmd->add_option("--resolution", f.resolutionM, "resolution of a bare image [m/cell] (default 0.05)");
    f.doorOpt =
        cmd->add_option("--door-width", f.doorWidthM, "widest door [m] (sets rooms.door_width_m; default: derived)");
    f.corridorOpt = cmd->add_option("--corridor-width", f.corridorWidthM,
                                    "narrowest corridor [m] (sets rooms.corridor_width_m; default: derived)");
}

void checkMapFlags(const MapFlags &f) {
    if (f.resolutionGiven()) {
        checkValue("--resolution", f.resolutionM, false);
    }
    if (f.doorGiven()) {
        checkValue("--door-width", f.doorWidthM, true);
    }
    if (f.corridorGiven()) {
        checkValue("--corridor-width", f.corridorWidthM, true);
    }
}

Params paramsFromFlags(const MapFlags &f, const std::function<void(Params &)> &extra) {
    checkMapFlags(f);
    Params p;
    if (!f.config.empty()) {
        loadParamsYaml(p, f.config);
    }
    if (f.doorGiven()) {
        setParam(p, "rooms.door_width_m", fmt(f.doorWidthM, 9));
    }
    if (f.corridorGiven()) {
        setParam(p, "rooms.corridor_width_m", fmt(f.corridorWidthM, 9));
    }
    if (extra) {
        extra(p);
    }
    applySets(p, f.sets, f.setExample);
    validate(p);
    return p;
}

OccupancyGrid loadMapWithFlags(const std::string &map, const MapFlags &f, const Params &p) {
    const double res = f.resolutionGiven() ? f.resolutionM : 0.0;
    OccupancyGrid grid = map.empty() ? defaultMap(p.map) : loadMap(map, p.map, res);
    if (f.resolutionGiven() && grid.meta.resolutionM != f.resolutionM) {
        logLine("note: --resolution " + fmt(f.resolutionM, 4) + " ignored, the map YAML gives " +
                fmt(grid.meta.resolutionM, 4) + " m/cell");
    }
    return grid;
}

std::vector<std::string> mapFlagArgs(const MapFlags &f) {
    std::vector<std::string> args;
    if (!f.config.empty()) {
        args.insert(args.end(), {"--config", f.config});
    }
    if (f.resolutionGiven()) {
        args.insert(args.end(), {"--resolution", given(f.resolutionOpt, f.resolutionM)});
    }
    if (f.doorGiven()) {
        args.insert(args.end(), {"--door-width", given(f.doorOpt, f.doorWidthM)});
    }
    if (f.corridorGiven()) {
        args.insert(args.end(), {"--corridor-width", given(f.corridorOpt, f.corridorWidthM)});
    }
    for (const std::string &kv : f.sets) {
        args.insert(args.end(), {"--set", kv});
    }
    return args;
}

std::string defaultOutName(const MapMeta &meta) {
    if (meta.name != "map" && meta.name != "my_map") {
        return meta.name;
    }
    // Many ROS maps are saved as map.yaml in a folder named after the place; the folder tells them apart.
    std::error_code ec;
    const fs::path abs = meta.sourcePath.empty() ? fs::path() : fs::absolute(meta.sourcePath, ec);
    const std::string parent = ec ? std::string() : abs.parent_path().filename().string();
    return parent.empty() || parent == "." || parent == ".." ? meta.name : parent + "_" + meta.name;
}

std::string outputFolder(const std::string &givenDir, const MapMeta &meta, const std::string &command) {
    std::string dir = givenDir.empty() ? "out/" + defaultOutName(meta) : givenDir;
    while (dir.size() > 1 && dir.back() == '/') {
        dir.pop_back();
    }
    if (!givenDir.empty()) {
        return dir; // chosen by the user: written over like any file they name
    }
    const fs::path doc = fs::path(dir) / "areagraph.json";
    std::error_code ec;
    if (!fs::exists(doc, ec)) {
        return dir;
    }
    std::string other = "an unreadable areagraph.json";
    try {
        std::ifstream in(doc, std::ios::binary);
        std::ostringstream os;
        os << in.rdbuf();
        const nlohmann::json j = nlohmann::json::parse(os.str());
        const nlohmann::json &src = j.at("map").at("source");
        if (src.is_string()) {
            if (sameSource(src.get<std::string>(), meta.sourcePath)) {
                return dir;
            }
            other = "the results of another map (" + src.get<std::string>() + ")";
        }
    } catch (const std::exception &) {
        // Not an areagraph.json this tool wrote: refused like another map's results.
    }
    throw OutputError(command + ": " + dir + ": holds " + other + "; pass -o DIR to choose the output folder for " +
                      (meta.sourcePath.empty() ? meta.name : meta.sourcePath));
}

} // namespace ag::cli
