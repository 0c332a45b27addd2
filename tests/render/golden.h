#pragma once
// Screenshot comparison for the render tests: a rendered PNG against a stored baseline in
// tests/golden/, with a tolerance that scales with the image size.
//
// A pixel differs when any of its R, G, B channels differs by more than
// Tolerance::channel; an image matches when at most Tolerance::share of its pixels differ
// (and the sizes agree). On a mismatch the test writes NAME.expected.png, NAME.actual.png
// and NAME.diff.png (differing pixels red on a faded copy of the baseline) to the failure
// folder ($HEXPLAN_RENDER_FAILURES, default <build>/render-failures) and names them.
//
// Regenerate the baselines on purpose with HEXPLAN_UPDATE_GOLDEN=1 (see tests/golden/README.md).
#include "render/image.h"

#include <filesystem>
#include <string>

namespace hexplan::render::testing {

struct Tolerance {
  int channel = 40;      // 0..255 per channel
  double share = 0.001;  // of all pixels
};

struct Comparison {
  bool same_size = false;
  long differing = 0;  // pixels over the channel threshold
  long allowed = 0;    // floor(share * width * height)
  int max_delta = 0;   // largest channel difference seen
  bool ok() const { return same_size && differing <= allowed; }
};

Comparison compare_images(const Image& expected, const Image& actual, const Tolerance& tol = {});
// Faded expected with the differing pixels in red (sizes must agree).
Image diff_image(const Image& expected, const Image& actual, const Tolerance& tol = {});

std::filesystem::path golden_dir();    // <source>/tests/golden
std::filesystem::path failure_dir();   // where failure artefacts go
bool update_goldens();                 // HEXPLAN_UPDATE_GOLDEN=1

// Compares `png` with tests/golden/NAME.png: returns an empty string on a match, else a
// message naming the written artefacts. In update mode it (re)writes the baseline and
// returns an empty string.
std::string check_golden(const std::string& name, const std::string& png, const Tolerance& tol = {});

}  // namespace hexplan::render::testing
