#pragma once
// What every codec shares: InputError (a message that names the field), the input limits,
// parse_json, and the checked field readers (types, finiteness, ranges) the codecs build on.
#include <Eigen/Core>  // before anything that may include <resolv.h> (httplib)

#include "gait/support_state.h"
#include "geometry/polygon.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <initializer_list>
#include <stdexcept>
#include <string>

namespace hexplan::io {

using nlohmann::json;

class InputError : public std::runtime_error {
public:
  InputError(std::string field, const std::string& message)
      : std::runtime_error(field.empty() ? message : field + ": " + message),
        field_(std::move(field)),
        message_(field_.empty() ? message : field_ + ": " + message) {}
  const std::string& field() const { return field_; }
  // what(), whole: what() stops at a NUL the input may hold (e.g. in a quoted name).
  const std::string& message() const { return message_; }

private:
  std::string field_;
  std::string message_;
};

// Limits on what clients and files may ask for (documented in docs/api.md and the README).
constexpr double kCoordinateLimit = 1000.0;  // m, |x|, |y| of anything in a map
constexpr std::size_t kMaxShapes = 1000;     // regions and holes, each
constexpr std::size_t kMaxPolygonVertices = 1000;
constexpr int kMaxRandomCount = 100000;
constexpr int kMaxJsonDepth = 32;

// Why read_json refused a text.
struct JsonReadError {
  enum class Kind { Syntax, TooDeep, DuplicateKey, NumberOverflow };
  Kind kind = Kind::Syntax;
  // Where the reader was: the member or element being read ("params.n_samp", "[3].a");
  // "" at the top level. For DuplicateKey, the repeated member.
  std::string where;
  std::string detail;  // the parser's own message (Syntax, NumberOverflow)
};
// The work a read did, for tests: one event per value, key and container end.
struct JsonReadStats {
  std::size_t events = 0;
};
// Parses JSON text in one pass, in time linear in its length (a SAX handler builds the
// value; nlohmann's callback parser rescans a container on every object end, which is
// quadratic in the length of an array of objects). Refuses more than `max_depth` open
// containers (before building them), a key given twice in one object, and numbers that
// overflow a double. True with `out` set, or false with `err` set.
bool read_json(const std::string& text, int max_depth, json& out, JsonReadError& err, JsonReadStats* stats = nullptr);

// read_json for files and CLI input: InputError naming `what` on malformed, too deep or
// ambiguous (duplicate key) text.
json parse_json(const std::string& text, const std::string& what = "body", int max_depth = kMaxJsonDepth);

// The readers below throw InputError naming `field` (a path such as "map.points[3][0]").
namespace field {

std::string at(const std::string& field, const std::string& key);  // "field.key" ("key" at the top)
std::string at(const std::string& field, std::size_t i);           // "field[i]"

// The member `key` of `obj`; "field.key: is required" when it is missing.
const json& require(const json& obj, const std::string& field, const char* key);
void expect_object(const json& j, const std::string& field);
// Every member name of `obj` must be one of `known` (a typo must not silently become a default).
void known_fields(const json& obj, const std::string& field, std::initializer_list<const char*> known);

double number(const json& j, const std::string& field, double lo = -kCoordinateLimit, double hi = kCoordinateLimit);
// An optional member documented with a default (a map's resolution, a start's yaw): `fallback`
// when it is absent, checked like `number` when present.
double optional_number(const json& obj, const std::string& field, const char* key, double fallback, double lo, double hi);
std::int64_t integer(const json& j, const std::string& field, std::int64_t lo, std::int64_t hi);
std::string string(const json& j, const std::string& field, std::size_t max_len = 200);
bool boolean(const json& j, const std::string& field);

Vec2 point(const json& j, const std::string& field);  // [x, y]
json point_json(const Vec2& p);
// Six booleans L1..L6 as a leg mask.
LegMask leg_flags(const json& j, const std::string& field);
json leg_flags_json(LegMask m);

}  // namespace field

}  // namespace hexplan::io
