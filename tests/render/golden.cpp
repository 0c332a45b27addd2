#include "golden.h"

#include "io/files.h"

#include <algorithm>
#include <cstdlib>
#include <cmath>

#ifndef HEXPLAN_SOURCE_ROOT
#define HEXPLAN_SOURCE_ROOT "."
#endif
#ifndef HEXPLAN_RENDER_FAILURES
#define HEXPLAN_RENDER_FAILURES "render-failures"
#endif

namespace hexplan::render::testing {

namespace fs = std::filesystem;

namespace {

int pixel_delta(const Image& a, const Image& b, std::size_t i) {
  int d = 0;
  for (std::size_t c = 0; c < 3; ++c) d = std::max(d, std::abs(static_cast<int>(a.rgba[i + c]) - static_cast<int>(b.rgba[i + c])));
  return d;
}

}  // namespace

Comparison compare_images(const Image& expected, const Image& actual, const Tolerance& tol) {
  Comparison c;
  c.same_size = expected.width == actual.width && expected.height == actual.height;
  c.allowed = static_cast<long>(std::floor(tol.share * expected.width * expected.height));
  if (!c.same_size) return c;
  for (std::size_t i = 0; i < expected.rgba.size(); i += 4) {
    const int d = pixel_delta(expected, actual, i);
    c.max_delta = std::max(c.max_delta, d);
    if (d > tol.channel) ++c.differing;
  }
  return c;
}

Image diff_image(const Image& expected, const Image& actual, const Tolerance& tol) {
  Image out = expected;
  for (std::size_t i = 0; i < out.rgba.size(); i += 4) {
    const bool bad = pixel_delta(expected, actual, i) > tol.channel;
    for (std::size_t c = 0; c < 3; ++c) out.rgba[i + c] = static_cast<std::uint8_t>(bad ? (c == 0 ? 255 : 0) : 200 + expected.rgba[i + c] / 5);
    out.rgba[i + 3] = 255;
  }
  return out;
}

fs::path golden_dir() {
  const char* root = std::getenv("HEXPLAN_ROOT");
  return fs::path(root && *root ? root : HEXPLAN_SOURCE_ROOT) / "tests" / "golden";
}

fs::path failure_dir() {
  const char* dir = std::getenv("HEXPLAN_RENDER_FAILURES");
  return dir && *dir ? fs::path(dir) : fs::path(HEXPLAN_RENDER_FAILURES);
}

bool update_goldens() {
  const char* v = std::getenv("HEXPLAN_UPDATE_GOLDEN");
  return v && std::string(v) == "1";
}

std::string check_golden(const std::string& name, const std::string& png, const Tolerance& tol) {
  const fs::path golden = golden_dir() / (name + ".png");
  if (update_goldens()) {
    io::write_file_atomic(golden, png);
    return "";
  }
  const Image actual = decode_png(png);
  fs::create_directories(failure_dir());
  const fs::path out_actual = failure_dir() / (name + ".actual.png");
  if (!fs::exists(golden)) {
    io::write_file_atomic(out_actual, png);
    return "baseline " + golden.string() + " is missing (wrote " + out_actual.string() +
           "); create it on purpose with HEXPLAN_UPDATE_GOLDEN=1";
  }
  const std::string expected_png = io::read_file(golden);
  const Image expected = decode_png(expected_png);
  const Comparison c = compare_images(expected, actual, tol);
  if (c.ok()) return "";
  const fs::path out_expected = failure_dir() / (name + ".expected.png"), out_diff = failure_dir() / (name + ".diff.png");
  io::write_file_atomic(out_expected, expected_png);
  io::write_file_atomic(out_actual, png);
  std::string msg = name + ": ";
  if (!c.same_size) {
    msg += "size " + std::to_string(actual.width) + "x" + std::to_string(actual.height) + " differs from the baseline's " +
           std::to_string(expected.width) + "x" + std::to_string(expected.height);
  } else {
    io::write_file_atomic(out_diff, encode_png(diff_image(expected, actual, tol)));
    msg += std::to_string(c.differing) + " pixels differ by more than " + std::to_string(tol.channel) + " (allowed " +
           std::to_string(c.allowed) + ", largest difference " + std::to_string(c.max_delta) + ")";
  }
  return msg + "\n  expected: " + out_expected.string() + "\n  actual:   " + out_actual.string() +
         (c.same_size ? "\n  diff:     " + out_diff.string() : std::string()) +
         "\n  (if the change is intended, regenerate with HEXPLAN_UPDATE_GOLDEN=1; see tests/golden/README.md)";
}

}  // namespace hexplan::render::testing
