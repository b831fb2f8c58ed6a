#pragma once
/// @file params.hpp
/// Per-stage parameter structs. The YAML config mirrors them 1:1 (`stage: {key: value}`), and
/// `--set stage.key=value` addresses one field. All keys are listed once, in `paramTable` (params.cpp).
#include <string>
#include <utility>
#include <vector>

namespace ag {

/// Map loading (bare images and YAML fallbacks).
struct MapParams {
    double defaultResolutionM = 0.05; ///< resolution of a bare image when none is given [m/cell] [> 0]
    double occupiedThresh = 0.65;     ///< occupancy probability above which a cell is occupied [0..1]
    double freeThresh = 0.08; ///< bare images: occupancy probability below which a cell is free (grey >= 235); YAML
                              ///< maps use their own free_thresh [0..1]
    bool unknownIsObstacle = true; ///< treat unknown cells as obstacles (Voronoi sites)
    double maxMegapixels = 150.0;  ///< refuse maps larger than this [MP] [> 0]
    double maxMemoryGiB = 8.0;     ///< refuse maps whose estimated peak memory exceeds this [GiB] [> 0]
    double wallBandM = 0.2; ///< figures: non-free cells within this of the building's free space are its walls (drawn
                            ///< as the map has them); farther ones reached from the map border or outside the mapped
                            ///< region are drawn as outside (cell_classes.hpp) [m] [>= 0]
    double thickestObstacleM = 2.0; ///< figures: an enclosed non-free region thicker than this is drawn as outside (a
                                    ///< courtyard, an unmapped part), thinner ones as obstacles [m] [> 0]
};

/// Step 1: denoising.
struct PreprocessParams {
    double speckMaxAreaM2 = 0.05; ///< obstacle components up to this size are removed as noise [m^2] [>= 0]
};

/// Step 2: Voronoi diagram and its pruning to the Topology Graph.
struct VoronoiParams {
    double clearanceM = 0.15;       ///< drop Voronoi edges closer to obstacles than this [m] [> 0]
    double boundaryAlphaM = 2.0;    ///< radius of the alpha shape that outlines the mapped region [m] [> 0]
    int deadEndRounds = 3;          ///< rounds of dead-end removal [0..100]
    double deadEndMaxLengthM = 1.5; ///< only dead ends shorter than this are removed [m] [>= 0]
    double mergeVerticesM = 0.3;    ///< junctions closer than this are merged [m] [>= 0]
};

/// Step 4: alpha-shape rooms. alpha = R^2 with R in pixels.
struct RoomParams {
    double doorWidthM = 0.0;        ///< widest door; 0 = derive from the map. alpha >= (door/2)^2 [m] [>= 0]
    double corridorWidthM = 0.0;    ///< narrowest corridor; 0 = derive. alpha <= (corridor/2)^2 [m] [>= 0]
    double alphaRadiusM = 0.0;      ///< explicit R (overrides widths); 0 = not set [m] [>= 0]
    double minRoomAreaM2 = 1.0;     ///< alpha-shape components smaller than this are not rooms [m^2] [>= 0]
    double clutterMaxAreaM2 = 1.5;  ///< obstacle blobs up to this size are furniture, not walls, for rooms [m^2] [>= 0]
    double wallMinElongation = 4.0; ///< blobs at least this elongated (axis ratio) are walls, never clutter [>= 1]
    double wallPieceMinLengthM = 1.5; ///< a blob no thicker than rooms.wall_gap_face_m, solid (no hole) and at least
                                      ///< this long and wall_min_elongation x its thickness along its middle is a
                                      ///< piece of wall (a free-standing T or L of partitions), never clutter;
                                      ///< 0 = off [m] [>= 0]
    double doorMinWidthM = 0.5;       ///< auto mode: necks narrower than this are cracks, not doors [m] [>= 0]
    double doorMaxWidthM = 4.0;       ///< auto mode: necks wider than this are not doors [m] [> 0]
    double neckRatio = 0.6; ///< auto mode: a neck is a door if at most this times the wider side's widest empty
                            ///< circle (radius) [0..1]
    double neckRatioNarrowSide = 0.7; ///< auto mode: ... and at most this times the narrower side's [0..1]
    double wallGapReachM = 0.25;  ///< auto mode: a neck whose jambs are wall ends, the wall running on along its line
                                  ///< at least this far beyond both, is a door whatever the ratios; 0 = off [m] [>= 0]
    double wallGapFaceM = 0.4;    ///< auto mode: thickest wall for that test (both faces free within this) [m] [> 0]
    double wallGapMaxSlant = 0.6; ///< auto mode: ... and the wall's faces run along the line: their distances from it
                                  ///< change by at most this much per unit length (tangent of the angle; a line that
                                  ///< crosses a wall's end at a slant is no gap in it); 0 = not tested [>= 0]
    double wallGapTeeStemM = 2.0; ///< auto mode: a jamb may be a T, the wall running on along the line and a partition
                                  ///< leaving it at the jamb, when that partition runs at least this far (a cubicle's
                                  ///< side wall meeting its open front); 0 = no T jambs [m] [>= 0]
    bool wallGapLeavesThroughEnd = true; ///< auto mode: ... and within half a wall's thickness beyond that reach the
                                         ///< line leaves the wall only through an end, into space open on both sides,
                                         ///< not through a face (a line from a wall's corner at a slant is no gap)
    bool joinCorridorMouths = true; ///< auto mode: a wall gap across a side corridor's mouth, where it meets a corridor
                                    ///< running along the gap, is no door: both are one corridor system (as the
                                    ///< Bormann benchmark draws them)
    bool jamblessGapOpensOut = true; ///< auto mode: a wall gap with a jamb at neither end (a T at one, a wall's end at
                                     ///< the other) is a door only where it is at most neck_ratio x its wider side's
                                     ///< widest circle (a connector's mouth onto a hall, not a cut across a corridor)
    double tubeRatio = 0.4;          ///< auto mode: a door neck at most this times both sides' widest circles that lies
                                     ///< in a strip of about its width (a corridor between halls) makes the strip its
                                     ///< own region, cut where it opens out; 0 = off [0..1]
    double tubeMinLength = 3.0; ///< auto mode: ... when the strip is at least this many times as long as wide [>= 0]
    int porousMinGaps = 3;      ///< auto mode: two regions apart at this many door necks or more are one (a porous
                                ///< partition: racking, screens); 0 = never [>= 0]
};

/// Step 5: areas and passages.
struct AreaParams {
    double minAreaM2 = 0.5;         ///< areas smaller than this merge into their largest neighbour [m^2] [>= 0]
    double corridorMinAreaM2 = 2.0; ///< non-room parts of the Topology Graph at least this large become corridor
                                    ///< areas; smaller ones (door gaps) are split between their rooms [m^2] [>= 0]
    double islandMinAreaM2 =
        0.2; ///< free pockets not reached from the Topology Graph become areas from this size [m^2] [>= 0]
    double openContactRatio = 0.75;  ///< areas (not both rooms) touching along at least this share of the narrower
                                     ///< one's width are one space and merge; 0 = never [0..1]
    double junctionMaxDisks = 3.0;   ///< alpha-shape rooms up to this many alpha disks large that open to two or
                                     ///< more neighbours (corridor junctions) merge into them; 0 = never [>= 0]
    double corridorElongation = 3.0; ///< an area joining two or more others is a corridor when its area is at
                                     ///< least this times its typical width squared (L / w; width = 4 x the mean
                                     ///< distance of its cells to the obstacles bounding it: walls, not clutter
                                     ///< nor obstacles standing free inside it; w for a strip) [>= 0]
    double corridorWidestElongation = 2.0; ///< ... and at least this times its widest circle's diameter squared,
                                           ///< to the same obstacles (1 for a square: a hall is no corridor) [>= 0]
    bool splitCorridors = false;           ///< give every non-room Topology Graph edge its own area (paper behaviour)
    // Contact passages (PassageKind::kContact): where two areas touch along a border that no door line covers.
    double contactCoveredPx = 12.0; ///< a border cell this close to a door line of its pair is covered [px] [>= 0]
    double contactSpanPx = 40.0;    ///< an uncovered border stretch is split into contact passages of at most this
                                    ///< span [px] (2 m at 5 cm) [> 0]
    double contactNodePx = 0.0;     ///< ... and covered only within this distance of the door's centre, so the ends
                                    ///< of a wide door get contact passages of their own; 0 = no limit
                                    ///< (README Planning: what 20 px with contact_covered_px 4 does) [px] [>= 0]
};

/// Step 6: Passage Graph and planning.
struct PlanParams {
    double robotRadiusM = 0.0;   ///< obstacle inflation for planning [m] [>= 0]
    double minClearanceM = 0.15; ///< shortened paths keep at least this distance from obstacles [m] [>= 0]
    bool shorten = true;         ///< shorten `voronoi` paths by string pulling
    // The `voronoi` planner's one length guarantee (README, method step 6): every piece of a path inside one area
    // (a query end to a passage, passage to passage, or start to goal in one area) is at most maxDetour times the
    // grid distance between its ends inside that area. A piece longer than maxDetour times its straight distance
    // (the lower bound of that grid distance) is checked by one refineByGrid: a grid A* inside the area bounded by
    // the piece's length / maxDetour; if that finds a way, the grid path (shortened) replaces the piece.
    double maxDetour = 1.05;  ///< the bound: piece length / grid distance inside its area at most this [>= 1]
    int refineCells = 400000; ///< cells one refineByGrid settles at most; a piece whose check runs out of them is
                              ///< kept unchecked (README: where that happens) [>= 0]
    /// Grid distance fields of passage sides a query computes when a leg needs one (kept in its PlanWorkspace for
    /// later queries on the same graph), at most this many cells in total (4 bytes each) [>= 0]
    int fieldCacheCells = 32 << 20;
    double shortPathM = 10.0; ///< a joined path up to this long gets the full shortening effort [m] [>= 0]

