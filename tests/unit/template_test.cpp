// The pages' template renderer (issue 16): embedded templates filled from JSON views, escaped as the rest of the
// tool escapes HTML, with mustache's rules for what a section shows.
#include "ag/errors.hpp"
#include "report/template.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

using nlohmann::json;

/// The page without its blank lines (kainjow::mustache leaves one where a skipped section or a comment stood,
/// which HTML ignores).
std::string renderTemplate(const std::string &name, const json &view) {
    std::string out;
    for (const char c : ag::report::detail::renderTemplate(name, view)) {
        if (!(c == '\n' && (out.empty() || out.back() == '\n'))) {
            out += c;
        }
    }
    return out;
}

TEST(Template, ARowEscapesItsTextAndMarksNumbers) {
    EXPECT_EQ(renderTemplate("row.mustache", {{"k", "a<b & \"c\""}, {"v", 12.5}, {"numeric", true}}),
              "<tr><th>a&lt;b &amp; &quot;c&quot;</th><td class=\"n\">12.5</td></tr>\n");
    EXPECT_EQ(renderTemplate("row.mustache", {{"k", "it's"}, {"v", ""}, {"numeric", false}}),
              "<tr><th>it&#39;s</th><td></td></tr>\n");
}

TEST(Template, EmptyStringsNullAndEmptyListsAreFalseButZeroIsNot) {
    // object_table: a header of column names, a row of cells per object; an empty list of rows shows none.
    const json table = {{"columns", {"name", "n"}},
                        {"rows", {{{"cells", {{{"v", "x"}, {"numeric", false}}, {{"v", 0}, {"numeric", true}}}}}}}};
    EXPECT_EQ(renderTemplate("object_table.mustache", table),
              "<table class=\"t\">\n<tr><th>name</th><th>n</th></tr>\n<tr><td>x</td><td class=\"n\">0</td></tr>\n"
              "</table>\n");
    EXPECT_EQ(renderTemplate("object_table.mustache", {{"columns", json::array()}, {"rows", json::array()}}),
              "<table class=\"t\">\n<tr></tr>\n</table>\n");
    // plan_document: an empty title and a null note are left out.
    const json doc = {{"blocks", {{{"title", ""}, {"note", nullptr}, {"table", false}}}},
                      {"scalars", {{"rows", {{{"k", "pairs"}, {"v", 0}, {"numeric", false}}}}}}};
    EXPECT_EQ(renderTemplate("plan_document.mustache", doc),
              "<table class=\"t\">\n<tr><th>pairs</th><td>0</td></tr>\n</table>\n");
}

TEST(Template, StylesAndScriptsAreEmbeddedAsPartials) {
    const std::string page = ag::report::detail::renderTemplate("report.html.mustache", json::object());
    EXPECT_EQ(page.rfind("<!DOCTYPE html>\n", 0), 0u) << page.substr(0, 40);
    EXPECT_NE(page.find("--accent:#1f6feb"), std::string::npos);                        // base.css
    EXPECT_NE(page.find("window.agZoom = z;"), std::string::npos);                      // report.js
    EXPECT_NE(page.find("th.asc::after { content: \" \\25B2\"; }"), std::string::npos); // ▲, not a backslash
}

TEST(Template, AMissingTemplateIsAnInternalError) {
    EXPECT_THROW(ag::report::detail::renderTemplate("nope.mustache", json::object()), ag::InternalError);
}

} // namespace
