#pragma once
/// @file rooms.hpp
/// Step 4: rooms as alpha shapes with alpha = R^2, and the choice of R.
#include "ag/params.hpp"
#include "ag/preprocess.hpp"
#include "ag/voronoi.hpp"

#include <string>
#include <vector>

namespace ag {

struct AlphaRoom {
    int32_t id = -1;
    std::vector<Ring> outlines;  ///< boundary rings of the room's alpha-shape region [px]
    double areaPx = 0.0;         ///< [px^2]
    double maxClearancePx = 0.0; ///< largest empty disk radius inside [px]
    bool operator==(const AlphaRoom &) const = default;
};

struct RoomSet {
    double radiusPx = 0.0;                ///< R [px]
    double alphaPx2 = 0.0;                ///< alpha = R^2 [px^2]
    std::string alphaSource;              ///< "auto" (per-neck), "widths", "explicit"
    double doorMinPx = 0.0;               ///< rooms.door_min_width_m [px]: narrower gaps are walls, never passages
    double minRoomAreaPx = 0.0;           ///< rooms.min_room_area_m2 [px^2]
    bool perNeck = false;                 ///< rooms split at door necks, each with its own alpha (auto mode)
    std::string alphaReason;              ///< human-readable explanation of the choice
    std::vector<double> neckClearancesPx; ///< auto mode: door-like neck clearances found [px]
    std::vector<AlphaRoom> rooms;
    std::vector<int32_t> faceRoom; ///< per mesh face: room id or -1
    /// Per cell (row-major): distance to the nearest cell of the building structure that is not free (walls,
    /// unknown, outside), clutter left out as for the rooms [px]; the areas stage reads an area's typical
    /// and widest width from it, so furniture does not make a room look narrow.
    std::vector<float> structureClearancePx;
};

/// Chooses R (from widths, an explicit value, or the map's clearance profile) and extracts the rooms.
/// Rooms are alpha shapes of the building structure: obstacle components up to p.clutterMaxAreaM2 (furniture,
/// bins, pillars) are left out, so the disk rolls over clutter and only walls and door jambs bound rooms.
/// faceRoom is given for the faces of `vor.mesh` (the full map) by where their Voronoi vertex lies.
RoomSet findRooms(const CleanGrid &clean, const VoronoiResult &vor, const VoronoiParams &vp, const RoomParams &p);

} // namespace ag
