// Planner parameters: parse; accepted ones write and read back as themselves.
#include "fuzz_common.h"
#include "io/json_codec.h"

#include <cstdlib>

using namespace hexplan;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Params p;
  try {
    p = io::params_from_json(io::parse_json(fuzz::text(data, size), "params"));
  } catch (const io::InputError&) {
    return 0;
  }
  const io::json once = io::params_to_json(p);
  if (io::params_to_json(io::params_from_json(once)) != once) std::abort();
  return 0;
}
