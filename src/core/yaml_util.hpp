#pragma once
// Private helper of the core's YAML readers (map_io.cpp, params_yaml.cpp).
#include <string>
#include <yaml-cpp/yaml.h>

namespace ag::detail {

/// What a YAML node is, for error messages: "a map", "a list", "nothing" or the quoted scalar.
inline std::string yamlKind(const YAML::Node &n) {
    switch (n.Type()) {
    case YAML::NodeType::Map:
        return "a map";
    case YAML::NodeType::Sequence:
        return "a list";
    case YAML::NodeType::Null:
        return "nothing";
    default:
        return "'" + n.Scalar() + "'";
    }
}

} // namespace ag::detail
