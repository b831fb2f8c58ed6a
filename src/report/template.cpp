#include "template.hpp"

#include "ag/errors.hpp"
#include "html_util.hpp"
#include "templates_data.hpp" // generated: the files of src/report/templates/

#include <kainjow/mustache.hpp>
#include <map>

namespace ag::report::detail {

namespace {

namespace km = kainjow::mustache;
using nlohmann::json;

km::data::type kindOf(const json &j) {
    if (j.is_object()) {
        return km::data::type::object;
    }
    return j.is_array() ? km::data::type::list : km::data::type::bool_false; // a leaf's placeholder
}

/// A view value as mustache data. Empty strings and null are false, as in mustache.js, so {{#note}} skips an
/// empty note; numbers are text as everywhere on the pages.
km::data leaf(const json &j) {
    if (j.is_boolean()) {
        return km::data(j.get<bool>());
    }
    const std::string s = j.is_string() ? j.get<std::string>() : j.is_null() ? "" : text(j);
    return s.empty() ? km::data(false) : km::data(s);
}

/// Fills `out` (an empty object or list of j's kind) in place: kainjow's set() and push_back() copy their
/// argument, so each child is added empty and then filled or moved into, instead of copying every subtree once
/// per level.
void fill(km::data &out, const json &j) {
    if (j.is_object()) {
        for (const auto &[k, v] : j.items()) {
            out.set(k, km::data(kindOf(v)));
            // The entry just added: no const object, only handed out as one.
            auto &entry = const_cast<km::data &>(*out.get(k));
            if (v.is_structured()) {
                fill(entry, v);
            } else {
                entry = leaf(v);
            }
        }
    } else {
        for (const json &v : j) {
            out.push_back(km::data(kindOf(v)));
            auto &entry = const_cast<km::data &>(out.list_value().back());
            if (v.is_structured()) {
                fill(entry, v);
            } else {
                entry = leaf(v);
            }
        }
    }
}

const std::map<std::string, std::string> &files() {
    static const std::map<std::string, std::string> kAll = [] {
        std::map<std::string, std::string> all;
        for (int i = 0; i < embedded::kTemplateCount; ++i) {
            all.emplace(embedded::kTemplates[i].name, embedded::kTemplates[i].text);
        }
        return all;
    }();
    return kAll;
}

} // namespace

std::string renderTemplate(const std::string &name, const json &view) {
    const auto &all = files();
    const auto it = all.find(name);
    if (it == all.end()) {
        throw InternalError("report: no embedded template " + name);
    }
    km::data root(km::data::type::object);
    if (view.is_object()) {
        fill(root, view);
    }
    for (const auto &[file, content] : all) {
        const std::string *text = &content;
        root.set(file, km::partial([text] { return *text; }));
    }
    km::mustache page(it->second);
    page.set_custom_escape([](const std::string &s) { return esc(s); });
    std::string out = page.render(root);
    if (!page.is_valid()) {
        throw InternalError("report: template " + name + ": " + page.error_message());
    }
    return out;
}

} // namespace ag::report::detail
