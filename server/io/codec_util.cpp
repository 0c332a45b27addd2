#include "io/codec_util.h"

#include "robot/robot.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

namespace hexplan::io {

namespace {

// Builds the value as nlohmann's plain DOM parser does (a stack of open containers), and
// keeps, per open container, what is needed to name the place of an error: the current
// key of an object, the current index of an array. Every event is O(1) amortized (a key
// costs one lookup in its object).
class DomReader {
public:
  DomReader(json& root, int max_depth, JsonReadError& err, JsonReadStats* stats)
      : root_(root), max_depth_(static_cast<std::size_t>(max_depth < 0 ? 0 : max_depth)), err_(err), stats_(stats) {}

  bool null() { return put(json(nullptr)); }
  bool boolean(bool v) { return put(json(v)); }
  bool number_integer(json::number_integer_t v) { return put(json(v)); }
  bool number_unsigned(json::number_unsigned_t v) { return put(json(v)); }
  bool number_float(json::number_float_t v, const json::string_t&) { return put(json(v)); }
  bool string(json::string_t& v) { return put(json(std::move(v))); }
  bool binary(json::binary_t& v) { return put(json::binary(std::move(v))); }

  bool start_object(std::size_t) { return open(json::value_t::object, false); }
  bool start_array(std::size_t) { return open(json::value_t::array, true); }

  bool key(json::string_t& k) {
    count();
    Frame& f = frames_.back();
    json& obj = *stack_.back();
    f.key = k;
    if (obj.contains(k)) return fail(JsonReadError::Kind::DuplicateKey, {});
    member_ = &obj[std::move(k)];
    return true;
  }

  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool parse_error(std::size_t, const std::string&, const json::out_of_range& e) {
    return fail(JsonReadError::Kind::NumberOverflow, e.what());
  }
  template <class Exception>
  bool parse_error(std::size_t, const std::string&, const Exception& e) {
    return fail(JsonReadError::Kind::Syntax, e.what());
  }

private:
  struct Frame {
    bool array;
    std::string key;
    std::size_t index = 0;
  };

  void count() {
    if (stats_) ++stats_->events;
  }

  // Where the reader is, as parse errors name it.
  std::string where() const {
    std::string out;
    for (const Frame& f : frames_) {
      if (f.array) out += "[" + std::to_string(f.index) + "]";
      else if (!f.key.empty()) out = field::at(out, f.key);
    }
    return out;
  }

  bool fail(JsonReadError::Kind kind, const std::string& message) {
    err_.kind = kind;
    err_.where = where();
    const auto p = message.find("] ");
    err_.detail = p == std::string::npos ? message : message.substr(p + 2);
    return false;
  }

  // Places a value where the parser is: the root, the next element of an array, or the
  // member whose key was just read. Returns where it went.
  json* place(json&& v) {
    if (stack_.empty()) {
      root_ = std::move(v);
      return &root_;
    }
    json& top = *stack_.back();
    if (top.is_array()) {
      top.get_ref<json::array_t&>().push_back(std::move(v));
      return &top.get_ref<json::array_t&>().back();
    }
    *member_ = std::move(v);
    return member_;
  }

  void advance() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
  }

  bool put(json&& v) {
    count();
    place(std::move(v));
    advance();
    return true;
  }

  bool open(json::value_t type, bool array) {
    count();
    if (stack_.size() + 1 > max_depth_) return fail(JsonReadError::Kind::TooDeep, {});
    stack_.push_back(place(json(type)));
    frames_.push_back({array, {}, 0});
    return true;
  }

  bool close() {
    count();
    stack_.pop_back();
    frames_.pop_back();
    advance();
    return true;
  }

  json& root_;
  std::size_t max_depth_;
  JsonReadError& err_;
  JsonReadStats* stats_;
  std::vector<json*> stack_;   // open containers, outermost first
  std::vector<Frame> frames_;  // one per open container
  json* member_ = nullptr;     // the member of the innermost object whose key was read last
};

}  // namespace

bool read_json(const std::string& text, int max_depth, json& out, JsonReadError& err, JsonReadStats* stats) {
  json root;
  DomReader reader(root, max_depth, err, stats);
  const bool ok = json::sax_parse(text, &reader, json::input_format_t::json, true, false);
  if (ok) out = std::move(root);
  return ok;
}

json parse_json(const std::string& text, const std::string& what, int max_depth) {
  json out;
  JsonReadError err;
  if (read_json(text, max_depth, out, err)) return out;
  switch (err.kind) {
    case JsonReadError::Kind::TooDeep:
      throw InputError(what, "is nested deeper than " + std::to_string(max_depth) + " levels");
    case JsonReadError::Kind::DuplicateKey:
      throw InputError(what, "\"" + err.where + "\" is given more than once (each key may appear once in an object)");
    case JsonReadError::Kind::Syntax:
    case JsonReadError::Kind::NumberOverflow:
      break;
  }
  throw InputError(what, "is not valid JSON (" + err.detail + ")");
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
