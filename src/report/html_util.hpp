#pragma once
// Small helpers shared by report_html.cpp and gallery.cpp (private to ag_report); their markup is in templates/.
#include <nlohmann/json.hpp>
#include <string>

namespace ag::report::detail {

/// Escapes &, <, >, " and ' for HTML text and attribute values.
std::string esc(const std::string &s);

/// Percent-encodes a relative path for an href/src attribute (keeps / . - _ ~ and alphanumerics).
std::string urlPath(const std::string &relPath);

/// A JSON document safe to embed inside <script type="application/json"> ("</" and "<!--" escaped).
std::string scriptJson(const nlohmann::json &j);

/// A number with `decimals` decimals; "" for NaN.
std::string num(double v, int decimals);

/// A JSON scalar as display text (numbers with up to 6 significant decimals, strings as is, bools as true/false).
std::string text(const nlohmann::json &v);

/// j[key] when j is an object holding it, else a static null.
const nlohmann::json &field(const nlohmann::json &j, const std::string &key);

/// `bytes` as a data: URI of type `mime` (base64).
std::string dataUri(const std::string &mime, const std::string &bytes);

/// `path` relative to directory `base` (both may be relative to the current directory).
std::string relativePath(const std::string &path, const std::string &base);

} // namespace ag::report::detail
