// The renderer's options that need no drawing (view names, picture sizes): linked into the
// hexplan binary itself, which loads the drawing code only when it draws (renderer.h).
#include "render/render.h"

#include "io/json_codec.h"

#include <cstdlib>

namespace hexplan::render {

namespace {

struct ViewName {
  View view;
  const char* name;
};
constexpr ViewName kViews[] = {{View::Top, "top"}, {View::ThreeD, "3d"}, {View::Gait, "gait"}, {View::Tree, "tree"}, {View::Sheet, "sheet"}};

}  // namespace

const char* view_name(View view) {
  for (const auto& v : kViews)
    if (v.view == view) return v.name;
  return "?";
}

std::optional<View> view_from_name(const std::string& name) {
  for (const auto& v : kViews)
    if (name == v.name) return v.view;
  return std::nullopt;
}

View parse_view(const std::string& name) {
  if (auto v = view_from_name(name)) return *v;
  throw io::InputError("view", "unknown view \"" + name + "\" (one of top, 3d, gait, tree, sheet)");
}

void check_size(int width, int height) {
  if (width < kMinImageSide || width > kMaxImageSide || height < kMinImageSide || height > kMaxImageSide)
    throw io::InputError("size", "width and height must be " + std::to_string(kMinImageSide) + ".." + std::to_string(kMaxImageSide) +
                                     " px; got " + std::to_string(width) + "x" + std::to_string(height));
}

std::pair<int, int> parse_size(const std::string& text, const std::string& field) {
  const auto x = text.find_first_of("xX");
  auto whole = [&](const std::string& part) -> long {
    if (part.empty() || part.size() > 6 || part.find_first_not_of("0123456789") != std::string::npos)
      throw io::InputError(field, "must be WIDTHxHEIGHT in pixels, e.g. 1280x800; got \"" + text + "\"");
    return std::strtol(part.c_str(), nullptr, 10);
  };
  if (x == std::string::npos) throw io::InputError(field, "must be WIDTHxHEIGHT in pixels, e.g. 1280x800; got \"" + text + "\"");
  const long w = whole(text.substr(0, x)), h = whole(text.substr(x + 1));
  if (w < kMinImageSide || w > kMaxImageSide || h < kMinImageSide || h > kMaxImageSide)
    throw io::InputError(field, "width and height must be " + std::to_string(kMinImageSide) + ".." + std::to_string(kMaxImageSide) +
                                    " px; got " + text);
  return {static_cast<int>(w), static_cast<int>(h)};
}

std::pair<int, int> default_size(View view) {
  switch (view) {
    case View::Gait: return {1280, 420};
    case View::Top: return {1280, 660};
    case View::ThreeD:
    case View::Tree:
    case View::Sheet: break;
  }
  return {1280, 800};
}

}  // namespace hexplan::render
