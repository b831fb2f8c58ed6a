#include "ag/eval.hpp"

#include "ag/errors.hpp"
#include "ag/image_io.hpp"
#include "netpbm.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>
#include <unordered_map>

namespace ag {

namespace {

size_t pixelCount(int width, int height) {
    return static_cast<size_t>(std::max(width, 0)) * static_cast<size_t>(std::max(height, 0));
}

std::string err(const std::string &file, const std::string &what) {
    return "eval: " + file + ": " + what;
}

std::string readWholeFile(const std::string &path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) {
        throw InputError(err(path, "cannot open the file"));
    }
    std::ostringstream os;
    os << f.rdbuf();
    if (f.bad()) {
        throw InputError(err(path, "cannot read the file"));
    }
    return os.str();
}

nlohmann::json parseJsonFile(const std::string &path) {
    const std::string text = readWholeFile(path);
    nlohmann::json doc = nlohmann::json::parse(text, nullptr, false);
    if (doc.is_discarded()) {
        throw InputError(err(path, "not valid JSON"));
    }
    if (!doc.is_object()) {
        throw InputError(err(path, "not a JSON object"));
    }
    return doc;
}

bool isInt(const nlohmann::json &j) {
    return j.is_number_integer() || j.is_number_unsigned();
}

} // namespace

GroundTruthRooms groundTruthFromGrey(const std::vector<uint8_t> &gt, int width, int height) {
    const size_t n = pixelCount(width, height);
    if (gt.size() != n) {
        throw InputError("eval: ground truth has " + std::to_string(gt.size()) + " pixels, not " +
                         std::to_string(width) + " x " + std::to_string(height));
    }
    GroundTruthRooms out;
    out.width = std::max(width, 0);
    out.height = std::max(height, 0);
    if (n == 0) {
        return out;
    }
    // Ground-truth rooms: white regions after thresholding at 250 (cv::threshold THRESH_BINARY keeps v > 250),
    // each 8-connected region one room, as in the benchmark's evaluation code.
    cv::Mat white(height, width, CV_8UC1);
    auto *wp = white.ptr<uint8_t>();
    for (size_t i = 0; i < n; ++i) {
        wp[i] = gt[i] > 250 ? 255 : 0;
    }
    cv::Mat roomOf;
    out.count = cv::connectedComponents(white, roomOf, 8, CV_32S);
    out.roomOf.assign(roomOf.ptr<int32_t>(), roomOf.ptr<int32_t>() + n);
    return out;
}

GroundTruthRooms groundTruthFromColour(const std::vector<uint32_t> &rgb, int width, int height) {
    const size_t n = pixelCount(width, height);
    if (rgb.size() != n) {
        throw InputError("eval: ground truth has " + std::to_string(rgb.size()) + " pixels, not " +
                         std::to_string(width) + " x " + std::to_string(height));
    }
    GroundTruthRooms out;
    out.width = std::max(width, 0);
    out.height = std::max(height, 0);
    out.roomOf.assign(n, 0);
    constexpr uint32_t kWhite = 0xFFFFFFU;
    constexpr uint32_t kBlack = 0U;
    std::vector<size_t> stack;
    int next = 0;
    for (size_t seed = 0; seed < n; ++seed) {
        const uint32_t colour = rgb[seed] & kWhite;
        if (colour == kWhite || colour == kBlack || out.roomOf[seed] != 0) {
            continue;
        }
        ++next;
        out.roomOf[seed] = next;
        stack.push_back(seed);
        while (!stack.empty()) {
            const size_t i = stack.back();
            stack.pop_back();
            const int c = static_cast<int>(i % static_cast<size_t>(width));
            const int r = static_cast<int>(i / static_cast<size_t>(width));
            for (int dr = -1; dr <= 1; ++dr) {
                for (int dc = -1; dc <= 1; ++dc) {
                    const int rr = r + dr;
                    const int cc = c + dc;
                    if (rr < 0 || cc < 0 || rr >= height || cc >= width) {
                        continue;
                    }
                    const size_t j = static_cast<size_t>(rr) * static_cast<size_t>(width) + static_cast<size_t>(cc);
                    if (out.roomOf[j] == 0 && (rgb[j] & kWhite) == colour) {
                        out.roomOf[j] = next;
                        stack.push_back(j);
                    }
                }
            }
        }
    }
    out.count = next + 1;
    return out;
}

