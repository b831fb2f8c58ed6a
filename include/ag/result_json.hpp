#pragma once
/// @file result_json.hpp
/// The `areagraph.json` document and the `labels.png` image written by `areagraph run` (issue 2 contract).
///
/// Document layout (keys sorted by nlohmann::json; numbers rounded to 1e-6 m / 1e-4 px so output is stable):
///   format, version, minor_version, map{name, source, width, height, resolution, origin[x,y,yaw]},
///   areas[{id, kind, room_id, polygons_px, polygons_world, area_m2, cells, neighbours, passages,
///          label_point_px, label_point_world}],
///   passages[{id, kind ("door" | "contact"), line_px, line_world, center_px, center_world, areas[a,b], width_m}],
///   topology{vertices[{id, p_px, p_world, clearance_px, clearance_m}],
///            edges[{id, a, b, polyline_px, polyline_world, length_px, length_m, dead_end}]},
///   params{<every dotted key of paramTable>: value, alpha{radius_px, radius_m, alpha_px2, source, reason,
///          neck_clearances_px}},
///   counts{...}, timings{<stage>: ms, total: ms}, scores{...} (only with ground truth).
/// A polygon is {outer: [[x,y],...], holes: [[[x,y],...],...]}; points are [x, y].
#include "ag/area_graph.hpp"
#include "ag/eval.hpp"
#include "ag/pipeline.hpp"

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ag {

/// areagraph.json's minor version: version 1 documents gain fields, never lose or change one, so a reader of
/// version 1 reads every minor. 1: passages[].kind ("door" | "contact"; contacts are the pieces of border where two
/// areas touch without a door line, width_m their border length), counts.door_passages, counts.contact_passages.
inline constexpr int kAreaGraphJsonMinorVersion = 1;

/// Builds the whole areagraph.json document. Deterministic: the same result gives the same dump()
/// except for the "timings" object.
/// @param[in] r      the pipeline result (effective params, every intermediate, timings)
/// @param[in] score  ground-truth scores, or nullptr (then no "scores" key)
nlohmann::json areaGraphJson(const PipelineResult &r, const SegmentationScore *score);

/// The scores as a JSON object {recall_per_room, precision_per_room, recall_pixel, precision_pixel, gt_rooms,
/// segments, room_f1, matched_rooms}.
nlohmann::json scoreJson(const SegmentationScore &s);

/// The per-room errors as areagraph.json's "room_errors" object (only with ground truth): {merged_rooms,
/// split_rooms, outside_cells, rooms[{room, cells, best_area (area id, -1 = none), recall, precision, iou,
/// merged_with[GT room ids], split_into[area ids], label_point_px}]}.
nlohmann::json roomErrorsJson(const SegmentationErrors &e);

/// The scores as text, one `name value` line each (as printed by `areagraph eval`): the six lines of the
/// per-room and pixel-weighted scores, then room_f1 and matched_rooms.
std::string scoreText(const SegmentationScore &s);

/// The label image of `labels.png`: area id + 1 on labelled cells, 0 elsewhere, row-major.
/// @throws InternalError if an area id does not fit into 16 bits.
std::vector<uint16_t> labelsImage(const AreaGraph &g);

/// Serialises `doc` as written to disk: one key per line (1-space indent), points and rings inline, final newline.
std::string dumpJson(const nlohmann::json &doc);

} // namespace ag
