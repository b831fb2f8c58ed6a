// Style files (styles/*.yaml) -> Style. The only file of ag_render that touches yaml-cpp.
#include "ag/errors.hpp"
#include "ag/fs_util.hpp"
#include "ag/render/style.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <yaml-cpp/yaml.h>

namespace ag::render {

namespace embedded {
struct StyleText {
    const char *name;
    const char *text;
};
extern const StyleText kStyles[];
extern const int kStyleCount;
} // namespace embedded

const std::vector<std::string> &layerNames() {
    static const std::vector<std::string> kNames = {
        "map",      "voronoi",       "topology", "boundary", "alpha-rooms", "areas-unmerged", "areas",   "errors",
        "passages", "passage-graph", "paths",    "labels",   "ids",         "legend",         "scalebar"};
    return kNames;
}

bool isLayerName(const std::string &name) {
    const auto &n = layerNames();
    return std::find(n.begin(), n.end(), name) != n.end();
}

std::vector<std::string> builtinStyleNames() {
    std::vector<std::string> out;
    for (int i = 0; i < embedded::kStyleCount; ++i) {
        out.emplace_back(embedded::kStyles[i].name);
    }
    return out;
}

Color paletteColor(const Style &s, int index) {
    if (s.palette.empty()) {
        return Color{128, 128, 128, 255};
    }
    const int n = static_cast<int>(s.palette.size());
    const Color base = s.palette[static_cast<size_t>(index % n)];
    const int round = index / n;
    if (round == 0) {
        return base;
    }
    // Beyond the palette: alternate darker and lighter shades so no index repeats a colour.
    const double t = std::min(0.8, 0.25 * ((round + 1) / 2));
    auto mix = [&](uint8_t v) {
        const double target = (round % 2 == 1) ? 0.0 : 255.0;
        return static_cast<uint8_t>(std::lround(v + (target - v) * t));
    };
    return Color{mix(base.r), mix(base.g), mix(base.b), base.a};
}

namespace {

class Parser {
  public:
    Parser(std::string source, std::string dir, std::set<std::string> &visiting)
        : source_(std::move(source)), dir_(std::move(dir)), visiting_(visiting) {}

