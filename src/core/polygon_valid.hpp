#pragma once
// Step 5's last geometry step (issue 16): an area's outlines as a valid OGC simple feature (private to src/core).
#include "ag/types.hpp"

#include <vector>

namespace ag {

/// The polygons of one area (traced outlines, pixel frame) as a valid OGC MultiPolygon: every ring simple, a hole
/// inside its shell touching it at one point at most, the interior of each polygon connected, the polygons'
/// interiors disjoint. An outline pinched at a point becomes two polygons; a ring that touches itself becomes a
/// shell with a hole touching it. Already valid input is returned unchanged. Outer rings keep the orientation of
/// the input's outer rings, holes the opposite one. Vertices a repair adds lie on a 1/16 px grid.
/// @param[in] polys an area's outlines (rings of 3 or more points, not closed)
/// @return the same point set, valid; empty when the input has no area
std::vector<Polygon> validPolygons(std::vector<Polygon> polys);

} // namespace ag
