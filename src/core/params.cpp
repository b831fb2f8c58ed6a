#include "ag/params.hpp"

#include "ag/errors.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

namespace ag {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

ParamInfo dbl(std::string key, double *v, double lo, double hi, bool loExcl, std::string doc) {
    ParamInfo info;
    info.key = std::move(key);
    info.type = ParamInfo::Type::kDouble;
    info.minValue = lo;
    info.maxValue = hi;
    info.minExclusive = loExcl;
    info.doc = std::move(doc);
    info.d = v;
    return info;
}

ParamInfo integer(std::string key, int *v, int lo, int hi, std::string doc) {
    ParamInfo info;
    info.key = std::move(key);
    info.type = ParamInfo::Type::kInt;
    info.minValue = lo;
    info.maxValue = hi;
    info.doc = std::move(doc);
    info.i = v;
    return info;
}

ParamInfo boolean(std::string key, bool *v, std::string doc) {
    ParamInfo info;
    info.key = std::move(key);
    info.type = ParamInfo::Type::kBool;
    info.doc = std::move(doc);
    info.b = v;
    return info;
}

std::string rangeText(const ParamInfo &info) {
    std::ostringstream os;
    os << (info.minExclusive ? "(" : "[") << info.minValue << ", ";
    if (std::isinf(info.maxValue)) {
        os << "inf)";
    } else {
        os << info.maxValue << "]";
    }
    return os.str();
}

std::string checkRange(const ParamInfo &info, double v) {
    const bool low = info.minExclusive ? v <= info.minValue : v < info.minValue;
    if (!std::isfinite(v) || low || v > info.maxValue) {
        std::ostringstream os;
        os << "parameter '" << info.key << "': value " << v << " out of range " << rangeText(info);
        return os.str();
    }
    return {};
}

} // namespace

