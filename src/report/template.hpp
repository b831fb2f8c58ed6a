#pragma once
// The pages' markup (private to ag_report): mustache templates from src/report/templates/, embedded at build time.
#include <nlohmann/json.hpp>
#include <string>

namespace ag::report::detail {

/// Renders the embedded template `name` (a file name in src/report/templates/, e.g. "report.html.mustache") with
/// `view`: objects are mustache contexts, arrays lists, strings values and numbers values written as text() does;
/// false, null, "" and [] are false for {{#x}} / {{^x}} (a number never is, 0 included). {{x}} is escaped as esc()
/// does, {{{x}}} inserted as is, and every embedded file is a partial under its file name ({{> report.css}}).
/// @throws InternalError when no template of that name is embedded
std::string renderTemplate(const std::string &name, const nlohmann::json &view);

} // namespace ag::report::detail