std::vector<uint32_t> loadColourImage(const std::string &path, int &width, int &height) {
    const std::string bytes = readWholeFile(path);
    if (bytes.empty()) {
        throw InputError(err(path, "the file is empty"));
    }
    // PNG through image_io, Netpbm through netpbm (as maps are read): OpenCV's imgcodecs, and the ~140 shared
    // libraries it loads at every start of the binary (GDAL, GDCM, HEIF...), are not linked.
    cv::Mat img;
    if (bytes.size() >= 2 && bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '6') {
        img = netpbm::decodePnm(bytes, "eval: " + path);
    } else if (bytes.rfind("\x89PNG\r\n\x1a\n", 0) == 0) {
        const Image png = decodePng(bytes, "eval: " + path);
        img = cv::Mat(png.height, png.width, CV_MAKETYPE(png.bitDepth == 16 ? CV_16U : CV_8U, png.channels));
        std::memcpy(img.data, png.data.data(), png.data.size());
        if (png.channels == 3) {
            cv::cvtColor(img, img, cv::COLOR_RGB2BGR); // the order the loop below reads
        } else if (png.channels == 4) {
            cv::cvtColor(img, img, cv::COLOR_RGBA2BGRA);
        }
    } else {
        throw InputError(err(path, "cannot decode the file as an image (PNG or Netpbm expected)"));
    }
    if (img.depth() == CV_16U) {
        cv::Mat eight;
        img.convertTo(eight, CV_8U, 1.0 / 257.0);
        img = eight;
    } else if (img.depth() != CV_8U) {
        throw InputError(err(path, "unsupported pixel depth (8 or 16 bit expected)"));
    }
    const int ch = img.channels();
    if (ch != 1 && ch != 2 && ch != 3 && ch != 4) {
        throw InputError(err(path, "unsupported number of channels: " + std::to_string(ch)));
    }
    width = img.cols;
    height = img.rows;
    std::vector<uint32_t> out(pixelCount(width, height), 0);
    size_t k = 0;
    for (int r = 0; r < img.rows; ++r) {
        const uint8_t *p = img.ptr<uint8_t>(r);
        for (int c = 0; c < img.cols; ++c, ++k) {
            const uint8_t *px = p + static_cast<ptrdiff_t>(c) * ch;
            uint32_t v = 0;
            bool transparent = false;
            if (ch <= 2) {
                v = (static_cast<uint32_t>(px[0]) << 16) | (static_cast<uint32_t>(px[0]) << 8) | px[0];
                transparent = ch == 2 && px[1] == 0;
            } else { // OpenCV order: B, G, R (, A)
                v = (static_cast<uint32_t>(px[2]) << 16) | (static_cast<uint32_t>(px[1]) << 8) | px[0];
                transparent = ch == 4 && px[3] == 0;
            }
            out[k] = transparent ? 0U : v;
        }
    }
    return out;
}

