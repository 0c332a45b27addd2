#pragma once
// The Plan value (docs/model.md §11): the state sequence Ψ and its metrics, everything needed to
// replay, render and check it on its own.
#include "core/params.h"
#include "gait/transition.h"
#include "robot/robot.h"
#include "search/stop.h"
#include "terrain/map_spec.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace hexplan {

enum class Method { Tripod, Wave, FreeGait, Mcts, FastMctsRandom, FastMctsExpert, SlidingMcts };

struct MethodInfo {
  Method method;
  const char* name;   // command-line and API name
  const char* title;  // as the paper names it
  bool search;        // an MCTS variant (iterations, tree, events)
  const char* help;
};
const std::vector<MethodInfo>& method_registry();
const MethodInfo& method_info(Method m);
std::optional<Method> method_from_name(const std::string& name);

// PlanStatus (search/stop.h): running, goal, stuck, budget, cancelled.
const char* status_name(PlanStatus s);  // "running", "goal", "stuck", "budget", "cancelled"

struct PlanResult {
  PlanStatus status = PlanStatus::Running;  // stop_status(stop)
  StopReason stop = StopReason::None;       // why the run ended (search/stop.h)
  std::string reason;                       // a sentence: stop_message of the stop
  bool reached_goal = false;
  double advance = 0;          // m, progress along the start-goal direction
  int steps = 0;               // committed transitions
  double avg_step_length = 0;  // m, advance / steps
  double mean_margin = 0;      // m, mean SM over the states after each transition
  double planning_time_s = 0;
  double time_per_step_ms = 0;
  std::uint64_t nodes = 0;       // search-tree nodes created
  std::uint64_t rollouts = 0;
  std::uint64_t iterations = 0;  // MCTS iterations, or transitions for the gaits
};

// One state of Ψ in world coordinates (what a plan file holds).
struct StateRecord {
  Vec2 body = Vec2::Zero();
  double yaw = 0;
  std::array<Vec2, kLegs> feet{};  // a leg that is up reports its virtual foothold
  LegMask contact = 0;             // on the ground at the end
  LegMask fault = 0;               // up and faulty at the end
  std::optional<LegMask> support;  // support state of the transition; none for states[0]
  double step = 0;                 // m
  double margin = 0;               // m
};

struct Plan {
  Method method = Method::FreeGait;
  std::uint64_t seed = 0;
  Params params;
  RobotGeometry robot;
  MapSpec map;            // resolved: random points expanded
  LegMask broken = 0;     // legs broken at the start (step 0)
  FaultSchedule faults;   // every fault with its step (the start ones included)
  std::vector<StateRecord> states;
  PlanResult result;
};

// A node of the search tree as exported with a plan (`hexplan plan --tree`).
struct TreeNodeRecord {
  std::uint32_t id = 0, parent = 0xFFFFFFFFu, depth = 0, visits = 0;
  double value = 0, step = 0, advance = 0;
  double x = 0, y = 0;  // m, body position of the node's state
  LegMask support = 0;
  bool on_plan = false;  // part of the committed path
};

}  // namespace hexplan
