// hexplan.map/1: parse, and for an accepted map, write and parse again: the same map.
#include "fuzz_common.h"
#include "io/json_codec.h"

#include <cstdlib>

using namespace hexplan;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  MapSpec m;
  try {
    m = io::map_from_json(io::parse_json(fuzz::text(data, size), "map"), "map");
  } catch (const io::InputError&) {
    return 0;
  }
  const io::json once = io::map_to_json(m);
  const io::json twice = io::map_to_json(io::map_from_json(io::parse_json(once.dump(), "map"), "map"));
  if (once != twice) std::abort();  // a written map must read back as itself
  return 0;
}