    Style parse(const std::string &text) {
        YAML::Node root;
        try {
            root = YAML::Load(text);
        } catch (const YAML::Exception &e) {
            throw UsageError("style: " + source_ + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
        }
        Style s;
        if (root.IsNull()) {
            return s;
        }
        if (!root.IsMap()) {
            fail("", "the style must be a mapping of keys");
        }
        if (const YAML::Node ext = root["extends"]) {
            s = loadParent(scalar(ext, "extends"));
        }
        // `units` before any size: the sizes of this file (widths, dashes, radii, fonts) are in px or pt.
        if (const YAML::Node u = root["units"]) {
            unit_ = choice(u, "units", {"px", "pt"}) == "pt" ? 96.0 / 72.0 : 1.0;
        }
        // `font` first: it sets every text's family and size, which the sections below may refine.
        if (const YAML::Node f = root["font"]) {
            applyFont(s, f);
        }
        for (const auto &kv : root) {
            const std::string key = kv.first.as<std::string>();
            if (key == "extends" || key == "font" || key == "units") {
                continue;
            }
            applyTop(s, normalise(key), kv.second);
        }
        // `ids: true` shows the ids layer (the ids sit in a layer of their own, above the geometry).
        if (s.ids && std::find(s.layers.begin(), s.layers.end(), "ids") == s.layers.end()) {
            std::vector<std::string> on;
            for (const std::string &name : layerNames()) {
                if (name == "ids" || std::find(s.layers.begin(), s.layers.end(), name) != s.layers.end()) {
                    on.push_back(name);
                }
            }
            s.layers = on;
        }
        return s;
    }

  private:
    [[noreturn]] void fail(const std::string &key, const std::string &why) const {
        throw UsageError("style: " + source_ + (key.empty() ? "" : ": key '" + key + "'") + ": " + why);
    }

    static std::string normalise(std::string k) {
        std::replace(k.begin(), k.end(), '-', '_');
        return k;
    }

    std::string scalar(const YAML::Node &n, const std::string &key) const {
        if (!n.IsScalar()) {
            fail(key, "expected a single value");
        }
        return n.Scalar();
    }

    /// A size in this file's units, as figure units.
    double size(const YAML::Node &n, const std::string &key, double lo, double hi, bool loExclusive) const {
        return number(n, key, lo, hi, loExclusive) * unit_;
    }

    double number(const YAML::Node &n, const std::string &key, double lo, double hi, bool loExclusive) const {
        const std::string t = scalar(n, key);
        double v = 0.0;
        try {
            size_t used = 0;
            v = std::stod(t, &used);
            if (used != t.size()) {
                throw std::invalid_argument(t);
            }
        } catch (const std::exception &) {
            fail(key, "expected a number, got '" + t + "'");
        }
        if (!std::isfinite(v) || v < lo || v > hi || (loExclusive && v == lo)) {
            char buf[96];
            std::snprintf(buf, sizeof buf, "%g out of range %s%g, %g]", v, loExclusive ? "(" : "[", lo, hi);
            fail(key, buf);
        }
        return v;
    }

    bool boolean(const YAML::Node &n, const std::string &key) const {
        const std::string t = scalar(n, key);
        if (t == "true" || t == "yes" || t == "on") {
            return true;
        }
        if (t == "false" || t == "no" || t == "off") {
            return false;
        }
        fail(key, "expected true or false, got '" + t + "'");
    }

    Color color(const YAML::Node &n, const std::string &key) const {
        const std::string t = scalar(n, key);
        Color c;
        if (!parseColor(t, c)) {
            fail(key, "bad colour '" + t + "' (expected #rgb, #rrggbb, #rrggbbaa or none)");
        }
        return c;
    }

    std::vector<Color> colors(const YAML::Node &n, const std::string &key, size_t minCount) const {
        if (!n.IsSequence()) {
            fail(key, "expected a list of colours");
        }
        std::vector<Color> out;
        for (size_t i = 0; i < n.size(); ++i) {
            out.push_back(color(n[i], key + "[" + std::to_string(i) + "]"));
        }
        if (out.size() < minCount) {
            fail(key, "needs at least " + std::to_string(minCount) + " colours");
        }
        return out;
    }

    std::string choice(const YAML::Node &n, const std::string &key, const std::vector<std::string> &allowed) const {
        const std::string t = scalar(n, key);
        if (std::find(allowed.begin(), allowed.end(), t) == allowed.end()) {
            std::string list;
            for (const auto &a : allowed) {
                list += (list.empty() ? "" : ", ") + a;
            }
            fail(key, "'" + t + "' is not one of " + list);
        }
        return t;
    }

    /// Visits every key of a mapping section; `handle` returns false for unknown keys.
    void
    section(const YAML::Node &n, const std::string &prefix, const std::vector<std::string> &known,
            const std::function<void(const std::string &, const YAML::Node &, const std::string &)> &handle) const {
        if (!n.IsMap()) {
            fail(prefix, "expected a mapping with keys " + join(known));
        }
        for (const auto &kv : n) {
            const std::string k = normalise(kv.first.as<std::string>());
            const std::string full = prefix + "." + k;
            if (std::find(known.begin(), known.end(), k) == known.end()) {
                fail(full, "unknown key (known: " + join(known) + ")");
            }
            handle(k, kv.second, full);
        }
    }

    static std::string join(const std::vector<std::string> &v) {
        std::string s;
        for (const auto &x : v) {
            s += (s.empty() ? "" : ", ") + x;
        }
        return s;
    }

    void stroke(Stroke &st, const YAML::Node &n, const std::string &key) const {
        section(n, key, {"color", "width", "dash"},
                [&](const std::string &k, const YAML::Node &v, const std::string &full) {
                    if (k == "color") {
                        st.color = color(v, full);
                    } else if (k == "width") {
                        st.width = size(v, full, 0.0, 100.0, false);
                    } else {
                        if (!v.IsSequence()) {
                            fail(full, "expected a list of on/off lengths, e.g. [4, 2]");
                        }
                        st.dash.clear();
                        for (size_t i = 0; i < v.size(); ++i) {
                            st.dash.push_back(size(v[i], full + "[" + std::to_string(i) + "]", 0.0, 1000.0, true));
                        }
                    }
                });
    }

    void text(TextStyle &t, const YAML::Node &n, const std::string &key) const {
        section(n, key, {"family", "size", "bold", "color", "halo", "halo_width"},
                [&](const std::string &k, const YAML::Node &v, const std::string &full) {
                    if (k == "family") {
                        t.family = scalar(v, full);
                    } else if (k == "size") {
                        t.size = size(v, full, 1.0, 500.0, false);
                    } else if (k == "bold") {
                        t.bold = boolean(v, full);
                    } else if (k == "color") {
                        t.color = color(v, full);
                    } else if (k == "halo") {
                        t.halo = color(v, full);
                    } else {
                        t.haloWidth = size(v, full, 0.0, 100.0, false);
                    }
                });
    }

    void applyFont(Style &s, const YAML::Node &n) const {
        section(n, "font", {"family", "size"}, [&](const std::string &k, const YAML::Node &v, const std::string &full) {
            if (k == "family") {
                s.fontFamily = scalar(v, full);
                for (TextStyle *t : {&s.label, &s.legendText, &s.scalebarText, &s.idText}) {
                    t->family = s.fontFamily;
                }
            } else {
                s.fontSize = size(v, full, 1.0, 500.0, false);
                s.label.size = s.fontSize;
                s.legendText.size = s.fontSize;
                s.scalebarText.size = s.fontSize;
                s.idText.size = std::max(1.0, 0.75 * s.fontSize);
            }
        });
    }

    void applyTop(Style &s, const std::string &key, const YAML::Node &v) {
        if (key == "scale") {
            s.scale = number(v, key, 0.0, 100.0, true);
        } else if (key == "dpi") {
            s.dpi = number(v, key, 0.0, 2400.0, true);
        } else if (key == "size") {
            if (!v.IsSequence() || v.size() != 2) {
                fail(key, "expected [width, height] in pixels ([0, 0] = from the map and scale)");
            }
            s.fitWidth = static_cast<int>(number(v[0], key + "[0]", 0.0, 20000.0, false));
            s.fitHeight = static_cast<int>(number(v[1], key + "[1]", 0.0, 20000.0, false));
            if ((s.fitWidth == 0) != (s.fitHeight == 0)) {
                fail(key, "give both width and height, or [0, 0]");
            }
        } else if (key == "crop") {
            s.crop = boolean(v, key);
        } else if (key == "crop_margin_m") {
            s.cropMarginM = number(v, key, 0.0, 1000.0, false);
        } else if (key == "background") {
            s.background = color(v, key);
        } else if (key == "palette") {
            s.palette = colors(v, key, 2);
        } else if (key == "path_palette") {
            s.pathPalette = colors(v, key, 1);
        } else if (key == "ids") {
            s.ids = boolean(v, key);
        } else if (key == "layers") {
            if (!v.IsSequence()) {
                fail(key, "expected a list of layer names");
            }
            std::vector<std::string> on;
            for (size_t i = 0; i < v.size(); ++i) {
                const std::string name = scalar(v[i], key + "[" + std::to_string(i) + "]");
                if (!isLayerName(name)) {
                    fail(key, "unknown layer '" + name + "' (layers: " + join(layerNames()) + ")");
                }
                on.push_back(name);
            }
            s.layers.clear();
            for (const std::string &name : layerNames()) {
                if (std::find(on.begin(), on.end(), name) != on.end()) {
                    s.layers.push_back(name);
                }
            }
        } else if (key == "map") {
            section(v, key, {"free", "occupied", "unknown", "outside"},
                    [&](const std::string &k, const YAML::Node &x, const std::string &full) {
                        Color &target = k == "free"       ? s.mapFree
                                        : k == "occupied" ? s.mapOccupied
                                        : k == "unknown"  ? s.mapUnknown
                                                          : s.mapOutside;
                        target = color(x, full);
                    });
        } else if (key == "voronoi") {
            stroke(s.voronoi, v, key);
        } else if (key == "topology") {
            section(v, key, {"junction", "dead_end", "vertex_radius", "vertex_color"},
                    [&](const std::string &k, const YAML::Node &x, const std::string &full) {
                        if (k == "junction") {
                            stroke(s.topoJunction, x, full);
                        } else if (k == "dead_end") {
                            stroke(s.topoDeadEnd, x, full);
                        } else if (k == "vertex_radius") {
                            s.topoVertexRadius = size(x, full, 0.0, 100.0, false);
                        } else {
                            s.topoVertexColor = color(x, full);
                        }
                    });
        } else if (key == "boundary") {
            stroke(s.boundary, v, key);
        } else if (key == "alpha_rooms") {
            section(v, key, {"outline", "fill"},
                    [&](const std::string &k, const YAML::Node &x, const std::string &full) {
                        if (k == "outline") {
                            stroke(s.roomOutline, x, full);
                        } else {
                            s.roomFill.color = color(x, full);
                        }
                    });
        } else if (key == "areas_unmerged") {
            section(v, key, {"outline", "fill_opacity"},
                    [&](const std::string &k, const YAML::Node &x, const std::string &full) {
                        if (k == "outline") {
                            stroke(s.unmergedOutline, x, full);
                        } else {
                            s.unmergedFillOpacity = number(x, full, 0.0, 1.0, false);
                        }
                    });
        } else if (key == "areas") {
            section(v, key, {"outline", "fill_opacity"},
                    [&](const std::string &k, const YAML::Node &x, const std::string &full) {
                        if (k == "outline") {
                            stroke(s.areaOutline, x, full);
                        } else {
                            s.areaFillOpacity = number(x, full, 0.0, 1.0, false);
                        }
                    });
        } else if (key == "errors") {
            section(v, key, {"merged", "split", "outside", "correct", "outline"},
                    [&](const std::string &k, const YAML::Node &x, const std::string &full) {
                        if (k == "outline") {
                            stroke(s.gtOutline, x, full);
                        } else {
                            Color &target = k == "merged"    ? s.errorMerged
                                            : k == "split"   ? s.errorSplit
                                            : k == "outside" ? s.errorOutside
                                                             : s.errorCorrect;
                            target = color(x, full);
                        }
                    });
        } else if (key == "passages" || key == "paths") {
            CasedStroke &cs = key == "passages" ? s.passage : s.path;
            double &endRadius = key == "passages" ? s.passageEndRadius : s.pathEndRadius;
            section(v, key, {"line", "casing", "end_radius"},
                    [&](const std::string &k, const YAML::Node &x, const std::string &full) {
                        if (k == "line") {
                            stroke(cs.line, x, full);
                        } else if (k == "casing") {
                            stroke(cs.casing, x, full);
                        } else {
                            endRadius = size(x, full, 0.0, 100.0, false);
                        }
                    });
        } else if (key == "passage_graph") {
            section(v, key, {"edge", "vertex_radius", "vertex_color"},
                    [&](const std::string &k, const YAML::Node &x, const std::string &full) {
                        if (k == "edge") {
                            stroke(s.passageGraphEdge, x, full);
                        } else if (k == "vertex_radius") {
                            s.passageGraphVertexRadius = size(x, full, 0.0, 100.0, false);
                        } else {
                            s.passageGraphVertexColor = color(x, full);
                        }
                    });
        } else if (key == "labels") {
            text(s.label, v, key);
        } else if (key == "id_text") {
            text(s.idText, v, key);
        } else if (key == "legend") {
            section(v, key, {"text", "box", "frame", "position"},
                    [&](const std::string &k, const YAML::Node &x, const std::string &full) {
                        if (k == "text") {
                            text(s.legendText, x, full);
                        } else if (k == "box") {
                            s.legendBox.color = color(x, full);
                        } else if (k == "frame") {
                            stroke(s.legendFrame, x, full);
                        } else {
                            s.legendPosition =
                                choice(x, full, {"below", "top-left", "top-right", "bottom-left", "bottom-right"});
                        }
                    });
        } else if (key == "scalebar") {
            section(v, key, {"line", "text", "fraction", "position"},
                    [&](const std::string &k, const YAML::Node &x, const std::string &full) {
                        if (k == "line") {
                            stroke(s.scalebar, x, full);
                        } else if (k == "text") {
                            text(s.scalebarText, x, full);
                        } else if (k == "fraction") {
                            s.scalebarFraction = number(x, full, 0.0, 1.0, true);
                        } else {
                            s.scalebarPosition =
                                choice(x, full, {"below", "top-left", "top-right", "bottom-left", "bottom-right"});
                        }
                    });
        } else {
            fail(
                key,
                "unknown key (known: extends, units, scale, dpi, size, crop, crop_margin_m, background, font, palette, "
                "path_palette, layers, ids, map, voronoi, topology, boundary, alpha_rooms, areas_unmerged, "
                "areas, errors, passages, passage_graph, paths, labels, legend, scalebar, id_text)");
        }
    }

    Style loadParent(const std::string &name) {
        if (name.empty()) {
            fail("extends", "empty style name");
        }
        if (!dir_.empty()) {
            for (const std::string &cand : {dir_ + "/" + name + ".yaml", dir_ + "/" + name}) {
                std::error_code ec;
                if (std::filesystem::is_regular_file(cand, ec)) {
                    return loadFrom(cand);
                }
            }
        }
        for (int i = 0; i < embedded::kStyleCount; ++i) {
            if (name == embedded::kStyles[i].name) {
                return loadBuiltin(name);
            }
        }
        fail("extends", "no style '" + name + "' (no file " +
                            (dir_.empty() ? name + ".yaml" : dir_ + "/" + name + ".yaml") +
                            ", built-in: " + join(builtinStyleNames()) + ")");
    }

  public:
    Style loadFrom(const std::string &path) {
        std::string text;
        try {
            text = readFile(path);
        } catch (const Error &e) {
            throw UsageError(std::string("style: ") + e.what());
        }
        return nested(path, std::filesystem::path(path).parent_path().string(), text, stem(path));
    }

    Style loadBuiltin(const std::string &name) {
        for (int i = 0; i < embedded::kStyleCount; ++i) {
            if (name == embedded::kStyles[i].name) {
                return nested("styles/" + name + ".yaml (built-in)", "", embedded::kStyles[i].text, name);
            }
        }
        throw UsageError("style: unknown style '" + name + "' (built-in: " + join(builtinStyleNames()) + ")");
    }

  private:
    Style nested(const std::string &source, const std::string &dir, const std::string &text, const std::string &name) {
        if (visiting_.count(source) != 0U) {
            fail("extends", "cycle: " + source + " extends itself");
        }
        visiting_.insert(source);
        Parser child(source, dir, visiting_);
        Style s = child.parse(text);
        visiting_.erase(source);
        s.name = name;
        return s;
    }

    static std::string stem(const std::string &path) { return std::filesystem::path(path).stem().string(); }

    std::string source_;
    std::string dir_;
    double unit_ = 1.0; ///< figure units per size unit of this file (px: 1, pt: 96/72)
    std::set<std::string> &visiting_;
};

bool looksLikePath(const std::string &s) {
    auto ends = [&](const std::string &suf) {
        return s.size() >= suf.size() && s.compare(s.size() - suf.size(), suf.size(), suf) == 0;
    };
    return s.find('/') != std::string::npos || ends(".yaml") || ends(".yml");
}

} // namespace

Style loadStyle(const std::string &nameOrPath) {
    if (nameOrPath.empty()) {
        throw UsageError("style: empty style name (built-in: paper, debug, slides, test)");
    }
    std::set<std::string> visiting;
    Parser root("--style", "", visiting);
    return looksLikePath(nameOrPath) ? root.loadFrom(nameOrPath) : root.loadBuiltin(nameOrPath);
}

Style parseStyle(const std::string &yamlText, const std::string &source, const std::string &dir) {
    std::set<std::string> visiting{source};
    Parser p(source, dir, visiting);
    Style s = p.parse(yamlText);
    s.name = std::filesystem::path(source).stem().string();
    return s;
}

} // namespace ag::render
