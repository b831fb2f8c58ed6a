#pragma once
/// @file rooms.hpp
/// Step 4: rooms as alpha shapes with alpha = R^2, and the choice of R.
#include "ag/params.hpp"
#include "ag/voronoi.hpp"

#include <string>
#include <vector>

namespace ag {

struct AlphaRoom {
    int32_t id = -1;
    std::vector<Ring> outlines;     ///< boundary rings of the room's alpha-shape region [px]
    double areaPx = 0.0;            ///< [px^2]
    double maxClearancePx = 0.0;    ///< largest empty disk radius inside [px]
    bool operator==(const AlphaRoom &) const = default;
};

struct RoomSet {
    double radiusPx = 0.0;            ///< R [px]
    double alphaPx2 = 0.0;            ///< alpha = R^2 [px^2]
    std::string alphaSource;          ///< "auto", "widths", "explicit"
    std::string alphaReason;          ///< human-readable explanation of the choice
    std::vector<double> neckClearancesPx;  ///< auto mode: door-like neck clearances found [px]
    std::vector<AlphaRoom> rooms;
    std::vector<int32_t> faceRoom;    ///< per mesh face: room id or -1
};

/// Chooses R (from widths, an explicit value, or the map's clearance profile) and extracts the rooms.
RoomSet findRooms(const VoronoiResult &vor, const MapMeta &meta, const RoomParams &p);

} // namespace ag
