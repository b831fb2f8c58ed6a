#pragma once
/// @file geojson.hpp
/// The Area Graph as GeoJSON (RFC 7946 structure) in the map's world frame.
///
/// Coordinates are the ROS world frame of the map in metres (x east, y north; MapMeta::toWorld), not
/// WGS84 degrees, and the collection says so: its "crs" member (GeoJSON 2008, which GDAL and QGIS honour)
/// names the local Cartesian frame kGeoJsonCrsWkt, so GIS clients open it as a planar layer in metres
/// instead of placing it near longitude/latitude 0. Features, in order:
///   one per area     geometry Polygon (MultiPolygon if the area has several outlines); outer rings
///                    counter-clockwise, holes clockwise, every ring closed (first point repeated);
///                    properties {feature: "area", id, kind: "room"|"corridor", area_m2, cells,
///                    neighbours: [area ids], passages: [passage ids], centroid: [x, y]}
///   one per passage  geometry LineString [a, b];
///                    properties {feature: "passage", id, kind: "passage", areas: [a, b],
///                    neighbours: [a, b], width_m, center: [x, y]}
/// A feature's top-level "id" is "area/<id>" or "passage/<id>" (area and passage ids overlap).
/// Coordinates are rounded to 1e-6 m.
#include "ag/area_graph.hpp"

#include <nlohmann/json.hpp>
#include <string>

namespace ag {

/// The WKT2 of the map frame declared in areagraph.geojson's "crs" member: an engineering CRS, Cartesian,
/// axes x and y in metres.
inline constexpr const char *kGeoJsonCrsWkt =
    "ENGCRS[\"areagraph map frame\",EDATUM[\"ROS map origin\"],CS[Cartesian,2],"
    "AXIS[\"x\",east,ORDER[1],LENGTHUNIT[\"metre\",1]],AXIS[\"y\",north,ORDER[2],LENGTHUNIT[\"metre\",1]]]";

/// The "crs" member of areagraph.geojson: {"type": "name", "properties": {"name": kGeoJsonCrsWkt}}.
nlohmann::json geoJsonCrs();

/// Builds the FeatureCollection of `g` (see file comment for the layout).
nlohmann::json areaGraphGeoJson(const AreaGraph &g);

/// areagraph.geojson as written to disk (2-space indentation, trailing newline).
std::string geoJsonText(const AreaGraph &g);

} // namespace ag
