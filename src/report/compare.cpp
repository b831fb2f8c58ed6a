// The comparing gallery's images: areas matched to a reference run by overlap, drawn in stable colours.
#include "ag/report/compare.hpp"

#include "ag/errors.hpp"
#include "ag/fs_util.hpp"
#include "ag/image_io.hpp"
#include "ag/map_io.hpp"
#include "ag/params.hpp"
#include "html_util.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace ag::report {

namespace {

namespace fs = std::filesystem;
using detail::field;
using detail::text;
using nlohmann::json;

// Light, mutually distinct fills (dark walls and borders stay readable on all of them).
constexpr std::array<std::array<uint8_t, 3>, 16> kPalette = {{{141, 211, 199},
                                                              {255, 237, 111},
                                                              {190, 186, 218},
                                                              {251, 128, 114},
                                                              {128, 177, 211},
                                                              {253, 180, 98},
                                                              {179, 222, 105},
                                                              {252, 205, 229},
                                                              {188, 128, 189},
                                                              {204, 235, 197},
                                                              {166, 206, 227},
                                                              {255, 255, 179},
                                                              {202, 178, 214},
                                                              {178, 223, 138},
                                                              {251, 154, 153},
                                                              {253, 191, 111}}};

// The longer side of a comparison image: small maps are enlarged (whole cells), large ones reduced to this.
constexpr int kMinSide = 480;
constexpr int kMaxSide = 1200;

struct Crop {
    int x = 0;
    int y = 0;
    int w = 0;
    int h = 0;
};

/// The labelled region of the reference plus a margin, inside the image.
Crop cropOf(const std::vector<uint16_t> &labels, int w, int h) {
    int x0 = w;
    int y0 = h;
    int x1 = -1;
    int y1 = -1;
    for (int r = 0; r < h; ++r) {
        for (int c = 0; c < w; ++c) {
            if (labels[static_cast<size_t>(r) * w + c] != 0) {
                x0 = std::min(x0, c);
                x1 = std::max(x1, c);
                y0 = std::min(y0, r);
                y1 = std::max(y1, r);
            }
        }
    }
    if (x1 < 0) {
        return {0, 0, w, h};
    }
    const int m = std::max(3, std::max(x1 - x0, y1 - y0) / 25);
    x0 = std::max(0, x0 - m);
    y0 = std::max(0, y0 - m);
    x1 = std::min(w - 1, x1 + m);
    y1 = std::min(h - 1, y1 + m);
    return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

/// The comparison image of one run: map grey where there is no area, areas in their slots' colours, a dark line
/// where two areas meet; cropped, then scaled by whole pixels (nearest) so cells stay crisp.
cv::Mat drawRun(const std::vector<uint16_t> &labels, const std::vector<int> &slots, const std::vector<uint8_t> &grey,
                int w, int h, const Crop &crop) {
    cv::Mat img(crop.h, crop.w, CV_8UC3);
    for (int r = 0; r < crop.h; ++r) {
        auto *row = img.ptr<cv::Vec3b>(r);
        for (int c = 0; c < crop.w; ++c) {
            const int x = crop.x + c;
            const int y = crop.y + r;
            const size_t i = static_cast<size_t>(y) * w + x;
            const uint16_t l = labels[i];
            if (l == 0) {
                const uint8_t g = grey.size() == labels.size() ? grey[i] : 60;
                row[c] = cv::Vec3b(g, g, g);
                continue;
            }
            const bool edge = (x + 1 < w && labels[i + 1] != 0 && labels[i + 1] != l) ||
                              (y + 1 < h && labels[i + w] != 0 && labels[i + w] != l);
            const auto rgb = slotColour(l < slots.size() ? slots[l] : -1);
            row[c] = edge ? cv::Vec3b(70, 70, 70) : cv::Vec3b(rgb[0], rgb[1], rgb[2]); // RGB, as encodePng takes
        }
    }
    const int side = std::max(crop.w, crop.h);
    if (side < kMinSide) {
        const int f = (kMinSide + side - 1) / side;
        cv::resize(img, img, cv::Size(crop.w * f, crop.h * f), 0, 0, cv::INTER_NEAREST);
    } else if (side > kMaxSide) {
        const double f = static_cast<double>(kMaxSide) / side;
        cv::resize(img, img,
                   cv::Size(std::max(1, static_cast<int>(crop.w * f)), std::max(1, static_cast<int>(crop.h * f))), 0, 0,
                   cv::INTER_NEAREST);
    }
    return img;
}

struct Labels {
    std::vector<uint16_t> px;
    int w = 0;
    int h = 0;
};

bool readLabels(const std::string &path, Labels &out) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) {
        return false;
    }
    try {
        out.px = loadLabelImage(path, out.w, out.h);
    } catch (const Error &) {
        return false;
    }
    return out.w > 0 && out.h > 0 && out.px.size() == static_cast<size_t>(out.w) * out.h;
}

} // namespace

