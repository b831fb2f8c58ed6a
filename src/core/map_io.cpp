#include "ag/map_io.hpp"

#include "ag/errors.hpp"
#include "ag/fs_util.hpp"
#include "ag/image_io.hpp"
#include "netpbm.hpp"
#include "yaml_util.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <yaml-cpp/yaml.h>

namespace ag::embedded {
extern const unsigned char kDefaultMapPgm[];
extern const std::size_t kDefaultMapPgmSize;
extern const unsigned char kDefaultMapYaml[];
extern const std::size_t kDefaultMapYamlSize;
} // namespace ag::embedded

namespace ag {

namespace fs = std::filesystem;

namespace {

/// Rough upper bound of the whole pipeline's peak memory per map cell. Measured peak RSS: ~42 bytes/cell on
/// Freiburg101 scaled x2 (4.3 MP, 179 MB), ~160 bytes/cell on 1 MP of 30 % random obstacle noise (190 MB).
constexpr double kPeakBytesPerCell = 200.0;

/// Grey value written into `OccupancyGrid::grey` for transparent pixels (map_server's unknown grey).

enum class Mode { kTrinary, kScale, kRaw };

struct Thresholds {
    bool negate = false;
    double occupied = 0.65;
    double free = 0.196;
    Mode mode = Mode::kTrinary;
};

std::string err(const std::string &file, const std::string &what) {
    return "map_io: " + file + ": " + what;
}

// ---------------------------------------------------------------------------------------------- image headers

enum class Format { kPng, kPnm, kUnknown };

Format sniff(const std::string &bytes) {
    static const char kPngMagic[] = "\x89PNG\r\n\x1a\n";
    if (bytes.size() >= 8 && std::memcmp(bytes.data(), kPngMagic, 8) == 0) {
        return Format::kPng;
    }
    if (bytes.size() >= 2 && bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '6') {
        return Format::kPnm;
    }
    return Format::kUnknown;
}

void checkSize(long long width, long long height, const std::string &name, const MapParams &p) {
    const double mp = static_cast<double>(width) * static_cast<double>(height) / 1e6;
    if (mp > p.maxMegapixels) {
        std::ostringstream os;
        os << "map of " << width << " x " << height << " = " << mp
           << " MP exceeds map.max_megapixels = " << p.maxMegapixels << " (raise it with --set map.max_megapixels=N)";
        throw TooLargeError(err(name, os.str()));
    }
    const double gib = mp * 1e6 * kPeakBytesPerCell / (1024.0 * 1024.0 * 1024.0);
    if (gib > p.maxMemoryGiB) {
        std::ostringstream os;
        os.precision(3);
        os << "map of " << width << " x " << height << " needs an estimated " << gib
           << " GiB, more than map.max_memory_gib = " << p.maxMemoryGiB
           << " (raise it with --set map.max_memory_gib=N)";
        throw TooLargeError(err(name, os.str()));
    }
}

/// Checks the header, size limits and (for PNG) the whole encoded stream of an image.
/// @return the bytes to hand to the decoder (for PNG without ancillary chunks).
std::string checkImage(const std::string &bytes, const std::string &name, const MapParams &p) {
    if (bytes.empty()) {
        throw InputError(err(name, "empty file"));
    }
    if (bytes.size() > static_cast<size_t>(std::numeric_limits<int>::max())) {
        throw TooLargeError(err(name, "image file larger than 2 GiB"));
    }
    switch (sniff(bytes)) {
    case Format::kPng:
        return bytes; // checked completely by the decoder (image_io.hpp), the size before any pixel
    case Format::kPnm: {
        const netpbm::PnmHeader ph = netpbm::parsePnm(bytes, name);
        checkSize(ph.width, ph.height, name, p);
        if (ph.kind >= '4') {
            const long long bps = ph.maxval > 255 ? 2 : 1;
            const long long rowBytes = ph.kind == '4' ? (ph.width + 7) / 8 : ph.width * (ph.kind == '6' ? 3 : 1) * bps;
            const long long need = rowBytes * ph.height;
            const long long have = static_cast<long long>(bytes.size()) - static_cast<long long>(ph.dataOffset);
            if (have < need) {
                throw InputError(err(name, "truncated PNM: " + std::to_string(std::max(0LL, have)) + " of " +
                                               std::to_string(need) + " pixel bytes"));
            }
        }
        return bytes;
    }
    case Format::kUnknown:
        break;
    }
    throw InputError(err(name, "not a PNG or PGM image (unrecognised file header)"));
}

cv::Mat decodeRaw(const std::string &bytes, const std::string &name, const MapParams &limits) {
    checkImage(bytes, name, limits);
    if (sniff(bytes) == Format::kPnm) {
        return netpbm::decodePnm(bytes, name);
    }
    const Image img =
        decodePng(bytes, "map_io: " + name, [&](long long w, long long h) { checkSize(w, h, name, limits); });
    // OpenCV's layout for the steps below: interleaved samples, colour as BGR(A).
    const int type = CV_MAKETYPE(img.bitDepth == 16 ? CV_16U : CV_8U, img.channels);
    cv::Mat out(img.height, img.width, type);
    std::memcpy(out.data, img.data.data(), img.data.size());
    if (img.channels == 3) {
        cv::cvtColor(out, out, cv::COLOR_RGB2BGR);
    } else if (img.channels == 4) {
        cv::cvtColor(out, out, cv::COLOR_RGBA2BGRA);
    }
    return out;
}

/// Splits an image into 8-bit grey (colour averaged as map_server does) and an 8-bit alpha (255 if none).
void flatten(const cv::Mat &in, cv::Mat &grey, cv::Mat &alpha, bool luminance) {
    cv::Mat img8;
    if (in.depth() == CV_16U) {
        in.convertTo(img8, CV_8U, 1.0 / 257.0);
    } else {
        img8 = in;
    }
    const int ch = img8.channels();
    std::vector<cv::Mat> planes;
    cv::split(img8, planes);
    alpha = (ch == 2 || ch == 4) ? planes.back() : cv::Mat(img8.size(), CV_8UC1, cv::Scalar(255));
    if (ch <= 2) {
        grey = planes[0];
    } else if (luminance) {
        cv::Mat bgr;
        cv::merge(std::vector<cv::Mat>(planes.begin(), planes.begin() + 3), bgr);
        cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
    } else {
        cv::Mat sum;
        planes[0].convertTo(sum, CV_32S);
        cv::add(sum, planes[1], sum, cv::noArray(), CV_32S);
        cv::add(sum, planes[2], sum, cv::noArray(), CV_32S);
        sum.convertTo(grey, CV_8U, 1.0 / 3.0);
    }
    if (!grey.isContinuous()) {
        grey = grey.clone();
    }
    if (!alpha.isContinuous()) {
        alpha = alpha.clone();
    }
}

OccupancyGrid classify(const cv::Mat &img, const std::string &name, const Thresholds &t) {
    cv::Mat grey;
    cv::Mat alpha;
    flatten(img, grey, alpha, false);
    OccupancyGrid g;
    g.meta.width = grey.cols;
    g.meta.height = grey.rows;
    const size_t n = static_cast<size_t>(grey.cols) * static_cast<size_t>(grey.rows);
    g.cells.resize(n);
    g.grey.resize(n);
    // Per grey value lookup table; the classification depends only on the value.
    std::array<Cell, 256> lut{};
    for (int v = 0; v < 256; ++v) {
        Cell c = Cell::kUnknown;
        if (t.mode == Mode::kRaw) {
            if (v <= 100) {
                const double occ = v / 100.0;
                c = occ > t.occupied ? Cell::kOccupied : (occ < t.free ? Cell::kFree : Cell::kUnknown);
            }
        } else {
            const double occ = t.negate ? v / 255.0 : (255 - v) / 255.0;
            c = occ > t.occupied ? Cell::kOccupied : (occ < t.free ? Cell::kFree : Cell::kUnknown);
        }
        lut[static_cast<size_t>(v)] = c;
    }
    const uint8_t *gp = grey.ptr<uint8_t>();
    const uint8_t *ap = alpha.ptr<uint8_t>();
    for (size_t i = 0; i < n; ++i) {
        if (ap[i] == 0) {
            g.cells[i] = Cell::kUnknown;
            g.grey[i] = kMapUnknownGrey;
        } else {
            g.cells[i] = lut[gp[i]];
            g.grey[i] = gp[i];
        }
    }
    g.meta.name = fs::path(name).stem().string();
    g.meta.sourcePath = name;
    return g;
}

// ---------------------------------------------------------------------------------------------- YAML

struct MapYaml {
    std::string image;
    double resolution = 0.0;
    Point2 origin;
    double yaw = 0.0;
    Thresholds t;
};

double number(const YAML::Node &n, const std::string &file, const std::string &key) {
    if (!n.IsScalar()) {
        throw InputError(err(file, "key '" + key + "': expected a number, got " + detail::yamlKind(n)));
    }
    const std::string &s = n.Scalar();
    const char *c = s.c_str();
    char *end = nullptr;
    double v = std::strtod(c, &end);
    if (s.empty() || *end != '\0') {
        // YAML spellings of special values.
        if (s == ".nan" || s == ".NaN" || s == ".NAN") {
            v = std::nan("");
        } else if (s == ".inf" || s == "+.inf" || s == ".Inf" || s == "-.inf" || s == "-.Inf") {
            v = s[0] == '-' ? -HUGE_VAL : HUGE_VAL;
        } else {
            throw InputError(err(file, "key '" + key + "': expected a number, got '" + s + "'"));
        }
    }
    if (!std::isfinite(v)) {
        throw InputError(err(file, "key '" + key + "': value '" + s + "' is not a finite number"));
    }
    return v;
}

MapYaml parseMapYaml(const std::string &text, const std::string &file) {
    YAML::Node root;
    try {
        root = YAML::Load(text);
    } catch (const YAML::Exception &e) {
        throw InputError(err(file, "invalid YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg));
    }
    if (!root.IsMap()) {
        throw InputError(err(file, "not a map YAML (expected keys image, resolution, origin, ...)"));
    }
    MapYaml y;
    const YAML::Node image = root["image"];
    if (!image) {
        throw InputError(err(file, "key 'image' missing"));
    }
    if (!image.IsScalar() || image.Scalar().empty()) {
        throw InputError(err(file, "key 'image': expected a file name, got " + detail::yamlKind(image)));
    }
    y.image = image.Scalar();
    const YAML::Node res = root["resolution"];
    if (!res) {
        throw InputError(err(file, "key 'resolution' missing"));
    }
    y.resolution = number(res, file, "resolution");
    if (y.resolution <= 0) {
        throw InputError(err(file, "key 'resolution': must be > 0, got " + res.Scalar()));
    }
    if (const YAML::Node o = root["origin"]) {
        if (!o.IsSequence()) {
            throw InputError(err(file, "key 'origin': expected [x, y, yaw], got " + detail::yamlKind(o)));
        }
        // nav2's map_server refuses anything but three elements; a missing yaw is not silently taken as 0.
        if (o.size() != 3) {
            throw InputError(
                err(file, "key 'origin' must have 3 elements [x, y, yaw], got " + std::to_string(o.size())));
        }
        y.origin.x = number(o[0], file, "origin[0]");
        y.origin.y = number(o[1], file, "origin[1]");
        y.yaw = number(o[2], file, "origin[2]");
    }
    if (const YAML::Node n = root["negate"]) {
        if (!n.IsScalar()) {
            throw InputError(err(file, "key 'negate': expected 0 or 1, got " + detail::yamlKind(n)));
        }
        const std::string &s = n.Scalar();
        if (s == "0" || s == "false" || s == "False") {
            y.t.negate = false;
        } else if (s == "1" || s == "true" || s == "True") {
            y.t.negate = true;
        } else {
            throw InputError(err(file, "key 'negate': expected 0 or 1, got '" + s + "'"));
        }
    }
    for (const char *key : {"occupied_thresh", "free_thresh"}) {
        const YAML::Node n = root[key];
        if (!n) {
            continue;
        }
        const double v = number(n, file, key);
        if (v < 0.0 || v > 1.0) {
            throw InputError(err(file, std::string("key '") + key + "': " + n.Scalar() + " is outside [0, 1]"));
        }
        (std::strcmp(key, "free_thresh") == 0 ? y.t.free : y.t.occupied) = v;
    }
    if (y.t.free > y.t.occupied) {
        std::ostringstream os;
        os << "key 'free_thresh' (" << y.t.free << ") exceeds 'occupied_thresh' (" << y.t.occupied << ")";
        throw InputError(err(file, os.str()));
    }
    if (const YAML::Node m = root["mode"]) {
        if (!m.IsScalar()) {
            throw InputError(err(file, "key 'mode': expected trinary, scale or raw, got " + detail::yamlKind(m)));
        }
        const std::string &s = m.Scalar();
        if (s == "trinary") {
            y.t.mode = Mode::kTrinary;
        } else if (s == "scale") {
            y.t.mode = Mode::kScale;
        } else if (s == "raw") {
            y.t.mode = Mode::kRaw;
        } else {
            throw InputError(err(file, "key 'mode': unknown mode '" + s + "' (expected trinary, scale or raw)"));
        }
    }
    return y;
}

OccupancyGrid gridFromYaml(const MapYaml &y, const std::string &imageBytes, const std::string &imageName,
                           const std::string &yamlPath, const MapParams &p) {
    OccupancyGrid g = classify(decodeRaw(imageBytes, imageName, p), imageName, y.t);
    g.meta.name = fs::path(yamlPath).stem().string();
    g.meta.sourcePath = yamlPath;
    g.meta.resolutionM = y.resolution;
    g.meta.originM = y.origin;
    g.meta.originYawRad = y.yaw;
    return g;
}

bool hasExt(const std::string &path, std::initializer_list<const char *> exts) {
    std::string e = fs::path(path).extension().string();
    for (char &c : e) {
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
    for (const char *x : exts) {
        if (e == x) {
            return true;
        }
    }
    return false;
}

Thresholds bareThresholds(const MapParams &p, bool negate, double occ, double fr) {
    Thresholds t;
    t.negate = negate;
    t.occupied = occ;
    t.free = fr;
    if (!(occ >= 0 && occ <= 1 && fr >= 0 && fr <= 1 && fr <= occ)) {
        t.occupied = p.occupiedThresh;
        t.free = p.freeThresh;
    }
    return t;
}

} // namespace

OccupancyGrid decodeMapImage(const std::string &bytes, const std::string &name, const MapParams &p, double resolutionM,
                             bool negate, double occupiedThresh, double freeThresh) {
    OccupancyGrid g = classify(decodeRaw(bytes, name, p), name, bareThresholds(p, negate, occupiedThresh, freeThresh));
    g.meta.resolutionM = resolutionM > 0 ? resolutionM : p.defaultResolutionM;
    return g;
}

OccupancyGrid loadMap(const std::string &path, const MapParams &p, double resolutionM) {
    const std::string bytes = readFile(path);
    if (bytes.empty()) {
        throw InputError(err(path, "empty file"));
    }
    const Format f = sniff(bytes);
    const bool yamlName = hasExt(path, {".yaml", ".yml"});
    if (f == Format::kUnknown && !hasExt(path, {".png", ".pgm", ".pnm", ".ppm", ".pbm"})) {
        if (bytes.find('\0') != std::string::npos && !yamlName) {
            throw InputError(err(path, "not a map YAML or a PNG/PGM image"));
        }
        const MapYaml y = parseMapYaml(bytes, path);
        fs::path img(y.image);
        if (img.is_relative()) {
            img = fs::path(path).parent_path() / img;
        }
        std::error_code ec;
        if (!fs::exists(img, ec)) {
            throw InputError(err(path, "image '" + y.image + "' not found (looked for " + img.string() + ")"));
        }
        if (fs::is_directory(img, ec)) {
            throw InputError(err(path, "image '" + y.image + "' is a directory"));
        }
        // The YAML's resolution wins over `resolutionM`, which is meant for bare images.
        return gridFromYaml(y, readFile(img.string()), img.string(), path, p);
    }
    OccupancyGrid g = decodeMapImage(bytes, path, p, resolutionM, false, p.occupiedThresh, p.freeThresh);
    return g;
}

OccupancyGrid defaultMap(const MapParams &p) {
    const std::string yaml(reinterpret_cast<const char *>(embedded::kDefaultMapYaml), embedded::kDefaultMapYamlSize);
    const std::string pgm(reinterpret_cast<const char *>(embedded::kDefaultMapPgm), embedded::kDefaultMapPgmSize);
    const std::string yamlPath = "<embedded>/office.yaml";
    const MapYaml y = parseMapYaml(yaml, yamlPath);
    OccupancyGrid g = gridFromYaml(y, pgm, "<embedded>/" + y.image, yamlPath, p);
    g.meta.name = "office";
    return g;
}

std::vector<uint8_t> loadGreyImage(const std::string &path, int &width, int &height) {
    const std::string bytes = readFile(path);
    const cv::Mat img = decodeRaw(bytes, path, MapParams{});
    cv::Mat grey;
    cv::Mat alpha;
    flatten(img, grey, alpha, true);
    width = grey.cols;
    height = grey.rows;
    std::vector<uint8_t> out(grey.ptr<uint8_t>(), grey.ptr<uint8_t>() + grey.total());
    // Fully transparent pixels carry no room.
    const uint8_t *ap = alpha.ptr<uint8_t>();
    for (size_t i = 0; i < out.size(); ++i) {
        if (ap[i] == 0) {
            out[i] = 0;
        }
    }
    return out;
}

std::vector<uint16_t> loadLabelImage(const std::string &path, int &width, int &height) {
    const std::string bytes = readFile(path);
    const cv::Mat img = decodeRaw(bytes, path, MapParams{});
    if (img.channels() != 1) {
        throw InputError(
            err(path, "label image must have one channel, this one has " + std::to_string(img.channels())));
    }
    cv::Mat img16;
    if (img.depth() == CV_8U) {
        img.convertTo(img16, CV_16U);
    } else {
        img16 = img.isContinuous() ? img : img.clone();
    }
    width = img16.cols;
    height = img16.rows;
    return {img16.ptr<uint16_t>(), img16.ptr<uint16_t>() + img16.total()};
}

std::string encodeLabelPng(const std::vector<uint16_t> &labels, int width, int height) {
    if (width <= 0 || height <= 0 || labels.size() != static_cast<size_t>(width) * static_cast<size_t>(height)) {
        throw InternalError("map_io: encodeLabelPng: " + std::to_string(labels.size()) + " labels for a " +
                            std::to_string(width) + " x " + std::to_string(height) + " image");
    }
    Image img;
    img.width = width;
    img.height = height;
    img.channels = 1;
    img.bitDepth = 16;
    img.data.resize(labels.size() * 2);
    std::memcpy(img.data.data(), labels.data(), img.data.size());
    // zlib level 1 with the "up" filter: as fast as OpenCV's writer was, label images are runs of equal ids.
    return encodePng(img, 1, true);
}

} // namespace ag
