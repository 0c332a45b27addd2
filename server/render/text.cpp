#include "render/text.h"

#include "io/files.h"

#include <stb_truetype.h>  // declarations only: the implementation is the system libstb

#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>

namespace hexplan::render {

namespace {

// Code points beyond Latin-1 that labels use (minus sign, dashes, arrows, Greek letters
// of the paper, comparison signs).
constexpr char32_t kExtras[] = {0x2212, 0x2013, 0x2014, 0x2026, 0x2192, 0x2264, 0x2265, 0x2248,
                                0x03A6, 0x03A8, 0x03C3, 0x03C9, 0x0394};

class Font {
public:
  Font() {
    path_ = (io::data_root() / "assets" / "fonts" / "DejaVuSans.ttf").string();
    try {
      bytes_ = io::read_file(path_);
    } catch (const std::exception&) {
      throw std::runtime_error("font " + path_ + " is missing: the renderer ships its font in assets/fonts/");
    }
    const auto* data = reinterpret_cast<const unsigned char*>(bytes_.data());
    if (!stbtt_InitFont(&info_, data, stbtt_GetFontOffsetForIndex(data, 0)))
      throw std::runtime_error("font " + path_ + " is not a TrueType font");
  }

  const GlyphAtlas& atlas(int px) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = atlases_.find(px);
    if (it == atlases_.end()) it = atlases_.emplace(px, build(px)).first;
    return *it->second;
  }

  float kerning(int px, char32_t a, char32_t b) const {
    const float scale = stbtt_ScaleForPixelHeight(&info_, static_cast<float>(px));
    return scale * static_cast<float>(stbtt_GetCodepointKernAdvance(&info_, static_cast<int>(a), static_cast<int>(b)));
  }

private:
  std::unique_ptr<GlyphAtlas> build(int px) {
    auto atlas = std::make_unique<GlyphAtlas>();
    atlas->pixel_size = px;
    const float scale = stbtt_ScaleForPixelHeight(&info_, static_cast<float>(px));
    int ascent = 0, descent = 0, gap = 0;
    stbtt_GetFontVMetrics(&info_, &ascent, &descent, &gap);
    atlas->ascent = scale * static_cast<float>(ascent);
    atlas->descent = -scale * static_cast<float>(descent);

    constexpr int kLatin = 256 - 32;
    constexpr int kExtra = static_cast<int>(sizeof kExtras / sizeof kExtras[0]);
    std::vector<stbtt_packedchar> latin(kLatin), extra(kExtra);
    std::vector<int> extra_cps(kExtras, kExtras + kExtra);
    stbtt_pack_range ranges[2] = {};
    ranges[0].font_size = static_cast<float>(px);
    ranges[0].first_unicode_codepoint_in_range = 32;
    ranges[0].num_chars = kLatin;
    ranges[0].chardata_for_range = latin.data();
    ranges[1].font_size = static_cast<float>(px);
    ranges[1].array_of_unicode_codepoints = extra_cps.data();
    ranges[1].num_chars = kExtra;
    ranges[1].chardata_for_range = extra.data();

    // Grow the atlas until every glyph fits (a square of side 2^k).
    auto tex = std::make_shared<AlphaTexture>();
    for (int side = 128;; side *= 2) {
      if (side > 8192) throw std::runtime_error("glyph atlas for " + std::to_string(px) + " px does not fit");
      tex->width = tex->height = side;
      tex->alpha.assign(static_cast<std::size_t>(side) * side, 0);
      stbtt_pack_context pc;
      if (!stbtt_PackBegin(&pc, tex->alpha.data(), side, side, 0, 1, nullptr)) continue;
      stbtt_PackSetOversampling(&pc, 1, 1);
      const auto* data = reinterpret_cast<const unsigned char*>(bytes_.data());
      const int ok = stbtt_PackFontRanges(&pc, data, 0, ranges, 2);
      stbtt_PackEnd(&pc);
      if (ok) break;
    }
    // Two opaque rows under the packed glyphs: the white texel shapes sample.
    const int side = tex->width;
    tex->height = side + 2;
    tex->alpha.resize(static_cast<std::size_t>(side) * static_cast<std::size_t>(side + 2), 255);
    tex->white_u = 0.5f / static_cast<float>(side);
    tex->white_v = (static_cast<float>(side) + 1.0f) / static_cast<float>(side + 2);
    const float inv_w = 1.0f / static_cast<float>(tex->width), inv_h = 1.0f / static_cast<float>(tex->height);
    auto convert = [&](const stbtt_packedchar& c) {
      Glyph g;
      g.x0 = c.xoff;
      g.y0 = c.yoff;
      g.x1 = c.xoff + static_cast<float>(c.x1 - c.x0);
      g.y1 = c.yoff + static_cast<float>(c.y1 - c.y0);
      g.u0 = static_cast<float>(c.x0) * inv_w;
      g.v0 = static_cast<float>(c.y0) * inv_h;
      g.u1 = static_cast<float>(c.x1) * inv_w;
      g.v1 = static_cast<float>(c.y1) * inv_h;
      g.advance = c.xadvance;
      return g;
    };
    for (int i = 0; i < kLatin; ++i) atlas->latin1.push_back(convert(latin[static_cast<std::size_t>(i)]));
    for (int i = 0; i < kExtra; ++i) atlas->extras.emplace_back(kExtras[i], convert(extra[static_cast<std::size_t>(i)]));
    atlas->cap_height = -atlas->glyph(U'H').y0;
    atlas->texture = std::move(tex);
    return atlas;
  }

