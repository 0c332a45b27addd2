// The body of POST /api/runs: the server's own checks (http::parse_run_spec) over a body
// parsed as the server parses it, with the built-in maps and an empty user maps folder.
#include "fuzz_common.h"
#include "http/validation.h"

#include <unistd.h>

#include <filesystem>

using namespace hexplan;

namespace {
http::Limits& limits() {
  static http::Limits l;
  return l;
}
http::MapStore& maps() {
  static http::MapStore store(std::filesystem::temp_directory_path() / ("hexplan-fuzz-maps-" + std::to_string(::getpid())),
                              limits());
  return store;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  httplib::Request req;
  req.body = fuzz::text(data, size);
  try {
    const http::RunSpec spec = http::parse_run_spec(http::parse_body(req, limits()), maps(), limits());
    (void)spec;
  } catch (const http::ApiError&) {
  } catch (const io::InputError&) {
  }
  return 0;
}