std::vector<ParamInfo> paramTable(Params &p) {
    return {
        dbl("map.default_resolution_m", &p.map.defaultResolutionM, 0, 1000, true, "resolution of bare images [m/cell]"),
        dbl("map.occupied_thresh", &p.map.occupiedThresh, 0, 1, false, "occupied above this probability"),
        dbl("map.free_thresh", &p.map.freeThresh, 0, 1, false, "free below this probability"),
        boolean("map.unknown_is_obstacle", &p.map.unknownIsObstacle, "unknown cells are obstacles"),
        dbl("map.max_megapixels", &p.map.maxMegapixels, 0, kInf, true, "refuse larger maps [MP]"),
        dbl("map.max_memory_gib", &p.map.maxMemoryGiB, 0, kInf, true, "refuse maps needing more memory [GiB]"),
        dbl("map.wall_band_m", &p.map.wallBandM, 0, kInf, false, "figures: walls this thick, outside beyond [m]"),
        dbl("map.thickest_obstacle_m", &p.map.thickestObstacleM, 0, kInf, true,
            "figures: thicker enclosed regions are outside [m]"),
        dbl("preprocess.speck_max_area_m2", &p.preprocess.speckMaxAreaM2, 0, kInf, false,
            "remove obstacle specks up to this area [m^2]"),
        dbl("voronoi.clearance_m", &p.voronoi.clearanceM, 0, kInf, true, "minimum Voronoi edge clearance [m]"),
        dbl("voronoi.boundary_alpha_m", &p.voronoi.boundaryAlphaM, 0, kInf, true,
            "alpha radius of the mapped-region boundary [m]"),
        integer("voronoi.dead_end_rounds", &p.voronoi.deadEndRounds, 0, 100, "rounds of dead-end removal"),
        dbl("voronoi.dead_end_max_length_m", &p.voronoi.deadEndMaxLengthM, 0, kInf, false,
            "remove dead ends shorter than this [m]"),
        dbl("voronoi.merge_vertices_m", &p.voronoi.mergeVerticesM, 0, kInf, false, "merge junctions closer than [m]"),
        dbl("rooms.door_width_m", &p.rooms.doorWidthM, 0, kInf, false, "widest door, 0 = auto [m]"),
        dbl("rooms.corridor_width_m", &p.rooms.corridorWidthM, 0, kInf, false, "narrowest corridor, 0 = auto [m]"),
        dbl("rooms.alpha_radius_m", &p.rooms.alphaRadiusM, 0, kInf, false, "explicit alpha radius, 0 = auto [m]"),
        dbl("rooms.min_room_area_m2", &p.rooms.minRoomAreaM2, 0, kInf, false, "smallest room [m^2]"),
        dbl("rooms.clutter_max_area_m2", &p.rooms.clutterMaxAreaM2, 0, kInf, false,
            "obstacle blobs up to this size do not bound rooms [m^2]"),
        dbl("rooms.wall_min_elongation", &p.rooms.wallMinElongation, 1, kInf, false,
            "blobs this elongated are walls, not clutter"),
        dbl("rooms.wall_piece_min_length_m", &p.rooms.wallPieceMinLengthM, 0, kInf, false,
            "thin solid blobs this long along their middle are walls (T, L pieces), 0 = off [m]"),
        dbl("rooms.door_min_width_m", &p.rooms.doorMinWidthM, 0, kInf, false, "auto: narrowest possible door [m]"),
        dbl("rooms.door_max_width_m", &p.rooms.doorMaxWidthM, 0, kInf, true, "auto: widest possible door [m]"),
        dbl("rooms.neck_ratio", &p.rooms.neckRatio, 0, 1, false, "auto: door neck / wider side's width"),
        dbl("rooms.neck_ratio_narrow_side", &p.rooms.neckRatioNarrowSide, 0, 1, false,
            "auto: door neck / narrower side's width"),
        dbl("rooms.wall_gap_reach_m", &p.rooms.wallGapReachM, 0, kInf, false,
            "auto: a gap whose wall runs on this far along its line beyond both jambs is a door, 0 = off [m]"),
        dbl("rooms.wall_gap_face_m", &p.rooms.wallGapFaceM, 0, kInf, true,
            "auto: thickest wall for the wall-gap test [m]"),
        dbl("rooms.wall_gap_max_slant", &p.rooms.wallGapMaxSlant, 0, kInf, false,
            "auto: a wall gap's wall faces may drift off its line by this much per unit length, 0 = not tested"),
        dbl("rooms.wall_gap_tee_stem_m", &p.rooms.wallGapTeeStemM, 0, kInf, false,
            "auto: a wall gap's jamb may be a T whose partition runs at least this far, 0 = no T jambs [m]"),
        boolean("rooms.wall_gap_leaves_through_end", &p.rooms.wallGapLeavesThroughEnd,
                "auto: beyond a wall gap's jamb the line leaves the wall through its end, not through a face"),
        boolean("rooms.join_corridor_mouths", &p.rooms.joinCorridorMouths,
                "auto: a wall gap across a side corridor's mouth onto a corridor is no door"),
        boolean(
            "rooms.jambless_gap_opens_out", &p.rooms.jamblessGapOpensOut,
            "auto: a wall gap with a jamb at neither end is a door only where its wider side opens out (neck_ratio)"),
        dbl("rooms.tube_ratio", &p.rooms.tubeRatio, 0, 1, false,
            "auto: a neck this much narrower than both sides, in a strip, makes the strip a region, 0 = off"),
        dbl("rooms.tube_min_length", &p.rooms.tubeMinLength, 0, kInf, false,
            "auto: ... when the strip is this many times as long as wide"),
        integer("rooms.porous_min_gaps", &p.rooms.porousMinGaps, 0, 1000000,
                "auto: this many doors between two "
                "regions make them one (porous partition), 0 = never"),
        dbl("areas.min_area_m2", &p.areas.minAreaM2, 0, kInf, false, "merge smaller areas [m^2]"),
        dbl("areas.corridor_min_area_m2", &p.areas.corridorMinAreaM2, 0, kInf, false,
            "smallest non-room part that becomes a corridor area [m^2]"),
        dbl("areas.island_min_area_m2", &p.areas.islandMinAreaM2, 0, kInf, false,
            "unreached free pockets become areas from this size [m^2]"),
        dbl("areas.open_contact_ratio", &p.areas.openContactRatio, 0, 1, false,
            "merge areas touching along this share of the narrower width (0 = off)"),
        dbl("areas.junction_max_disks", &p.areas.junctionMaxDisks, 0, kInf, false,
            "merge corridor-junction rooms up to this many alpha disks (0 = off)"),
        dbl("areas.corridor_elongation", &p.areas.corridorElongation, 0, kInf, false,
            "corridor kind: area / typical width^2 at least this (L / w)"),
        dbl("areas.corridor_widest_elongation", &p.areas.corridorWidestElongation, 0, kInf, false,
            "corridor kind: and area / widest circle diameter^2 at least this"),
        boolean("areas.split_corridors", &p.areas.splitCorridors, "one area per non-room edge"),
        dbl("areas.contact_covered_px", &p.areas.contactCoveredPx, 0, kInf, false,
            "contact passages: a border cell this close to a door line of its pair is covered [px]"),
        dbl("areas.contact_span_px", &p.areas.contactSpanPx, 0, kInf, true,
            "contact passages: an uncovered border stretch is split into pieces of at most this span [px]"),
        dbl("areas.contact_node_px", &p.areas.contactNodePx, 0, kInf, false,
            "contact passages: a border cell is covered only this close to the door's centre, 0 = no limit [px]"),
        dbl("plan.robot_radius_m", &p.plan.robotRadiusM, 0, kInf, false, "obstacle inflation [m]"),
        dbl("plan.min_clearance_m", &p.plan.minClearanceM, 0, kInf, false, "shortened path clearance [m]"),
        boolean("plan.shorten", &p.plan.shorten, "shorten voronoi paths"),
        dbl("plan.max_detour", &p.plan.maxDetour, 1, kInf, false,
            "voronoi: a path piece inside one area at most this x its grid distance there"),
        integer("plan.refine_cells", &p.plan.refineCells, 0, 100000000,
                "voronoi: cells one refineByGrid check settles at most"),
        integer("plan.field_cache_cells", &p.plan.fieldCacheCells, 0, 1000000000,
                "voronoi: cells of passage distance fields a query workspace keeps"),
        dbl("plan.short_path_m", &p.plan.shortPathM, 0, kInf, false,
            "voronoi: full shortening effort up to this path length [m]"),
        integer("plan.link_candidates", &p.plan.linkCandidates, 1, 64,
                "nearest Topology points tried when joining a cell to the graph"),
        dbl("plan.topo_simplify_px", &p.plan.topoSimplifyPx, 0, kInf, false,
            "voronoi: Topology polylines simplified by chords straying at most this [px]"),
        dbl("plan.topo_max_chord_m", &p.plan.topoMaxChordM, 0, kInf, true, "voronoi: ... and no longer than this [m]"),
        integer("plan.sight_edge_passes", &p.plan.sightEdgePasses, 0, 100,
                "voronoi: string-pulling passes on an edge from its sight path"),
        integer("plan.sight_edge_corner_rounds", &p.plan.sightEdgeCornerRounds, 0, 100,
                "voronoi: corner-cutting rounds on such an edge"),
        integer("plan.voronoi_field_cells", &p.plan.voronoiFieldCells, 0, 1000000000,
                "voronoi: cells of distance fields kept for node sides without a Topology point"),
        integer("plan.port_zone_steps", &p.plan.portZoneSteps, 0, 1000,
                "astar, voronoi grid pieces: a port zone reaches this many grid steps [cells]"),
        integer("plan.astar_field_cells", &p.plan.astarFieldCells, 0, 1000000000,
                "astar: per-node distance fields built when they fit in this many cells"),
        dbl("plan.straight_slack", &p.plan.straightSlack, 1, kInf, false,
            "a path within this x its straight distance is not routed around"),
        dbl("plan.leg_estimate", &p.plan.legEstimate, 1, kInf, false,
            "voronoi: an unchecked leg costs this x its straight length"),
        dbl("plan.astar_cross_replan_m", &p.plan.astarCrossReplanM, 0, kInf, false,
            "astar: grid A* re-plans this far either side of each passage [m]"),
        dbl("plan.astar_cross_cells_per_px", &p.plan.astarCrossCellsPerPx, 0, kInf, false,
            "astar: a crossing re-plan settles at most this many cells per px of its piece, 0 = no limit [cells/px]"),
        dbl("plan.voronoi_cross_replan_m", &p.plan.voronoiCrossReplanM, 0, kInf, false,
            "voronoi: a bent path piece this far either side of a passage is re-planned by grid A* [m]"),
        dbl("plan.voronoi_cross_min_gain", &p.plan.voronoiCrossMinGain, 0, kInf, false,
            "voronoi: a crossing is re-planned only if that could shorten the path by this share of its length"),
        dbl("plan.voronoi_cross_cells_per_px", &p.plan.voronoiCrossCellsPerPx, 0, kInf, false,
            "voronoi: a crossing re-plan settles at most this many cells per px of its piece [cells/px]"),
        boolean("plan.straight_pairs", &p.plan.straightPairs,
                "astar, voronoi: a pair whose ends see each other is the straight segment"),
        dbl("plan.short_query_m", &p.plan.shortQueryM, 0, kInf, false,
            "astar, voronoi: ends this close first try a grid A* of at most short_query_cells [m]"),
        integer("plan.short_query_cells", &p.plan.shortQueryCells, 0, 100000000,
                "astar, voronoi: cells that grid A* settles at most, 0 = never [cells]"),
        dbl("plan.short_query_detour", &p.plan.shortQueryDetour, 0, kInf, false,
            "astar, voronoi: the short-pair grid A* stops at this x the ends' octile distance, 0 = no limit"),
        dbl("plan.grid_tie_weight", &p.plan.gridTieWeight, 1, kInf, false,
            "astar, voronoi: heuristic weight of their own path-finding grid A* (ties towards the goal)"),
        dbl("plan.cross_window_max_m", &p.plan.crossWindowMaxM, 0, kInf, false,
            "astar, voronoi: a merged crossing re-plan window spans at most this much path, 0 = no limit [m]"),
        dbl("plan.same_area_cells_per_px", &p.plan.sameAreaCellsPerPx, 0, kInf, false,
            "voronoi: a same-area pair's whole-map check settles at most this many cells per px, 0 = no limit"),
        boolean("plan.same_area_route_bound", &p.plan.sameAreaRouteBound,
                "astar, voronoi: a same-area pair's search inside its area stops at its route out and back's length"),
        dbl("plan.leak_cover_px", &p.plan.leakCoverPx, -1, kInf, false,
            "a border cell this close to a passage line of its two areas is covered; < 0 = all areas leak [px]"),
        integer("plan.climb_steps", &p.plan.climbSteps, 0, 100000,
                "voronoi: a blind query end climbs the clearance field this many cells [cells]"),
        integer("plan.query_passes", &p.plan.queryPasses, 0, 100,
                "voronoi: string-pulling passes on query pieces and joined paths"),
        integer("plan.leg_passes", &p.plan.legPasses, 0, 100, "voronoi: string-pulling passes on a sight-tree leg"),
        integer("plan.query_corner_rounds", &p.plan.queryCornerRounds, 0, 100,
                "voronoi: corner-cutting rounds on query pieces and legs"),
        integer("plan.join_corner_rounds", &p.plan.joinCornerRounds, 0, 100,
                "voronoi: corner-cutting rounds on a joined path beyond short_path_m"),
        integer("plan.short_passes", &p.plan.shortPasses, 0, 100,
                "voronoi: string-pulling passes on a joined path up to short_path_m"),
        integer("plan.short_corner_rounds", &p.plan.shortCornerRounds, 0, 100,
                "voronoi: corner-cutting rounds on a joined path up to short_path_m"),
        dbl("plan.shorten_step_px", &p.plan.shortenStepPx, 0, kInf, true,
            "shortening resamples a path at this spacing between passes [px]"),
    };
}