SegmentationDetail scoreRooms(const GroundTruthRooms &gt, const std::vector<uint16_t> &labels, int minPixels) {
    const size_t n = pixelCount(gt.width, gt.height);
    if (gt.roomOf.size() != n || labels.size() != n) {
        throw InputError("eval: ground truth (" + std::to_string(gt.roomOf.size()) + " pixels) and labels (" +
                         std::to_string(labels.size()) + " pixels) do not both match " + std::to_string(gt.width) +
                         " x " + std::to_string(gt.height));
    }
    SegmentationDetail detail;
    SegmentationScore &score = detail.score;
    const auto roomCount = static_cast<size_t>(std::max(gt.count, 1));
    detail.rooms.assign(roomCount, RoomMatch{});
    if (n == 0) {
        return detail;
    }
    const auto *rp = gt.roomOf.data();
    for (size_t i = 0; i < n; ++i) {
        const int32_t r = rp[i];
        if (r < 0 || static_cast<size_t>(r) >= roomCount) {
            throw InternalError("eval: room id " + std::to_string(r) + " outside 0.." + std::to_string(roomCount - 1));
        }
        ++detail.rooms[static_cast<size_t>(r)].pixels;
    }
    for (size_t r = 1; r < roomCount; ++r) {
        detail.rooms[r].kept = detail.rooms[r].pixels > minPixels;
    }
    // Segment sizes count every labelled pixel, also those in no room.
    std::vector<long> segSize(65536, 0);
    for (size_t i = 0; i < n; ++i) {
        ++segSize[labels[i]];
    }
    // Overlap counts per (room, segment) pair, only for pairs that occur: O(pixels).
    std::unordered_map<uint64_t, long> overlap;
    for (size_t i = 0; i < n; ++i) {
        const int32_t r = rp[i];
        const uint16_t s = labels[i];
        if (r > 0 && s != 0 && detail.rooms[static_cast<size_t>(r)].kept && segSize[s] > minPixels) {
            ++overlap[(static_cast<uint64_t>(r) << 16) | s];
        }
    }
    std::vector<long> bestForRoom(roomCount, 0);
    std::vector<long> bestForSeg(65536, 0);
    for (const auto &[key, count] : overlap) {
        const auto r = static_cast<size_t>(key >> 16);
        const auto s = static_cast<uint16_t>(key & 0xFFFFU);
        RoomMatch &room = detail.rooms[r];
        if (count > bestForRoom[r] || (count == bestForRoom[r] && s < room.best)) {
            bestForRoom[r] = count;
            room.best = s;
        }
        bestForSeg[s] = std::max(bestForSeg[s], count);
        // IoU = count / (room + segment - count) > 0.5, in integers: 3 · count > room + segment. More than half
        // of each side lies in the other, so neither has a second partner: the matching is one to one.
        if (3 * count > room.pixels + segSize[s]) {
            room.matched = s;
            ++score.matchedRooms;
        }
    }
    double recallSum = 0;
    long recallHit = 0;
    long roomPixels = 0;
    for (size_t r = 1; r < roomCount; ++r) {
        const RoomMatch &room = detail.rooms[r];
        if (!room.kept) {
            continue;
        }
        ++score.gtRooms;
        recallSum += static_cast<double>(bestForRoom[r]) / static_cast<double>(room.pixels);
        recallHit += bestForRoom[r];
        roomPixels += room.pixels;
    }
    double precisionSum = 0;
    long precisionHit = 0;
    long segPixels = 0;
    for (size_t s = 1; s < segSize.size(); ++s) {
        if (segSize[s] <= minPixels) {
            continue;
        }
        ++score.segments;
        precisionSum += static_cast<double>(bestForSeg[s]) / static_cast<double>(segSize[s]);
        precisionHit += bestForSeg[s];
        segPixels += segSize[s];
    }
    if (score.gtRooms > 0) {
        score.recallPerRoom = recallSum / score.gtRooms;
        score.recallPixel = static_cast<double>(recallHit) / static_cast<double>(roomPixels);
    }
    if (score.segments > 0) {
        score.precisionPerRoom = precisionSum / score.segments;
        score.precisionPixel = static_cast<double>(precisionHit) / static_cast<double>(segPixels);
    }
    if (score.gtRooms + score.segments > 0) {
        score.roomF1 = 2.0 * score.matchedRooms / static_cast<double>(score.gtRooms + score.segments);
    }
    return detail;
}

