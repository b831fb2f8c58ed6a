// areagraph eval GT.png LABELS.png (issue 2): scores a label image against a ground truth.
#include "ag/errors.hpp"
#include "ag/eval.hpp"
#include "ag/map_io.hpp"
#include "ag/result_json.hpp"
#include "commands.hpp"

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
};

void evalCommand(const EvalOptions &opt) {
    int gw = 0;
    int gh = 0;
    const std::vector<uint8_t> gt = loadGreyImage(opt.gt, gw, gh);
    int lw = 0;
    int lh = 0;
    const std::vector<uint16_t> labels = loadLabelImage(opt.labels, lw, lh);
    if (gw != lw || gh != lh) {
        throw InputError("eval: " + opt.labels + ": label image is " + std::to_string(lw) + " x " + std::to_string(lh) +
                         " but ground truth " + opt.gt + " is " + std::to_string(gw) + " x " + std::to_string(gh));
    }
    const SegmentationScore s = scoreSegmentation(gt, labels, gw, gh, opt.minPixels);
    if (opt.json) {
        std::cout << scoreJson(s).dump() << '\n';
    } else {
        std::cout << scoreText(s);
    }
}

} // namespace

void registerEval(CLI::App &app) {
    auto opt = std::make_shared<EvalOptions>();
    CLI::App *cmd = app.add_subcommand(
        "eval", "Score a label image (labels.png) against a ground-truth image: recall and precision per room "
                "and pixel-weighted");
    cmd->add_option("GT", opt->gt, "ground-truth image (white = room space, rooms separated by black lines)")
        ->required();
    cmd->add_option("LABELS", opt->labels, "label image: 16-bit single channel, 0 = none, else segment id")->required();
    cmd->add_flag("--json", opt->json, "print one JSON object instead of name/value lines");
    cmd->add_option("--min-pixels", opt->minPixels, "ignore rooms and segments of at most this many pixels")
        ->check(CLI::NonNegativeNumber);
    cmd->callback([opt]() { evalCommand(*opt); });
}

} // namespace ag::cli
