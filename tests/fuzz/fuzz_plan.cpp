// hexplan.plan/1: parse; an accepted plan writes out without throwing.
#include "fuzz_common.h"
#include "io/json_codec.h"

using namespace hexplan;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Plan p;
  try {
    p = io::plan_from_json(io::parse_json(fuzz::text(data, size), "plan"));
  } catch (const io::InputError&) {
    return 0;
  }
  (void)io::plan_to_json(p).dump();
  return 0;
}
