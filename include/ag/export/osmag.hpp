#pragma once
/// @file osmag.hpp
/// The Area Graph in the osmAG format: OpenStreetMap XML 0.6 (generator "areagraph") that JOSM opens.
///
/// Layout (all ids negative, i.e. new objects for JOSM; every element visible="true"; `upload="never"`
/// on the root so JOSM refuses to upload a robot map to openstreetmap.org):
///   node, the root   at the world-frame origin (0, 0) = (refLatDeg, refLonDeg); tags name=root,
///                    osmAG:type=root
///   node per vertex  of the area outlines; vertices that coincide (also across areas) are one node
///   way per area     closed way over the outer ring of the area's largest outline; tags osmAG:type=area,
///                    osmAG:areatype=room|corridor, indoor=room|corridor, name=area_<id>, level=0,
///                    areagraph:id=<id>, areagraph:area_m2
///   further rings    closed ways for holes and for the outer rings of further outlines; tags
///                    areagraph:role=hole|part, areagraph:area=area_<id> (no osmAG:type, so osmAG
///                    tools see one polygon per area)
///   way per passage  over its two end nodes; tags osmAG:type=passage, osmAG:from=area_<a>,
///                    osmAG:to=area_<b> (the "semantic" osmAG variant: areas referenced by name),
///                    name=passage_<id>, level=0, areagraph:id, areagraph:width_m.
///                    Both end nodes are inserted into a ring of each of the two areas, so the passage
///                    nodes are shared: into the nearest ring edge whose two new edges cross no edge of the
///                    area (among the 16 nearest; the nearest if all would cross).
/// Metres are converted to WGS84 with a local tangent plane at the reference point (east = world x,
/// north = world y), using the ellipsoid's radii of curvature there; lat/lon are written with 9 decimals.
#include "ag/area_graph.hpp"

#include <string>

namespace ag {

/// Geodetic reference of areagraph.osm.
struct OsmAgOptions {
    double refLatDeg = 0.0; ///< latitude of the world-frame origin [deg] [-85..85]
    double refLonDeg = 0.0; ///< longitude of the world-frame origin [deg] [-180..180]
};

struct LatLon {
    double latDeg = 0.0;
    double lonDeg = 0.0;
};

/// World frame [m] -> WGS84 (local tangent plane at the reference point).
LatLon worldToLatLon(Point2 worldM, const OsmAgOptions &o);

/// WGS84 -> world frame [m]; the exact inverse of worldToLatLon.
Point2 latLonToWorld(LatLon ll, const OsmAgOptions &o);

/// Checks the reference. @throws UsageError naming the value (`--osm-origin`) if out of range.
void validateOsmAgOptions(const OsmAgOptions &o);

/// Parses the value of `--osm-origin`: "LAT,LON" in decimal degrees, e.g. "31.17947,121.59086".
/// @throws UsageError naming `--osm-origin` if the text is malformed or out of range.
OsmAgOptions parseOsmOrigin(const std::string &text);

/// areagraph.osm as written to disk (see file comment for the layout).
std::string osmAgXml(const AreaGraph &g, const OsmAgOptions &o);

} // namespace ag