std::vector<int> matchToReference(const std::vector<uint16_t> &reference, const std::vector<uint16_t> &run) {
    uint16_t refMax = 0;
    uint16_t runMax = 0;
    for (const uint16_t v : reference) {
        refMax = std::max(refMax, v);
    }
    for (const uint16_t v : run) {
        runMax = std::max(runMax, v);
    }
    std::map<std::pair<uint16_t, uint16_t>, long> overlap; // (run label, reference label) -> cells
    const size_t n = std::min(reference.size(), run.size());
    for (size_t i = 0; i < n; ++i) {
        if (run[i] != 0 && reference[i] != 0) {
            ++overlap[{run[i], reference[i]}];
        }
    }
    std::vector<int> bestRef(runMax + 1u, 0);
    std::vector<long> bestCells(runMax + 1u, 0);
    for (const auto &[key, cells] : overlap) { // ascending reference label: ties go to the lower one
        if (cells > bestCells[key.first]) {
            bestCells[key.first] = cells;
            bestRef[key.first] = key.second;
        }
    }
    // A reference area goes to the run area that overlaps it most (ties: the lower label).
    std::vector<int> owner(refMax + 1u, 0);
    std::vector<long> ownerCells(refMax + 1u, 0);
    for (int k = 1; k <= runMax; ++k) {
        const int r = bestRef[static_cast<size_t>(k)];
        if (r > 0 && bestCells[static_cast<size_t>(k)] > ownerCells[static_cast<size_t>(r)]) {
            owner[static_cast<size_t>(r)] = k;
            ownerCells[static_cast<size_t>(r)] = bestCells[static_cast<size_t>(k)];
        }
    }
    std::vector<int> slots(runMax + 1u, -1);
    int fresh = refMax + 1;
    for (int k = 1; k <= runMax; ++k) {
        const int r = bestRef[static_cast<size_t>(k)];
        slots[static_cast<size_t>(k)] = r > 0 && owner[static_cast<size_t>(r)] == k ? r : fresh++;
    }
    return slots;
}

std::array<uint8_t, 3> slotColour(int slot) {
    if (slot < 0) {
        return {200, 200, 200};
    }
    return kPalette[static_cast<size_t>(slot) % kPalette.size()];
}

int addComparisonImages(json &results, const std::string &dir) {
    if (!field(results, "jobs").is_array()) {
        return 0;
    }
    json &jobs = results["jobs"];
    std::map<std::string, size_t> reference; // map -> job index (into jobs)
    auto labelsPath = [&](const json &row) {
        return (fs::path(dir) / text(field(row, "dir")) / "labels.png").string();
    };
    for (size_t i = 0; i < jobs.size(); ++i) {
        const std::string map = text(field(jobs[i], "map"));
        std::error_code ec;
        if (text(field(jobs[i], "status")) == "ok" && !reference.count(map) &&
            fs::is_regular_file(labelsPath(jobs[i]), ec)) {
            reference[map] = i;
        }
    }
    int written = 0;
    for (const auto &[map, ri] : reference) {
        Labels ref;
        if (!readLabels(labelsPath(jobs[ri]), ref)) {
            continue;
        }
        const Crop crop = cropOf(ref.px, ref.w, ref.h);
        const std::string refId = text(field(jobs[ri], "id"));
        std::vector<uint8_t> grey;
        bool greyTried = false;
        for (json &row : jobs) {
            if (text(field(row, "map")) != map || text(field(row, "status")) != "ok") {
                continue;
            }
            const fs::path jobDir = fs::path(dir) / text(field(row, "dir"));
            const std::string cmp = (jobDir / "cmp.png").string();
            std::string have;
            try {
                have = readFile((jobDir / "cmp.ref").string());
            } catch (const Error &) {
                have.clear();
            }
            std::error_code ec;
            if (have == refId && fs::is_regular_file(cmp, ec)) {
                row["files"]["cmp"] = "cmp.png";
                row["cmp_ref"] = refId;
                continue;
            }
            Labels run;
            if (!readLabels(labelsPath(row), run) || run.w != ref.w || run.h != ref.h) {
                continue;
            }
            if (!greyTried) {
                // The map itself under the areas (walls, unknown space); without it the gaps stay dark grey.
                greyTried = true;
                try {
                    const OccupancyGrid g = loadMap(text(field(row, "map_path")), MapParams{});
                    if (g.meta.width == ref.w && g.meta.height == ref.h) {
                        grey = g.grey;
                    }
                } catch (const Error &) {
                    grey.clear();
                }
            }
            const cv::Mat img = drawRun(run.px, matchToReference(ref.px, run.px), grey, ref.w, ref.h, crop);
            Image picture{img.cols, img.rows, 3, 8, std::vector<uint8_t>(img.data, img.data + img.total() * 3)};
            try {
                writeFileAtomic(cmp, encodePng(picture)); // the tool's one PNG writer (ag/image_io.hpp)
                writeFileAtomic((jobDir / "cmp.ref").string(), refId);
            } catch (const Error &) {
                continue; // the cell keeps its thumbnail
            }
            row["files"]["cmp"] = "cmp.png";
            row["cmp_ref"] = refId;
            ++written;
        }
    }
    return written;
}

} // namespace ag::report
