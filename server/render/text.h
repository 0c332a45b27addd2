#pragma once
// Text through stb_truetype with the font shipped in assets/fonts/ (DejaVu Sans), so the
// pictures do not depend on the fonts of the machine. Glyphs are rasterised once per pixel
// size into an atlas (1:1 texels, no oversampling, so text is crisp and byte-stable);
// atlases are cached for the life of the process and shared between threads.
#include "render/draw.h"

#include <string>
#include <vector>

namespace hexplan::render {

// One glyph's quad relative to the pen on the baseline (pixels, y down) and its atlas cell.
struct Glyph {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // px; y0 < 0 rises above the baseline
  float u0 = 0, v0 = 0, u1 = 0, v1 = 0;  // atlas texture coordinates
  float advance = 0;                     // px, pen advance
};

class GlyphAtlas {
public:
  int pixel_size = 0;   // the font's em height in pixels (ascent - descent)
  float ascent = 0;     // px above the baseline
  float descent = 0;    // px below the baseline (positive)
  float cap_height = 0; // px, height of "H"
  std::shared_ptr<const AlphaTexture> texture;

  // The glyph of a code point; code points outside the atlas's set draw as '?'.
  const Glyph& glyph(char32_t cp) const;
  // Kerning adjustment between two code points, px.
  float kerning(char32_t left, char32_t right) const;

  // Internal: the atlas's character set is Latin-1 (32..255) and these extras.
  std::vector<Glyph> latin1;  // index cp - 32
  std::vector<std::pair<char32_t, Glyph>> extras;
};

constexpr int kMinTextPx = 6;
constexpr int kMaxTextPx = 160;

// The atlas for a pixel size (clamped to [kMinTextPx, kMaxTextPx]). Thread-safe; the first
// call loads assets/fonts/DejaVuSans.ttf from io::data_root() and throws
// std::runtime_error naming the path when it is missing or not a font.
const GlyphAtlas& glyph_atlas(int pixel_size);

// UTF-8 to code points; malformed bytes decode as U+FFFD (drawn as '?').
std::u32string decode_utf8(const std::string& text);

// Advance width of a line of text, px (kerning included).
double text_width(const std::string& utf8, int pixel_size);

// Lines of at most max_width px, broken at spaces (a word longer than a line is cut).
std::vector<std::string> wrap_text(const std::string& utf8, int pixel_size, double max_width);
// The text, or as much of it as fits in max_width px followed by an ellipsis.
std::string ellipsize(const std::string& utf8, int pixel_size, double max_width);

}  // namespace hexplan::render
