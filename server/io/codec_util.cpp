#include "io/codec_util.h"

#include "robot/robot.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace hexplan::io {

json parse_json(const std::string& text, const std::string& what, int max_depth) {
  try {
    return json::parse(text, [max_depth, &what](int depth, json::parse_event_t, json&) {
      if (depth > max_depth) throw InputError(what, "is nested deeper than " + std::to_string(max_depth) + " levels");
      return true;
    });
  } catch (const InputError&) {
    throw;
  } catch (const json::exception& e) {
    std::string msg = e.what();
    const auto p = msg.find("] ");
    throw InputError(what, "is not valid JSON (" + (p == std::string::npos ? msg : msg.substr(p + 2)) + ")");
  }
}

namespace field {

std::string at(const std::string& field, const std::string& key) { return field.empty() ? key : field + "." + key; }
std::string at(const std::string& field, std::size_t i) { return field + "[" + std::to_string(i) + "]"; }

const json& require(const json& obj, const std::string& field, const char* key) {
  auto it = obj.find(key);
  if (it == obj.end()) throw InputError(at(field, key), "is required");
  return *it;
}

void expect_object(const json& j, const std::string& field) {
  if (!j.is_object()) throw InputError(field, "must be an object");
}

void known_fields(const json& obj, const std::string& field, std::initializer_list<const char*> known) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    bool ok = false;
    std::string list;
    for (const char* k : known) {
      ok = ok || it.key() == k;
      list += (list.empty() ? "" : ", ") + std::string(k);
    }
    if (!ok) throw InputError(at(field, it.key()), "is not a known field (known: " + list + ")");
  }
}

double number(const json& j, const std::string& field, double lo, double hi) {
  if (!j.is_number()) throw InputError(field, "must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw InputError(field, "must be a finite number");
  if (v < lo || v > hi) {
    std::ostringstream msg;
    msg << "must be in [" << lo << ", " << hi << "], got " << v;
    throw InputError(field, msg.str());
  }
  return v;
}

double optional_number(const json& obj, const std::string& field, const char* key, double fallback, double lo, double hi) {
  auto it = obj.find(key);
  return it == obj.end() ? fallback : number(*it, at(field, key), lo, hi);
}

std::int64_t integer(const json& j, const std::string& field, std::int64_t lo, std::int64_t hi) {
  if (!j.is_number_integer() && !(j.is_number_float() && std::isfinite(j.get<double>()) &&
                                   j.get<double>() == std::floor(j.get<double>())))
    throw InputError(field, "must be a whole number");
  if (j.is_number_float() && std::abs(j.get<double>()) > 9e15) throw InputError(field, "is out of range");
  const std::int64_t v = j.is_number_unsigned()
                             ? static_cast<std::int64_t>(std::min<std::uint64_t>(j.get<std::uint64_t>(), INT64_MAX))
                             : (j.is_number_integer() ? j.get<std::int64_t>() : static_cast<std::int64_t>(j.get<double>()));
  if (v < lo || v > hi)
    throw InputError(field, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(v));
  return v;
}

std::string string(const json& j, const std::string& field, std::size_t max_len) {
  if (!j.is_string()) throw InputError(field, "must be a string");
  const std::string s = j.get<std::string>();
  if (s.size() > max_len) throw InputError(field, "is longer than " + std::to_string(max_len) + " characters");
  return s;
}

bool boolean(const json& j, const std::string& field) {
  // a checked type: json's get<bool>() would throw its own type_error for "yes" or 1
  if (!j.is_boolean()) throw InputError(field, "must be true or false");
  return j.get<bool>();
}

Vec2 point(const json& j, const std::string& field) {
  if (!j.is_array() || j.size() != 2) throw InputError(field, "must be a point [x, y]");
  return {number(j[0], field + "[0]"), number(j[1], field + "[1]")};
}

json point_json(const Vec2& p) { return json::array({p.x(), p.y()}); }

LegMask leg_flags(const json& j, const std::string& field) {
  if (!j.is_array() || j.size() != kLegs) throw InputError(field, "must be an array of six booleans (L1..L6)");
  LegMask m = 0;
  for (int i = 0; i < kLegs; ++i) {
    const json& b = j[static_cast<std::size_t>(i)];
    if (!b.is_boolean()) throw InputError(at(field, static_cast<std::size_t>(i)), "must be true or false");
    if (b.get<bool>()) m |= leg_bit(i);
  }
  return m;
}

json leg_flags_json(LegMask m) {
  json a = json::array();
  for (int i = 0; i < kLegs; ++i) a.push_back(has_leg(m, i));
  return a;
}

}  // namespace field

}  // namespace hexplan::io
