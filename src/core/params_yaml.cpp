#include "ag/errors.hpp"
#include "ag/fs_util.hpp"
#include "ag/params.hpp"
#include "yaml_util.hpp"

#include <algorithm>
#include <cctype>
#include <set>
#include <yaml-cpp/yaml.h>

namespace ag {

namespace {

std::string scalarKey(const YAML::Node &k, const std::string &where, const std::string &file) {
    if (!k.IsScalar()) {
        throw UsageError("config " + file + ": " + where + ": keys must be names, got " + detail::yamlKind(k));
    }
    return k.Scalar();
}

} // namespace

void loadParamsYaml(Params &p, const std::string &path) {
    std::string text;
    try {
        text = readFile(path);
    } catch (const InputError &e) {
        throw UsageError(std::string("config ") + e.what());
    }
    YAML::Node root;
    try {
        root = YAML::Load(text);
    } catch (const YAML::Exception &e) {
        throw UsageError("config " + path + ": invalid YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
    }
    if (root.IsNull()) {
        return; // an empty config changes nothing
    }
    if (!root.IsMap()) {
        throw UsageError("config " + path + ": expected sections (e.g. 'voronoi: {clearance_m: 0.2}'), got " +
                         detail::yamlKind(root));
    }
    std::set<std::string> keys;
    std::set<std::string> sections;
    std::vector<ParamInfo> table = paramTable(p);
    for (const ParamInfo &info : table) {
        keys.insert(info.key);
        sections.insert(info.key.substr(0, info.key.find('.')));
    }
    auto typeOf = [&](const std::string &key) {
        return std::find_if(table.begin(), table.end(), [&](const ParamInfo &i) { return i.key == key; })->type;
    };
    auto set = [&](const std::string &keyIn, const YAML::Node &value) {
        const std::string key = currentParamKey(keyIn);
        if (keys.count(key) == 0) {
            throw UsageError("config " + path + ": unknown parameter '" + key + "'");
        }
        if (!value.IsScalar()) {
            throw UsageError("config " + path + ": parameter '" + key + "': expected a single value, got " +
                             detail::yamlKind(value));
        }
        std::string v = value.Scalar();
        if (typeOf(key) == ParamInfo::Type::kBool) {
            std::transform(v.begin(), v.end(), v.begin(),
                           [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        }
        try {
            setParam(p, key, v);
        } catch (const UsageError &e) {
            throw UsageError("config " + path + ": " + e.what());
        }
    };
    for (const auto &entry : root) {
        const std::string section = scalarKey(entry.first, "top level", path);
        const YAML::Node &body = entry.second;
        if (section.find('.') != std::string::npos) {
            set(section, body); // dotted form, as in --set
            continue;
        }
        if (sections.count(section) == 0) {
            std::string known;
            for (const std::string &s : sections) {
                known += (known.empty() ? "" : ", ") + s;
            }
            throw UsageError("config " + path + ": unknown section '" + section + "' (known: " + known + ")");
        }
        if (body.IsNull()) {
            continue;
        }
        if (!body.IsMap()) {
            throw UsageError("config " + path + ": section '" + section + "': expected a map of keys, got " +
                             detail::yamlKind(body));
        }
        for (const auto &kv : body) {
            set(section + "." + scalarKey(kv.first, "section '" + section + "'", path), kv.second);
        }
    }
}

} // namespace ag
