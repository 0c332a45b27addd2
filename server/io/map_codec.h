#pragma once
// hexplan.map/1: terrain maps (README "Formats"). Every field name is checked; the optional
// fields (name, description, bounds, start, goal, resolution, points, regions, holes,
// random) take the defaults the format documents.
#include "io/codec_util.h"
#include "terrain/map_spec.h"

namespace hexplan::io {

MapSpec map_from_json(const json& j, const std::string& field = "map");
json map_to_json(const MapSpec& map);

}  // namespace hexplan::io
