// areagraph eval GT.png LABELS.png (issue 2): scores a label image against a ground truth; optionally the
// recall cap of a furnished map (--cap) and the room/corridor kinds (--gt-kinds with --areas).
#include "ag/errors.hpp"
#include "ag/eval.hpp"
#include "ag/map_io.hpp"
#include "ag/result_json.hpp"
#include "commands.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

namespace ag::cli {

namespace {

struct EvalOptions {
    std::string gt;
    std::string labels;
    bool json = false;
    int minPixels = 100;
    std::string gtFormat = "grey";
    std::string cap;
    std::string gtKinds;
    std::string areas;
};

std::string sizeText(int w, int h) {
    return std::to_string(w) + " x " + std::to_string(h);
}

std::string fixed4(double v) {
    if (!std::isfinite(v)) {
        return "n/a";
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.4f", v);
    return buf;
}

void evalCommand(const EvalOptions &opt) {
    GroundTruthRooms rooms;
    if (opt.gtFormat == "colour") {
        int gw = 0;
        int gh = 0;
        const std::vector<uint32_t> rgb = loadColourImage(opt.gt, gw, gh);
        rooms = groundTruthFromColour(rgb, gw, gh);
    } else {
        int gw = 0;
        int gh = 0;
        const std::vector<uint8_t> grey = loadGreyImage(opt.gt, gw, gh);
        rooms = groundTruthFromGrey(grey, gw, gh);
    }
    int lw = 0;
    int lh = 0;
    const std::vector<uint16_t> labels = loadLabelImage(opt.labels, lw, lh);
    if (rooms.width != lw || rooms.height != lh) {
        throw InputError("eval: " + opt.labels + ": label image is " + sizeText(lw, lh) + " but ground truth " +
                         opt.gt + " is " + sizeText(rooms.width, rooms.height));
    }
    const SegmentationDetail detail = scoreRooms(rooms, labels, opt.minPixels);
    const SegmentationScore &s = detail.score;
    nlohmann::json doc = scoreJson(s);
    std::string text = scoreText(s);

    if (!opt.cap.empty()) {
        const OccupancyGrid map = loadMap(opt.cap, MapParams{});
        if (map.meta.width != rooms.width || map.meta.height != rooms.height) {
            throw InputError("eval: " + opt.cap + ": map is " + sizeText(map.meta.width, map.meta.height) +
                             " but ground truth " + opt.gt + " is " + sizeText(rooms.width, rooms.height));
        }
        std::vector<uint8_t> freeMask(map.cells.size(), 0);
        for (size_t i = 0; i < map.cells.size(); ++i) {
            freeMask[i] = map.cells[i] == Cell::kFree ? 1 : 0;
        }
        const SegmentationScore cap = recallCap(rooms, freeMask, opt.minPixels);
        const double ofCap = cap.recallPixel > 0.0 ? s.recallPixel / cap.recallPixel : 0.0;
        doc["recall_cap_pixel"] = cap.recallPixel;
        doc["recall_cap_per_room"] = cap.recallPerRoom;
        doc["recall_pixel_of_cap"] = ofCap;
        text += "recall_cap_pixel " + fixed4(cap.recallPixel) + "\nrecall_cap_per_room " + fixed4(cap.recallPerRoom) +
                "\nrecall_pixel_of_cap " + fixed4(ofCap) + "\n";
    }

    if (!opt.gtKinds.empty()) {
        const std::vector<GtKindRoom> kinds = loadGtKinds(opt.gtKinds);
        const std::vector<int8_t> areaKinds = loadAreaKinds(opt.areas);
        const KindScore k = scoreKinds(rooms, detail, kinds, areaKinds, opt.gtKinds, opt.areas);
        doc["gt_corridors"] = k.gtCorridors;
        doc["corridors_right"] = k.corridorsRight;
        doc["corridor_kind_accuracy"] = k.corridorAccuracy; // null without GT corridors
        doc["rooms_as_corridor"] = k.roomsAsCorridor;
        text += "gt_corridors " + std::to_string(k.gtCorridors) + "\ncorridors_right " +
                std::to_string(k.corridorsRight) + "\ncorridor_kind_accuracy " + fixed4(k.corridorAccuracy) +
                "\nrooms_as_corridor " + std::to_string(k.roomsAsCorridor) + "\n";
    }

    if (opt.json) {
        std::cout << doc.dump() << '\n';
    } else {
        std::cout << text;
    }
}

} // namespace

void registerEval(CLI::App &app) {
    auto opt = std::make_shared<EvalOptions>();
    CLI::App *cmd = app.add_subcommand(
        "eval", "Score a label image (labels.png) against a ground-truth image: recall and precision per room "
                "and pixel-weighted, room F1; optionally the recall cap of a furnished map and the corridor kinds");
    cmd->add_option("GT", opt->gt, "ground-truth image (white = room space, rooms separated by black lines)")
        ->required();
    cmd->add_option("LABELS", opt->labels, "label image: 16-bit single channel, 0 = none, else segment id")->required();
    cmd->add_flag("--json", opt->json, "print one JSON object instead of name/value lines");
    cmd->add_option("--min-pixels", opt->minPixels, "ignore rooms and segments of at most this many pixels")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--gt-format", opt->gtFormat,
                    "grey: thresholded at 250, each white region a room (Bormann); colour: each region of one "
                    "colour, neither white nor black, a room")
        ->check(CLI::IsMember({"grey", "colour"}))
        ->capture_default_str();
    cmd->add_option("--cap", opt->cap,
                    "map (image or map YAML, loaded as `run` loads it) whose free cells bound the recall: print the "
                    "recall the ground truth restricted to them reaches");
    auto *kinds = cmd->add_option("--gt-kinds", opt->gtKinds,
                                  "generator ground truth (areagraph-floorgen JSON) with each room's kind: score "
                                  "corridors (needs --areas)");
    auto *areas =
        cmd->add_option("--areas", opt->areas, "areagraph.json of the run that wrote LABELS (needs --gt-kinds)");
    kinds->needs(areas);
    areas->needs(kinds);
    cmd->callback([opt]() { evalCommand(*opt); });
}

} // namespace ag::cli
