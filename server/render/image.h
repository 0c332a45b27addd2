#pragma once
// An RGBA8 image (rows top first) and its PNG encoding through libpng.
#include "render/draw.h"

#include <cstdint>
#include <string>
#include <vector>

namespace hexplan::render {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4 bytes, row 0 = top

  Rgba at(int x, int y) const {
    const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 4;
    return Rgba{rgba[i], rgba[i + 1], rgba[i + 2], rgba[i + 3]};
  }
};

// PNG bytes (8-bit RGB: the pictures are opaque). Deterministic: the same image gives the
// same bytes (no time or text chunks). Throws std::runtime_error if libpng fails.
std::string encode_png(const Image& image);
// Decodes any PNG libpng reads into RGBA8; std::runtime_error on malformed data.
Image decode_png(const std::string& bytes);

}  // namespace hexplan::render