    // Passage Graph build (buildPassageGraph).
    int linkCandidates = 8;      ///< joining a cell (port or query end) to the Topology Graph tries this many nearest
                                 ///< points of its area in order [1, 64]
    double topoSimplifyPx = 0.5; ///< voronoi: Topology polylines simplified by chords straying at most this [px] [>= 0]
    double topoMaxChordM = 0.5;  ///< voronoi: ... and no longer than this (query ends join at points) [m] [> 0]
    int sightEdgePasses = 1;     ///< voronoi: string-pulling passes shortening an edge from its sight path [>= 0]
    int sightEdgeCornerRounds = 4;    ///< voronoi: corner-cutting rounds for that edge [>= 0]
    int voronoiFieldCells = 32 << 20; ///< voronoi: grid distance fields of node sides without a Topology point are
                                      ///< kept up to this many cells in total (4 bytes each) [cells] [>= 0]
    int portZoneSteps = 4; ///< astar, voronoi grid pieces: a port zone reaches this many grid steps from the port cell
                           ///< [cells] [>= 0]
    int astarFieldCells = 96 << 20; ///< astar: per-node grid distance fields are built when all of them fit in this
                                    ///< many cells (4 bytes each), else queries search the area [cells] [>= 0]

    // Queries (planPath).
    double straightSlack = 1.02;       ///< a path inside one area no longer than this x its straight distance is not
                                       ///< worth routing around, and a leg is checked only beyond it [>= 1]
    double legEstimate = 1.15;         ///< voronoi: an unchecked leg's cost estimate, this x its straight length [>= 1]
    double astarCrossReplanM = 2.5;    ///< astar: path re-planned by grid A* this far either side of each passage [m]
                                       ///< [>= 0]
    double astarCrossCellsPerPx = 0.0; ///< astar: one crossing re-plan settles at most this many cells per px of the
                                       ///< piece it replaces (and at most refine_cells); 0 = no limit [cells/px]
                                       ///< [>= 0]
    double voronoiCrossReplanM = 1.5;  ///< voronoi: a path piece this far either side of a passage crossing that is
                                       ///< bent more than max_detour over its chord becomes its chord where that is
                                       ///< free, else is re-planned by one grid A* inside the passage's two areas;
                                       ///< 0 = never (README Planning) [m] [>= 0]
    double voronoiCrossMinGain = 0.01; ///< voronoi: ... and only a piece that could shorten the path by this share
                                       ///< of its length (piece length - chord) [fraction] [>= 0]
    double voronoiCrossCellsPerPx = 6.0; ///< voronoi: one crossing re-plan settles at most this many cells per px of
                                         ///< the piece it replaces (and at most refine_cells) [cells/px] [>= 0]
    bool straightPairs = true;     ///< astar, voronoi: a pair whose ends see each other (shortening's shortcut test at
                                   ///< min_clearance_m) is the straight segment between them
    double shortQueryM = 5.0;      ///< astar, voronoi: a query whose ends are at most this far apart first tries grid
                                   ///< A* within shortQueryCells (a short pair is planned as fast as grid A* plans
                                   ///< it) [m] [>= 0]
    int shortQueryCells = 16384;   ///< ... settling at most this many cells; 0 = never [cells] [>= 0]
    double shortQueryDetour = 4.0; ///< ... and only for a path at most this x the ends' octile distance (the
                                   ///< search stops at that length; a pair whose way runs round a wall is left
                                   ///< to the Passage Graph); 0 = no limit [>= 0]
    /// astar, voronoi: heuristic weight of the planners' own grid A* searches that look for a path (short pairs,
    /// astar's same-area pairs and crossing re-plans, fallbacks): just above 1 it breaks ties on f towards the goal,
    /// so on open floor a search follows one shortest path instead of settling every cell of their parallelogram;
    /// a path found is at most this x the shortest. 1 = plain A* (as the grid planner) [>= 1]
    double gridTieWeight = 1.001;
    /// astar, voronoi: a merged window of crossing re-plans (crossings closer than twice their reach are one
    /// window) spans at most this much path; the crossings beyond start the next window, so the cells a query's
    /// re-plans settle grow with the path's length, not with its square. 0 = no limit [m] [>= 0]
    double crossWindowMaxM = 15.0;
    /// voronoi: a same-area pair's check against the whole map (refineByGrid on the whole grid) settles at most
    /// this many cells per px of the path it checks (and at most refine_cells); 0 = no limit [cells/px] [>= 0]
    double sameAreaCellsPerPx = 0.0;
    /// astar (with its per-node distance fields), voronoi: a same-area pair whose direct path is not about straight
    /// first finds its route out through the area's passages and back; the direct path's search inside the area
    /// and its length check stop at that route's length (a longer direct path loses to the route anyway), so a
    /// pair whose area bends far round is not searched further than the map's own shortest way
    bool sameAreaRouteBound = true;
    /// astar, voronoi: a border cell between two areas this close to a passage line between them counts as a way
    /// through that passage; one farther from all makes its areas leak (PassageGraph::areaLeaks), so their
    /// same-area pairs are checked on the whole map. < 0 = every area leaks (always the whole map) [px]
    double leakCoverPx = 6.0;
    int climbSteps = 16; ///< voronoi: a query end that sees no Topology point climbs the clearance field at most
                         ///< this many cells [cells] [>= 0]
    int queryPasses = 0; ///< voronoi: string-pulling passes (after the first) on query pieces and joined paths [>= 0]
    int legPasses = 0;   ///< voronoi: ... on a leg along a sight tree [>= 0]
    int queryCornerRounds = 2;  ///< voronoi: corner-cutting rounds on query pieces and legs [>= 0]
    int joinCornerRounds = 2;   ///< voronoi: ... on the joined path longer than short_path_m [>= 0]
    int shortPasses = 2;        ///< voronoi: string-pulling passes on a joined path up to short_path_m [>= 0]
    int shortCornerRounds = 8;  ///< voronoi: corner-cutting rounds on a joined path up to short_path_m [>= 0]
    double shortenStepPx = 3.0; ///< shortening resamples a path at this spacing between passes [px] [> 0]
    bool operator==(const PlanParams &) const = default;
};

/// All parameters.
struct Params {
    MapParams map;
    PreprocessParams preprocess;
    VoronoiParams voronoi;
    RoomParams rooms;
    AreaParams areas;
    PlanParams plan;
};

/// One entry of the parameter table: dotted key, type, bounds and a pointer into a Params.
struct ParamInfo {
    enum class Type { kDouble, kInt, kBool };
    std::string key; ///< e.g. "voronoi.clearance_m"
    Type type = Type::kDouble;
    double minValue = 0.0;
    double maxValue = 0.0;
    bool minExclusive = false;
    std::string doc;
    double *d = nullptr;
    int *i = nullptr;
    bool *b = nullptr;
};

/// The table of all parameters, pointing into `p`. The one place that lists keys.
std::vector<ParamInfo> paramTable(Params &p);

/// The current name of a parameter key: a key that moved to another stage (plan.contact_covered_px,
/// plan.contact_span_px, plan.contact_node_px -> areas.*) maps to its new name, any other key to itself.
std::string currentParamKey(const std::string &key);

/// Sets one parameter from text. Throws UsageError naming the key on unknown key, bad type or range.
void setParam(Params &p, const std::string &key, const std::string &value);

/// Checks ranges and cross-field constraints; throws UsageError listing every problem.
void validate(const Params &p);

/// All parameters as (key, value text), in table order.
std::vector<std::pair<std::string, std::string>> paramValues(const Params &p);

/// Loads a YAML config (mirrors Params) on top of `p`. Throws UsageError naming file and key.
void loadParamsYaml(Params &p, const std::string &path);

} // namespace ag