SegmentationErrors classifyErrors(const GroundTruthRooms &gt, const std::vector<uint16_t> &labels, int minPixels,
                                  double splitShare) {
    const SegmentationDetail detail = scoreRooms(gt, labels, minPixels); // checks the sizes
    const size_t n = pixelCount(gt.width, gt.height);
    SegmentationErrors out;
    out.width = gt.width;
    out.height = gt.height;
    out.pixels.assign(n, static_cast<uint8_t>(SegmentationError::kNone));
    if (n == 0) {
        return out;
    }
    const size_t roomCount = detail.rooms.size();
    std::vector<long> segSize(65536, 0);
    for (size_t i = 0; i < n; ++i) {
        ++segSize[labels[i]];
    }
    // Overlap of every kept (room, segment) pair, as scoreRooms counts it; room boxes for the outlines.
    std::unordered_map<uint64_t, long> overlap;
    std::vector<cv::Rect> box(roomCount);
    const int w = gt.width;
    for (size_t i = 0; i < n; ++i) {
        const int32_t r = gt.roomOf[i];
        const uint16_t s = labels[i];
        if (r <= 0) {
            continue;
        }
        const int x = static_cast<int>(i % static_cast<size_t>(w));
        const int y = static_cast<int>(i / static_cast<size_t>(w));
        box[static_cast<size_t>(r)] |= cv::Rect(x, y, 1, 1);
        if (s != 0 && detail.rooms[static_cast<size_t>(r)].kept && segSize[s] > minPixels) {
            ++overlap[(static_cast<uint64_t>(r) << 16) | s];
        }
    }
    // Rooms per best segment (merges) and segments holding a share of each room (splits).
    std::vector<std::vector<int>> roomsOfBest(65536);
    for (size_t r = 1; r < roomCount; ++r) {
        if (detail.rooms[r].kept && detail.rooms[r].best != 0) {
            roomsOfBest[detail.rooms[r].best].push_back(static_cast<int>(r));
        }
    }
    std::vector<std::vector<uint16_t>> splitOf(roomCount);
    for (const auto &[key, count] : overlap) {
        const auto r = static_cast<size_t>(key >> 16);
        const auto s = static_cast<uint16_t>(key & 0xFFFFU);
        if (static_cast<double>(count) > splitShare * static_cast<double>(detail.rooms[r].pixels)) {
            splitOf[r].push_back(s);
        }
    }
    std::vector<int32_t> rowOf(roomCount, -1);
    for (size_t r = 1; r < roomCount; ++r) {
        const RoomMatch &m = detail.rooms[r];
        if (!m.kept) {
            continue;
        }
        RoomErrorRow row;
        row.room = static_cast<int>(r);
        row.pixels = m.pixels;
        row.best = m.best;
        if (m.best != 0) {
            const auto it = overlap.find((static_cast<uint64_t>(r) << 16) | m.best);
            const long ov = it == overlap.end() ? 0 : it->second;
            row.bestPixels = segSize[m.best];
            row.recall = static_cast<double>(ov) / static_cast<double>(m.pixels);
            row.precision = static_cast<double>(ov) / static_cast<double>(segSize[m.best]);
            row.iou = static_cast<double>(ov) / static_cast<double>(m.pixels + segSize[m.best] - ov);
            for (int other : roomsOfBest[m.best]) {
                if (other != row.room) {
                    row.mergedWith.push_back(other);
                }
            }
        }
        std::vector<uint16_t> &split = splitOf[r];
        if (split.size() >= 2) {
            std::sort(split.begin(), split.end());
            row.splitInto = split;
        }
        out.mergedRooms += row.mergedWith.empty() ? 0 : 1;
        out.splitRooms += row.splitInto.empty() ? 0 : 1;
        rowOf[r] = static_cast<int32_t>(out.rooms.size());
        out.rooms.push_back(std::move(row));
    }
    for (size_t i = 0; i < n; ++i) {
        const int32_t r = gt.roomOf[i];
        const uint16_t s = labels[i];
        if (s == 0) {
            continue;
        }
        if (r == 0) {
            out.pixels[i] = static_cast<uint8_t>(SegmentationError::kOutside);
            ++out.outsidePixels;
            continue;
        }
        const int32_t k = rowOf[static_cast<size_t>(r)];
        if (k < 0) {
            continue;
        }
        const RoomErrorRow &row = out.rooms[static_cast<size_t>(k)];
        if (!row.mergedWith.empty() && s == row.best) {
            out.pixels[i] = static_cast<uint8_t>(SegmentationError::kMerged);
        } else if (!row.splitInto.empty()) {
            out.pixels[i] = static_cast<uint8_t>(SegmentationError::kSplit);
        } else {
            out.pixels[i] = static_cast<uint8_t>(SegmentationError::kCorrect);
        }
    }
    // Outlines and label points, one room at a time inside its box.
    out.outlines.resize(out.rooms.size());
    for (size_t k = 0; k < out.rooms.size(); ++k) {
        RoomErrorRow &row = out.rooms[k];
        const cv::Rect b = box[static_cast<size_t>(row.room)];
        cv::Mat mask = cv::Mat::zeros(b.height + 2, b.width + 2, CV_8UC1);
        for (int y = 0; y < b.height; ++y) {
            const int32_t *src = gt.roomOf.data() + static_cast<size_t>(b.y + y) * static_cast<size_t>(w) + b.x;
            auto *dst = mask.ptr<uint8_t>(y + 1) + 1;
            for (int x = 0; x < b.width; ++x) {
                dst[x] = src[x] == row.room ? 255 : 0;
            }
        }
        std::vector<std::vector<cv::Point>> contours;
        cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
        for (const auto &c : contours) {
            Ring ring;
            ring.reserve(c.size());
            for (const cv::Point &p : c) {
                ring.push_back({b.x + p.x - 1 + 0.5, b.y + p.y - 1 + 0.5});
            }
            out.outlines[k].push_back(std::move(ring));
        }
        cv::Mat dist;
        cv::distanceTransform(mask, dist, cv::DIST_L2, 3);
        cv::Point at;
        cv::minMaxLoc(dist, nullptr, nullptr, nullptr, &at);
        row.labelPoint = {b.x + at.x - 1 + 0.5, b.y + at.y - 1 + 0.5};
    }
    return out;
}