std::string currentParamKey(const std::string &key) {
    // Keys that moved to another stage keep working (contact passages became part of the Area Graph, step 5).
    static const std::pair<const char *, const char *> kMoved[] = {
        {"plan.contact_covered_px", "areas.contact_covered_px"},
        {"plan.contact_span_px", "areas.contact_span_px"},
        {"plan.contact_node_px", "areas.contact_node_px"},
    };
    for (const auto &[from, to] : kMoved) {
        if (key == from) {
            return to;
        }
    }
    return key;
}

void setParam(Params &p, const std::string &keyIn, const std::string &value) {
    const std::string key = currentParamKey(keyIn);
    for (ParamInfo &info : paramTable(p)) {
        if (info.key != key) {
            continue;
        }
        const char *s = value.c_str();
        char *end = nullptr;
        switch (info.type) {
        case ParamInfo::Type::kBool:
            if (value == "true" || value == "1" || value == "yes" || value == "on") {
                *info.b = true;
            } else if (value == "false" || value == "0" || value == "no" || value == "off") {
                *info.b = false;
            } else {
                throw UsageError("parameter '" + key + "': expected a boolean, got '" + value + "'");
            }
            return;
        case ParamInfo::Type::kInt: {
            const long v = std::strtol(s, &end, 10);
            if (value.empty() || *end != '\0') {
                throw UsageError("parameter '" + key + "': expected an integer, got '" + value + "'");
            }
            if (auto err = checkRange(info, static_cast<double>(v)); !err.empty()) {
                throw UsageError(err);
            }
            *info.i = static_cast<int>(v);
            return;
        }
        case ParamInfo::Type::kDouble: {
            const double v = std::strtod(s, &end);
            if (value.empty() || *end != '\0') {
                throw UsageError("parameter '" + key + "': expected a number, got '" + value + "'");
            }
            if (auto err = checkRange(info, v); !err.empty()) {
                throw UsageError(err);
            }
            *info.d = v;
            return;
        }
        }
    }
    throw UsageError("unknown parameter '" + key + "'");
}

