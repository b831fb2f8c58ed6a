#include "ag/export/export.hpp"

#include "ag/errors.hpp"
#include "ag/export/geojson.hpp"
#include "ag/export/graph_export.hpp"
#include "ag/export/rosmap.hpp"
#include "ag/fs_util.hpp"
#include "ag/parse_number.hpp"
#include "ag/passage_graph.hpp"
#include "ag/planning.hpp"

#include <algorithm>
#include <cctype>
#include <utility>

namespace ag {

namespace {

constexpr const char *kKnown = "geojson, osmag, graphml, dot, rosmap, all, none";

std::string lower(std::string s) {
    for (char &c : s) {
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
    return s;
}

} // namespace

std::vector<ExportFormat> allExportFormats() {
    return {ExportFormat::kGeoJson, ExportFormat::kOsmAg, ExportFormat::kGraphMl, ExportFormat::kDot,
            ExportFormat::kRosMap};
}

std::string exportFormatName(ExportFormat f) {
    switch (f) {
    case ExportFormat::kGeoJson:
        return "geojson";
    case ExportFormat::kOsmAg:
        return "osmag";
    case ExportFormat::kGraphMl:
        return "graphml";
    case ExportFormat::kDot:
        return "dot";
    case ExportFormat::kRosMap:
        return "rosmap";
    }
    throw InternalError("export: unknown format enum");
}

std::vector<std::string> exportFileNames(ExportFormat f) {
    switch (f) {
    case ExportFormat::kGeoJson:
        return {"areagraph.geojson"};
    case ExportFormat::kOsmAg:
        return {"areagraph.osm"};
    case ExportFormat::kGraphMl:
        return {"area_graph.graphml", "passage_graph.graphml"};
    case ExportFormat::kDot:
        return {"area_graph.dot", "passage_graph.dot"};
    case ExportFormat::kRosMap:
        return {"labels.pgm", "labels.yaml"};
    }
    throw InternalError("export: unknown format enum");
}

std::vector<ExportFormat> parseExportFormats(const std::string &list) {
    std::vector<ExportFormat> out;
    auto add = [&out](ExportFormat f) {
        if (std::find(out.begin(), out.end(), f) == out.end()) {
            out.push_back(f);
        }
    };
    const std::string whole = lower(trim(list));
    if (whole == "none") {
        return out;
    }
    size_t start = 0;
    while (start <= list.size()) {
        const size_t comma = std::min(list.find(',', start), list.size());
        const std::string name = lower(trim(list.substr(start, comma - start)));
        start = comma + 1;
        if (name == "none") {
            throw UsageError("--export: 'none' cannot be combined with other formats in '" + list + "'");
        }
        if (name == "all") {
            for (ExportFormat f : allExportFormats()) {
                add(f);
            }
            continue;
        }
        bool found = false;
        for (ExportFormat f : allExportFormats()) {
            if (name == exportFormatName(f)) {
                add(f);
                found = true;
            }
        }
        if (!found) {
            const std::string shown = name.empty() ? "'' (empty entry)" : "'" + name + "'";
            throw UsageError("--export: unknown format " + shown + " in '" + list + "' (known: " + kKnown + ")");
        }
    }
    return out;
}

bool planExportPassageGraph(const PipelineResult &r, PassageGraph &out) {
    const AreaGraph &g = r.areaGraph;
    const OccupancyGrid &grid = r.clean.grid;
    const size_t cells = static_cast<size_t>(grid.meta.width) * static_cast<size_t>(grid.meta.height);
    if (g.passages.empty() || cells == 0 || grid.cells.size() != cells || g.labels.size() != cells) {
        return false;
    }
    // The planning stage itself, so the exported graph is the one `plan` and the figures read.
    BuildContext quiet;
    out = std::move(buildPlanning(r, r.params.plan, quiet).voronoi);
    return true;
}

std::vector<std::string> writeExports(const PipelineResult &r, const std::string &dir, const ExportOptions &opt) {
    validateOsmAgOptions(opt.osm);
    // An empty Area Graph (degenerate map) may carry no meta; the grid's is the same map.
    const AreaGraph *gp = &r.areaGraph;
    AreaGraph withMeta;
    if (r.areaGraph.meta.width == 0 && r.areaGraph.meta.height == 0) {
        withMeta = r.areaGraph;
        withMeta.meta = r.grid.meta;
        gp = &withMeta;
    }
    const AreaGraph &g = *gp;
    // The Passage Graph is built only if a graph file is written, and only once for GraphML and dot.
    const bool graphs = std::any_of(opt.formats.begin(), opt.formats.end(), [](ExportFormat f) {
        return f == ExportFormat::kGraphMl || f == ExportFormat::kDot;
    });
    PassageGraph planned;
    const PassageGraph *pg = opt.passageGraph;
    if (graphs && pg == nullptr && opt.planPassageGraph && planExportPassageGraph(r, planned)) {
        pg = &planned;
    }
    const ExportGraph areaGraph = graphs ? areaGraphExport(g) : ExportGraph{};
    const ExportGraph passageGraph = !graphs         ? ExportGraph{}
                                     : pg != nullptr ? passageGraphExport(g, *pg)
                                                     : passageGraphExport(g);
    std::vector<std::string> written;
    auto put = [&](const std::string &name, const std::string &bytes) {
        writeFileAtomic(dir + "/" + name, bytes);
        written.push_back(name);
    };
    for (ExportFormat f : opt.formats) {
        switch (f) {
        case ExportFormat::kGeoJson:
            put("areagraph.geojson", geoJsonText(g));
            break;
        case ExportFormat::kOsmAg:
            put("areagraph.osm", osmAgXml(g, opt.osm));
            break;
        case ExportFormat::kGraphMl:
            put("area_graph.graphml", graphMlText(areaGraph));
            put("passage_graph.graphml", graphMlText(passageGraph));
            break;
        case ExportFormat::kDot:
            put("area_graph.dot", dotText(areaGraph));
            put("passage_graph.dot", dotText(passageGraph));
            break;
        case ExportFormat::kRosMap:
            put("labels.pgm", labelsPgm(g));
            put("labels.yaml", labelsYaml(g.meta, "labels.pgm"));
            break;
        }
    }
    return written;
}

} // namespace ag
