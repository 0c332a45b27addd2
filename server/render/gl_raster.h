#pragma once
// The GL back end: turns a Picture into pixels with Mesa's off-screen renderer (OSMesa on
// llvmpipe: no display, no GPU, the same bytes on every run). Thread-safe: one process-wide
// context that one caller at a time uses (a mutex); a picture's batches are drawn in order
// into a 4x multisampled framebuffer (1x above kMaxMultisamplePixels, to bound memory),
// resolved and read back top row first.
#include "render/draw.h"
#include "render/image.h"

namespace hexplan::render {

constexpr int kMaxRasterSide = 8192;                // px, either side
constexpr long kMaxMultisamplePixels = 2048L * 2048L;  // larger pictures are not antialiased

// Throws std::invalid_argument for a size outside 1..kMaxRasterSide, std::runtime_error
// when OSMesa cannot make a context or GL reports an error.
Image rasterize(const Picture& picture);

}  // namespace hexplan::render