SegmentationScore scoreSegmentation(const std::vector<uint8_t> &gt, const std::vector<uint16_t> &labels, int width,
                                    int height, int minPixels) {
    const size_t n = pixelCount(width, height);
    if (gt.size() != n || labels.size() != n) {
        throw InputError("eval: ground truth (" + std::to_string(gt.size()) + " pixels) and labels (" +
                         std::to_string(labels.size()) + " pixels) do not both match " + std::to_string(width) + " x " +
                         std::to_string(height));
    }
    return scoreRooms(groundTruthFromGrey(gt, width, height), labels, minPixels).score;
}

SegmentationScore recallCap(const GroundTruthRooms &gt, const std::vector<uint8_t> &freeMask, int minPixels) {
    const size_t n = pixelCount(gt.width, gt.height);
    if (gt.roomOf.size() != n || freeMask.size() != n) {
        throw InputError("eval: ground truth (" + std::to_string(gt.roomOf.size()) + " pixels) and map (" +
                         std::to_string(freeMask.size()) + " pixels) do not both match " + std::to_string(gt.width) +
                         " x " + std::to_string(gt.height));
    }
    if (gt.count - 1 > std::numeric_limits<uint16_t>::max()) {
        throw InputError("eval: the ground truth has " + std::to_string(gt.count - 1) +
                         " rooms, more than a 16-bit label image holds");
    }
    std::vector<uint16_t> labels(n, 0);
    for (size_t i = 0; i < n; ++i) {
        if (freeMask[i] != 0) {
            labels[i] = static_cast<uint16_t>(gt.roomOf[i]);
        }
    }
    return scoreRooms(gt, labels, minPixels).score;
}

std::vector<GtKindRoom> loadGtKinds(const std::string &path) {
    const nlohmann::json doc = parseJsonFile(path);
    if (!doc.contains("format") || !doc["format"].is_string() || doc["format"] != "areagraph-floorgen") {
        throw InputError(err(path, "\"format\" is not \"areagraph-floorgen\""));
    }
    if (!doc.contains("version") || !isInt(doc["version"]) || doc["version"].get<int64_t>() != 1) {
        throw InputError(err(path, "\"version\" is not 1"));
    }
    if (!doc.contains("rooms") || !doc["rooms"].is_array()) {
        throw InputError(err(path, "\"rooms\" is missing or not an array"));
    }
    std::vector<GtKindRoom> out;
    size_t index = 0;
    for (const nlohmann::json &r : doc["rooms"]) {
        const std::string where = "rooms[" + std::to_string(index++) + "]";
        if (!r.is_object()) {
            throw InputError(err(path, where + " is not an object"));
        }
        GtKindRoom room;
        if (!r.contains("id") || !isInt(r["id"])) {
            throw InputError(err(path, where + ".id is missing or not an integer"));
        }
        room.id = r["id"].get<int>();
        if (!r.contains("kind") || !r["kind"].is_string() || (r["kind"] != "room" && r["kind"] != "corridor")) {
            throw InputError(err(path, where + ".kind is not \"room\" or \"corridor\""));
        }
        room.corridor = r["kind"] == "corridor";
        const nlohmann::json *p = r.contains("point_px") ? &r["point_px"] : nullptr;
        if (p == nullptr || !p->is_array() || p->size() != 2 || !(*p)[0].is_number() || !(*p)[1].is_number()) {
            throw InputError(err(path, where + ".point_px is not [x, y]"));
        }
        const double x = (*p)[0].get<double>();
        const double y = (*p)[1].get<double>();
        constexpr double kLimit = 1e9;
        if (!std::isfinite(x) || !std::isfinite(y) || std::abs(x) > kLimit || std::abs(y) > kLimit) {
            throw InputError(err(path, where + ".point_px is not a finite pixel position"));
        }
        // A pixel position: integers name a pixel, fractions are inside the pixel they fall in.
        room.x = static_cast<int>(std::floor(x));
        room.y = static_cast<int>(std::floor(y));
        out.push_back(room);
    }
    return out;
}