  std::string path_, bytes_;
  stbtt_fontinfo info_{};
  std::mutex mutex_;
  std::map<int, std::unique_ptr<GlyphAtlas>> atlases_;
};

Font& font() {
  static Font f;  // thread-safe initialisation; a failure is retried on the next call
  return f;
}

}  // namespace

const Glyph& GlyphAtlas::glyph(char32_t cp) const {
  if (cp >= 32 && cp < 256) return latin1[cp - 32];
  for (const auto& e : extras)
    if (e.first == cp) return e.second;
  return latin1['?' - 32];
}

float GlyphAtlas::kerning(char32_t left, char32_t right) const { return font().kerning(pixel_size, left, right); }

const GlyphAtlas& glyph_atlas(int pixel_size) {
  const int px = pixel_size < kMinTextPx ? kMinTextPx : pixel_size > kMaxTextPx ? kMaxTextPx : pixel_size;
  return font().atlas(px);
}

std::u32string decode_utf8(const std::string& text) {
  std::u32string out;
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    int extra = c < 0x80 ? 0 : (c >> 5) == 0x6 ? 1 : (c >> 4) == 0xE ? 2 : (c >> 3) == 0x1E ? 3 : -1;
    if (extra < 0 || i + static_cast<std::size_t>(extra) >= text.size()) {
      out.push_back(0xFFFD);
      ++i;
      continue;
    }
    char32_t cp = extra == 0 ? c : extra == 1 ? (c & 0x1F) : extra == 2 ? (c & 0x0F) : (c & 0x07);
    bool ok = true;
    for (int k = 1; k <= extra; ++k) {
      const auto cc = static_cast<unsigned char>(text[i + static_cast<std::size_t>(k)]);
      if ((cc >> 6) != 0x2) {
        ok = false;
        break;
      }
      cp = (cp << 6) | (cc & 0x3F);
    }
    if (!ok) {
      out.push_back(0xFFFD);
      ++i;
      continue;
    }
    out.push_back(cp);
    i += static_cast<std::size_t>(extra) + 1;
  }
  return out;
}

double text_width(const std::string& utf8, int pixel_size) {
  const GlyphAtlas& a = glyph_atlas(pixel_size);
  const std::u32string cps = decode_utf8(utf8);
  double w = 0;
  for (std::size_t i = 0; i < cps.size(); ++i) {
    w += a.glyph(cps[i]).advance;
    if (i + 1 < cps.size()) w += a.kerning(cps[i], cps[i + 1]);
  }
  return w;
}

namespace {

std::string encode_utf8(const std::u32string& cps) {
  std::string out;
  for (char32_t c : cps) {
    if (c < 0x80) {
      out += static_cast<char>(c);
    } else if (c < 0x800) {
      out += static_cast<char>(0xC0 | (c >> 6));
      out += static_cast<char>(0x80 | (c & 0x3F));
    } else if (c < 0x10000) {
      out += static_cast<char>(0xE0 | (c >> 12));
      out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (c & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (c >> 18));
      out += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (c & 0x3F));
    }
  }
  return out;
}

}  // namespace

std::string ellipsize(const std::string& utf8, int pixel_size, double max_width) {
  if (text_width(utf8, pixel_size) <= max_width) return utf8;
  std::u32string cps = decode_utf8(utf8);
  const std::string dots = "\u2026";
  while (!cps.empty()) {
    cps.pop_back();
    while (!cps.empty() && cps.back() == U' ') cps.pop_back();
    const std::string t = encode_utf8(cps) + dots;
    if (text_width(t, pixel_size) <= max_width) return t;
  }
  return "";
}

std::vector<std::string> wrap_text(const std::string& utf8, int pixel_size, double max_width) {
  std::vector<std::string> lines;
  std::string line;
  std::size_t i = 0;
  while (i < utf8.size()) {
    const std::size_t sp = utf8.find(' ', i);
    const std::string word = utf8.substr(i, sp == std::string::npos ? std::string::npos : sp - i);
    i = sp == std::string::npos ? utf8.size() : sp + 1;
    const std::string candidate = line.empty() ? word : line + " " + word;
    if (line.empty() || text_width(candidate, pixel_size) <= max_width) {
      line = candidate;
    } else {
      lines.push_back(line);
      line = word;
    }
    // A single word wider than the line is cut.
    if (text_width(line, pixel_size) > max_width) line = ellipsize(line, pixel_size, max_width);
  }
  if (!line.empty() || lines.empty()) lines.push_back(line);
  return lines;
}

}  // namespace hexplan::render
