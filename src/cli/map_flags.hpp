#pragma once
// The map and parameter flags of every command that reads a map (run, plan, bench-plan, sweep), defined once:
// --resolution, --door-width, --corridor-width, --config, --set. Also the default output folder of a map.
#include "ag/params.hpp"
#include "ag/types.hpp"

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace ag::cli {

/// Values of the shared map and parameter flags, filled by CLI11 (addMapFlags).
struct MapFlags {
    std::string config;            ///< --config FILE (YAML mirroring Params); "" = none
    std::vector<std::string> sets; ///< --set KEY=VALUE, applied in order after everything else
    double resolutionM = 0.0;      ///< --resolution of a bare image [m/cell]; 0 = map.default_resolution_m
    double doorWidthM = 0.0;       ///< --door-width [m], used when given
    double corridorWidthM = 0.0;   ///< --corridor-width [m], used when given
    std::string setExample = "voronoi.clearance_m=0.2"; ///< shown when a --set entry has no '='
    const CLI::Option *resolutionOpt = nullptr;         ///< set by addMapFlags; null = never given
    const CLI::Option *doorOpt = nullptr;
    const CLI::Option *corridorOpt = nullptr;

    [[nodiscard]] bool resolutionGiven() const { return resolutionOpt != nullptr && resolutionOpt->count() > 0; }
    [[nodiscard]] bool doorGiven() const { return doorOpt != nullptr && doorOpt->count() > 0; }
    [[nodiscard]] bool corridorGiven() const { return corridorOpt != nullptr && corridorOpt->count() > 0; }
};

/// Registers --config, --set, --resolution, --door-width and --corridor-width on `cmd`, bound to `f` (which must
/// outlive parsing). `setExample` is a KEY=VALUE shown in the help and in errors.
void addMapFlags(CLI::App *cmd, MapFlags &f, const std::string &setExample);

/// Checks the flag values themselves (finite; --resolution > 0, widths >= 0). @throws UsageError naming the flag.
void checkMapFlags(const MapFlags &f);

/// The effective parameters, in this order: defaults, --config, --door-width / --corridor-width, `extra` (a
/// command's own parameter flags, e.g. plan's --robot-radius), every --set from left to right; then validate().
/// Checks the flags first (checkMapFlags). @throws UsageError naming the flag, file or key.
Params paramsFromFlags(const MapFlags &f, const std::function<void(Params &)> &extra = {});

/// Loads MAP (the embedded office map when empty) with --resolution for a bare image; logs a note when
/// --resolution is given for a map YAML, whose resolution wins. @throws InputError / TooLargeError.
OccupancyGrid loadMapWithFlags(const std::string &map, const MapFlags &f, const Params &p);

/// The given flags as `run` arguments, in the order above (what `sweep` passes to every job).
std::vector<std::string> mapFlagArgs(const MapFlags &f);

/// Folder name of a map's default output folder `out/<name>/`: the map's name, or `<parent>_<name>` when the
/// name is generic (`map`, `my_map`: as many ROS maps are called), <parent> being the YAML's folder.
std::string defaultOutName(const MapMeta &meta);

/// The output folder of a command: `given` (trailing '/' dropped), or `out/<defaultOutName>`. The default folder
/// is refused when it holds another map's results (its areagraph.json's map.source is another file).
/// @param[in] command  the command name for the message ("run", "plan", ...)
/// @throws OutputError naming the folder and the other map, saying to pass -o.
std::string outputFolder(const std::string &given, const MapMeta &meta, const std::string &command);

} // namespace ag::cli