void validate(const Params &pIn) {
    Params p = pIn;
    std::string problems;
    for (const ParamInfo &info : paramTable(p)) {
        double v = 0;
        if (info.type == ParamInfo::Type::kDouble) {
            v = *info.d;
        } else if (info.type == ParamInfo::Type::kInt) {
            v = *info.i;
        } else {
            continue;
        }
        if (auto err = checkRange(info, v); !err.empty()) {
            problems += (problems.empty() ? "" : "; ") + err;
        }
    }
    if (p.map.freeThresh > p.map.occupiedThresh) {
        problems += std::string(problems.empty() ? "" : "; ") +
                    "parameter 'map.free_thresh' must not exceed 'map.occupied_thresh'";
    }
    if (p.rooms.doorWidthM > 0 && p.rooms.corridorWidthM > 0 && p.rooms.doorWidthM > p.rooms.corridorWidthM) {
        // Allowed (the paper's intel map has this); the room stage clamps and reports it.
    }
    if (!problems.empty()) {
        throw UsageError(problems);
    }
}

std::vector<std::pair<std::string, std::string>> paramValues(const Params &pIn) {
    Params p = pIn;
    std::vector<std::pair<std::string, std::string>> out;
    for (const ParamInfo &info : paramTable(p)) {
        std::ostringstream os;
        if (info.type == ParamInfo::Type::kDouble) {
            os << *info.d;
        } else if (info.type == ParamInfo::Type::kInt) {
            os << *info.i;
        } else {
            os << (*info.b ? "true" : "false");
        }
        out.emplace_back(info.key, os.str());
    }
    return out;
}

} // namespace ag
