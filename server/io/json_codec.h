#pragma once
// JSON adapters for the planner's values: maps (hexplan.map/1), robots, parameters and
// plans (hexplan.plan/1). Every reader checks types, finiteness and ranges, and reports
// the first problem as an InputError whose message names the field (e.g.
// "map.points[3][0]: must be a finite number").
#include <Eigen/Core>  // before anything that may include <resolv.h> (httplib)

#include "plan/plan.h"

#include <nlohmann/json.hpp>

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

// Parses JSON text with a nesting-depth limit; InputError on malformed text.
json parse_json(const std::string& text, const std::string& what = "body", int max_depth = kMaxJsonDepth);

MapSpec map_from_json(const json& j, const std::string& field = "map");
json map_to_json(const MapSpec& map);

RobotGeometry robot_from_json(const json& j, const std::string& field = "robot");
json robot_to_json(const RobotGeometry& robot);

// Overrides `base` with the object's name -> number pairs (every name must be known). A
// "preset" key ("paper" or "extended") replaces `base` by that preset first, whatever its
// position in the object; the numbers then override the preset.
Params params_from_json(const json& j, Params base = {}, const std::string& field = "params");
// The preset named on the command line (--preset), InputError naming the known ones.
Params preset_from_text(const std::string& name, const std::string& field = "--preset");
json params_to_json(const Params& params);
json param_registry_json();
json method_registry_json();

// Broken legs: a JSON array of leg numbers 1-6 without duplicates, or "2,5".
LegMask broken_from_json(const json& j, const std::string& field = "broken_legs");
LegMask broken_from_text(const std::string& text, const std::string& field = "--broken");
json broken_to_json(LegMask broken);

// Faults with their step (docs/model.md §7.3): a JSON array of {"leg": 1-6, "step": k >= 0},
// or command-line items "3" (at the start) and "3@12" (at step 12). A leg listed twice is
// an error. Merged into `base` (whose legs must not be listed again).
FaultSchedule faults_from_json(const json& j, const std::string& field = "faults", FaultSchedule base = {});
FaultSchedule faults_from_text(const std::vector<std::string>& items, const std::string& field = "--fault",
                               FaultSchedule base = {});
json faults_to_json(const FaultSchedule& faults);

json state_to_json(const StateRecord& s);
json result_to_json(const PlanResult& r);
json plan_to_json(const Plan& plan);
Plan plan_from_json(const json& j);
json tree_to_json(const std::vector<TreeNodeRecord>& tree);
std::vector<TreeNodeRecord> tree_from_json(const json& j, const std::string& field = "tree");

}  // namespace hexplan::io