std::vector<int8_t> loadAreaKinds(const std::string &path) {
    const nlohmann::json doc = parseJsonFile(path);
    if (!doc.contains("areas") || !doc["areas"].is_array()) {
        throw InputError(err(path, "\"areas\" is missing or not an array"));
    }
    std::vector<int8_t> out(65536, -1);
    size_t index = 0;
    for (const nlohmann::json &a : doc["areas"]) {
        const std::string where = "areas[" + std::to_string(index++) + "]";
        if (!a.is_object() || !a.contains("id") || !isInt(a["id"])) {
            throw InputError(err(path, where + ".id is missing or not an integer"));
        }
        const int64_t id = a["id"].get<int64_t>();
        if (id < 0 || id > 65534) {
            throw InputError(err(path, where + ".id " + std::to_string(id) + " does not fit a 16-bit label image"));
        }
        if (!a.contains("kind") || !a["kind"].is_string()) {
            throw InputError(err(path, where + ".kind is missing or not a string"));
        }
        // Only "corridor" counts as a corridor; every other kind ("room", or any finer kind) as not one.
        out[static_cast<size_t>(id + 1)] = a["kind"] == "corridor" ? 1 : 0;
    }
    return out;
}

KindScore scoreKinds(const GroundTruthRooms &gt, const SegmentationDetail &detail, const std::vector<GtKindRoom> &rooms,
                     const std::vector<int8_t> &segmentIsCorridor, const std::string &gtName,
                     const std::string &areasName) {
    KindScore out;
    auto kindOf = [&](uint16_t segment) {
        const int8_t k = segment < segmentIsCorridor.size() ? segmentIsCorridor[segment] : int8_t{-1};
        if (k < 0) {
            throw InputError(err(areasName, "label " + std::to_string(segment) + " (area id " +
                                                std::to_string(segment - 1) + ") is not among its areas"));
        }
        return k == 1;
    };
    for (const GtKindRoom &room : rooms) {
        if (room.x < 0 || room.y < 0 || room.x >= gt.width || room.y >= gt.height) {
            throw InputError(err(gtName, "room " + std::to_string(room.id) + ": point_px [" + std::to_string(room.x) +
                                             ", " + std::to_string(room.y) + "] is outside the " +
                                             std::to_string(gt.width) + " x " + std::to_string(gt.height) + " image"));
        }
        const int32_t r =
            gt.roomOf[static_cast<size_t>(room.y) * static_cast<size_t>(gt.width) + static_cast<size_t>(room.x)];
        if (r <= 0) {
            throw InputError(err(gtName, "room " + std::to_string(room.id) + ": point_px [" + std::to_string(room.x) +
                                             ", " + std::to_string(room.y) + "] is in no ground-truth room"));
        }
        const RoomMatch &m = detail.rooms.at(static_cast<size_t>(r));
        if (!m.kept) {
            continue; // dropped by the scoring as well
        }
        if (room.corridor) {
            ++out.gtCorridors;
            const uint16_t s = m.matched != 0 ? m.matched : m.best;
            if (s != 0 && kindOf(s)) {
                ++out.corridorsRight;
            }
        } else {
            ++out.gtKindRooms;
            if (m.matched != 0 && kindOf(m.matched)) {
                ++out.roomsAsCorridor;
            }
        }
    }
    out.corridorAccuracy = out.gtCorridors > 0 ? static_cast<double>(out.corridorsRight) / out.gtCorridors
                                               : std::numeric_limits<double>::quiet_NaN();
    return out;
}

} // namespace ag
