// JSON codecs: errors that name the field, depth limits, round trips.
#include "io/files.h"
#include "io/json_codec.h"
#include "plan/planner.h"

#include <gtest/gtest.h>

using namespace hexplan;
using io::json;

namespace {
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "no error";
}
json minimal_map() { return json::parse(R"({"format": "hexplan.map/1", "name": "m", "points": [[1, 0], [2, 0.5]]})"); }
}  // namespace

TEST(MapCodec, ErrorsNameTheField) {
  json m = minimal_map();
  m["points"][1][0] = "x";
  EXPECT_EQ(error_of([&] { io::map_from_json(m); }), "map.points[1][0]: must be a number");
  m = minimal_map();
  m["points"][0] = {50000, 0};
  EXPECT_EQ(error_of([&] { io::map_from_json(m); }), "map.points[0][0]: must be in [-1000, 1000], got 50000");
  m = minimal_map();
  m["regions"] = json::array({{{"shape", "triangle"}}});
  EXPECT_EQ(error_of([&] { io::map_from_json(m); }),
            "map.regions[0].shape: must be \"rect\", \"polygon\" or \"circle\", got \"triangle\"");
  m = minimal_map();
  m["goal"] = {{"x", 0}, {"y", 0}};
  EXPECT_EQ(error_of([&] { io::map_from_json(m); }), "map.goal: must be at least 0.01 m from the start");
  m = minimal_map();
  m["resolution"] = 0.001;
  EXPECT_EQ(error_of([&] { io::map_from_json(m); }), "map.resolution: must be in [0.01, 1], got 0.001");
  m = minimal_map();
  m["regions"] = json::array({{{"shape", "rect"}, {"min", {-900, -900}}, {"max", {900, 900}}}});
  EXPECT_NE(error_of([&] { io::map_from_json(m); }).find("map.regions: resolve to more than 200000 footholds"),
            std::string::npos);
  m = minimal_map();
  m["format"] = "hexplan.map/2";
  EXPECT_EQ(error_of([&] { io::map_from_json(m); }), "map.format: must be \"hexplan.map/1\"");
}

TEST(JsonParse, RejectsDeepNestingAndBadText) {
  std::string deep(100, '[');
  deep += std::string(100, ']');
  EXPECT_EQ(error_of([&] { io::parse_json(deep, "body"); }), "body: is nested deeper than 32 levels");
  EXPECT_NE(error_of([&] { io::parse_json("{\"a\": 1e400}", "body"); }).find("body: is not valid JSON"), std::string::npos);
  EXPECT_NE(error_of([&] { io::parse_json("{", "body"); }).find("body: is not valid JSON"), std::string::npos);
}

// Issue 21 item 1: nlohmann's callback parser rescanned the parent container at every
// object end, so an array of n empty objects took O(n^2) (10^6 of them: minutes). The
// reader is one pass: its work, counted in events, is one per value, key and container
// end, whatever the shape, and the 3 MB text of 10^6 `{}` is read whole.
TEST(JsonParse, AMillionEmptyObjectsAreReadInOnePass) {
  const std::size_t n = 1000000;
  std::string text = "[";
  for (std::size_t i = 0; i < n; ++i) text += i ? ",{}" : "{}";
  text += "]";
  json out;
  io::JsonReadError err;
  io::JsonReadStats stats;
  ASSERT_TRUE(io::read_json(text, 32, out, err, &stats)) << err.detail;
  ASSERT_TRUE(out.is_array());
  EXPECT_EQ(out.size(), n);
  EXPECT_TRUE(out[n - 1].is_object() && out[n - 1].empty());
  // start and end of each object, and of the array
  EXPECT_EQ(stats.events, 2 * n + 2);
  // Rejected by a codec the same way: the plan reader needs an object.
  EXPECT_EQ(error_of([&] { io::plan_from_json(io::parse_json(text, "plan.json", 64)); }), "plan: must be an object");
  // Objects with members: one event per key and per value on top.
  std::string members = "[";
  for (std::size_t i = 0; i < 1000; ++i) members += std::string(i ? "," : "") + "{\"a\":" + std::to_string(i) + ",\"b\":[]}";
  members += "]";
  stats = {};
  ASSERT_TRUE(io::read_json(members, 32, out, err, &stats));
  EXPECT_EQ(stats.events, 1000 * (2 + 2 + 1 + 2) + 2);
  EXPECT_EQ(out[999]["a"], 999);
  EXPECT_EQ(out, json::parse(members)) << "the same value as nlohmann's own parser";
}

TEST(JsonParse, DepthIsCountedInOpenContainers) {
  const auto nested = [](int levels) { return std::string(static_cast<std::size_t>(levels), '[') + std::string(static_cast<std::size_t>(levels), ']'); };
  EXPECT_NO_THROW(io::parse_json(nested(32), "body"));
  EXPECT_EQ(error_of([&] { io::parse_json(nested(33), "body"); }), "body: is nested deeper than 32 levels");
  json out;
  io::JsonReadError err;
  io::JsonReadStats stats;
  // Refused as the 33rd container opens: nothing after it is read.
  EXPECT_FALSE(io::read_json(std::string(200000, '['), 32, out, err, &stats));
  EXPECT_EQ(err.kind, io::JsonReadError::Kind::TooDeep);
  EXPECT_EQ(stats.events, 33u);
}

TEST(JsonParse, ADuplicateKeyIsRefusedNamingIt) {
  EXPECT_EQ(error_of([&] { io::parse_json(R"({"params": {"n_samp": 1, "n_samp": 2}})", "body"); }),
            "body: \"params.n_samp\" is given more than once (each key may appear once in an object)");
  json out;
  io::JsonReadError err;
  EXPECT_FALSE(io::read_json(R"([{"a": 1}, {"b": [1, {"c": 1, "c": 1}]}])", 32, out, err));
  EXPECT_EQ(err.kind, io::JsonReadError::Kind::DuplicateKey);
  EXPECT_EQ(err.where, "[1].b[1].c");
  // The same key in different objects is fine.
  EXPECT_TRUE(io::read_json(R"({"a": {"a": 1}, "b": {"a": 2}})", 32, out, err));
  EXPECT_EQ(out["b"]["a"], 2);
}

TEST(ParamsCodec, UnknownOutOfRangeAndNonNumbers) {
  EXPECT_EQ(error_of([] { io::params_from_json(json{{"nsamp", 3}}); }),
            "params.nsamp: is not a known parameter (see GET /api/params)");
  EXPECT_EQ(error_of([] { io::params_from_json(json{{"n_samp", 0}}); }),
            "params.n_samp: parameter n_samp = 0 is out of range [1, 100000]");
  EXPECT_EQ(error_of([] { io::params_from_json(json{{"n_samp", 2.5}}); }),
            "params.n_samp: parameter n_samp must be a whole number, got 2.5");
  EXPECT_EQ(error_of([] { io::params_from_json(json{{"bm_min", "0.1"}}); }), "params.bm_min: must be a number");
  EXPECT_DOUBLE_EQ(io::params_from_json(json{{"bm_min", 0.1}}).bm_min, 0.1);
}

TEST(BrokenLegs, ParsedFromJsonAndText) {
  EXPECT_EQ(io::broken_from_json(json::array({2, 5})), leg_bit(1) | leg_bit(4));
  EXPECT_EQ(io::broken_from_text("2,5"), leg_bit(1) | leg_bit(4));
  EXPECT_EQ(error_of([] { io::broken_from_json(json::array({7})); }), "broken_legs[0]: must be in [1, 6], got 7");
  EXPECT_EQ(error_of([] { io::broken_from_json(json::array({2, 2})); }), "broken_legs[1]: leg 2 is listed twice");
  EXPECT_EQ(error_of([] { io::broken_from_text("0"); }), "--broken: leg numbers are 1-6 separated by commas, got \"0\"");
}

TEST(Faults, ParsedFromTextAndJsonWithTheirStep) {
  const FaultSchedule f = io::faults_from_text({"3@12", "5"});
  EXPECT_EQ(f.step[2], 12);
  EXPECT_EQ(f.step[4], 0);
  EXPECT_EQ(f.at(0), leg_bit(4));
  EXPECT_EQ(f.at(11), leg_bit(4));
  EXPECT_EQ(f.at(12), leg_bit(2) | leg_bit(4));
  EXPECT_EQ(io::faults_to_json(f), json::array({{{"leg", 3}, {"step", 12}}, {{"leg", 5}, {"step", 0}}}));
  EXPECT_EQ(io::faults_from_json(io::faults_to_json(f)), f);
  EXPECT_EQ(error_of([] { io::faults_from_text({"7@1"}); }), "--fault: expects LEG or LEG@STEP with a leg 1-6, got \"7@1\"");
  EXPECT_EQ(error_of([] { io::faults_from_text({"3@-1"}); }), "--fault: expects LEG@STEP with a step 0-10000, got \"3@-1\"");
  EXPECT_EQ(error_of([] { io::faults_from_text({"3@2", "3@4"}); }), "--fault: leg 3 is listed twice");
  EXPECT_EQ(error_of([] { io::faults_from_json(json::array({{{"leg", 2}, {"when", 1}}})); }),
            "faults[0].when: is not a field of a fault (leg, step)");
}

TEST(ParamsCodec, PresetComesFirstWhateverItsPlace) {
  const Params p = io::params_from_json(json{{"sway_max_deg", 30}, {"preset", "extended"}});
  EXPECT_EQ(p.preset, "extended");
  EXPECT_EQ(p.sway_max_deg, 30);
  EXPECT_EQ(p.replacement, 1);
  EXPECT_EQ(io::params_to_json(p)["preset"], "extended");
  EXPECT_EQ(error_of([] { io::params_from_json(json{{"preset", "fast"}}); }),
            "params.preset: unknown preset \"fast\" (known: paper, extended)");
  // A plan file without a preset is the paper's (older files).
  EXPECT_EQ(io::params_from_json(json{{"bm_min", 0.05}}).preset, "paper");
}

TEST(PlanCodec, RoundTripKeepsEveryState) {
  PlanRequest rq;
  rq.map = io::load_map("hole");
  rq.method = Method::FreeGait;
  rq.broken = leg_bit(4);
  const Plan plan = make_plan(rq);
  const json j = io::plan_to_json(plan);
  const Plan back = io::plan_from_json(j);
  ASSERT_EQ(back.states.size(), plan.states.size());
  EXPECT_EQ(back.broken, plan.broken);
  EXPECT_EQ(back.method, plan.method);
  EXPECT_EQ(back.result.steps, plan.result.steps);
  for (std::size_t k = 0; k < plan.states.size(); ++k) {
    EXPECT_EQ(back.states[k].feet, plan.states[k].feet);
    EXPECT_EQ(back.states[k].contact, plan.states[k].contact);
    EXPECT_EQ(back.states[k].support, plan.states[k].support);
  }
  EXPECT_EQ(io::plan_to_json(back).dump(), j.dump());
  EXPECT_EQ(j["states"][0]["support"], nullptr);
  EXPECT_EQ(j["broken_legs"], json::array({5}));
}

// Found by fuzz_plan (its input is in tests/fuzz/corpus/plan): a result whose reached_goal
// is not a boolean threw json's own type_error instead of an error naming the field.
TEST(PlanCodec, ANonBooleanReachedGoalNamesTheField) {
  PlanRequest rq;
  rq.map = io::load_map("flat");
  rq.method = Method::Tripod;
  rq.params.step_cap = 2;
  json j = io::plan_to_json(make_plan(rq));
  for (const json& bad : {json("yes"), json(1), json(nullptr)}) {
    j["result"]["reached_goal"] = bad;
    const std::string msg = error_of([&] { io::plan_from_json(j); });
    EXPECT_NE(msg.find("result.reached_goal"), std::string::npos) << bad.dump() << ": " << msg;
  }
  j["result"]["reached_goal"] = true;
  EXPECT_TRUE(io::plan_from_json(j).result.reached_goal);
}

// result.stop: the stop reason's code, read back; an unknown code names the field; a plan
// written before the field existed reads as "none".
TEST(PlanCodec, ResultStopIsTheStopReasonsCode) {
  PlanRequest rq;
  rq.map = io::load_map("flat");
  rq.method = Method::Tripod;
  rq.params.step_cap = 2;  // flat's goal is 8 m away; 2 steps (each < 2 x 0.86 m) stop at the cap
  json j = io::plan_to_json(make_plan(rq));
  EXPECT_EQ(j["result"]["stop"], "step_cap");
  EXPECT_EQ(io::plan_from_json(j).result.stop, StopReason::StepCap);
  j["result"]["stop"] = "time_limit";
  EXPECT_EQ(io::plan_from_json(j).result.stop, StopReason::TimeLimit);
  for (const json& bad : {json("tired"), json(3)}) {
    j["result"]["stop"] = bad;
    EXPECT_NE(error_of([&] { io::plan_from_json(j); }).find("result.stop"), std::string::npos) << bad.dump();
  }
  j["result"].erase("stop");
  EXPECT_EQ(io::plan_from_json(j).result.stop, StopReason::None);
}

TEST(Maps, BuiltInMapsLoadAndRandomFieldsExpand) {
  const std::vector<std::string> names = io::builtin_map_names();
  const std::vector<std::string> expected = {"bricks", "flat", "hole", "random-300", "random-350", "random-400",
                                             "segmented", "trenches"};
  EXPECT_EQ(names, expected);
  for (const std::string& n : names) EXPECT_NO_THROW(io::load_map(n)) << n;
  MapSpec m = io::load_map("random-350");
  ASSERT_TRUE(m.random.has_value());
  expand_random(m);
  EXPECT_EQ(m.points.size(), 350u);
  EXPECT_EQ(error_of([] { io::load_map("nope"); }),
            "--map: no built-in map \"nope\" (built-in: bricks, flat, hole, random-300, random-350, random-400, "
            "segmented, trenches)");
}

// No silent defaults in a plan file: every field the writer writes is required when read,
// and the error names it. The plan is a two-transition tripod walk on flat (step_cap 2).
namespace {
json small_plan() {
  PlanRequest rq;
  rq.map = io::load_map("flat");
  rq.method = Method::Tripod;
  rq.params.step_cap = 2;
  rq.robot = io::load_robot("elspider");
  return io::plan_to_json(make_plan(rq));
}
}  // namespace

TEST(PlanCodec, AnUnknownStatusIsAnErrorNamingIt) {
  json j = small_plan();
  j["result"]["status"] = "flying";  // before: silently "running"
  EXPECT_EQ(error_of([&] { io::plan_from_json(j); }),
            "result.status: must be \"goal\", \"stuck\", \"budget\", \"cancelled\" or \"running\", got \"flying\"");
  j["result"].erase("status");
  EXPECT_EQ(error_of([&] { io::plan_from_json(j); }), "result.status: is required");
  j["result"]["status"] = 3;
  EXPECT_EQ(error_of([&] { io::plan_from_json(j); }), "result.status: must be a string");
  for (const char* st : {"goal", "stuck", "budget", "cancelled", "running"}) {
    j["result"]["status"] = st;
    EXPECT_STREQ(status_name(io::plan_from_json(j).result.status), st);
  }
}

TEST(PlanCodec, APlanWithoutRobotOrParamsIsRejectedNamingTheField) {
  // Before, both were replaced by the defaults (the Elspider, the paper preset) and the plan
  // was checked and drawn against them.
  for (const char* key : {"robot", "params", "seed", "broken_legs", "result", "states", "map", "method"}) {
    json j = small_plan();
    j.erase(key);
    EXPECT_EQ(error_of([&] { io::plan_from_json(j); }), std::string(key) + ": is required");
  }
}

TEST(PlanCodec, EveryRobotDimensionAndResultNumberIsRequired) {
  for (const char* key : {"thigh", "swing_clearance", "hip_bearing_deg", "name"}) {
    json j = small_plan();
    j["robot"].erase(key);
    EXPECT_EQ(error_of([&] { io::plan_from_json(j); }), std::string("robot.") + key + ": is required");
  }
  json j = small_plan();
  j["robot"]["knee"] = 1;  // a typo is not ignored
  EXPECT_NE(error_of([&] { io::plan_from_json(j); }).find("robot.knee: is not a known field"), std::string::npos);
  for (const char* key : {"reason", "advance", "steps", "nodes", "time_per_step_ms"}) {
    j = small_plan();
    j["result"].erase(key);
    EXPECT_EQ(error_of([&] { io::plan_from_json(j); }), std::string("result.") + key + ": is required");
  }
}

TEST(PlanCodec, EveryStateFieldIsRequired) {
  // Before, a state without `fault` was "every leg not in contact", without step or margin 0,
  // and a body [x, y] had yaw 0.
  for (const char* key : {"fault", "step", "margin", "support", "contact"}) {
    json j = small_plan();
    j["states"][1].erase(key);
    EXPECT_EQ(error_of([&] { io::plan_from_json(j); }), std::string("states[1].") + key + ": is required");
  }
  json j = small_plan();
  j["states"][0]["body"] = {0, 0};
  EXPECT_EQ(error_of([&] { io::plan_from_json(j); }), "states[0].body: must be [x, y, yaw]");
}

TEST(PlanCodec, TheShippedGaitChartIsTheStatesOwn) {
  json j = small_plan();
  // A tripod plan of two transitions from six feet down: transition 1 supports on one
  // tripod and swings the other (docs/model.md §8), transition 2 the reverse; no leg is up.
  ASSERT_EQ(j["gait"].size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    int support = 0, swing = 0;
    for (const json& c : j["gait"][k]) support += c == "support", swing += c == "swing";
    EXPECT_EQ(support, 3) << k;
    EXPECT_EQ(swing, 3) << k;
    for (std::size_t i = 0; i < 6; ++i) EXPECT_NE(j["gait"][0][i], j["gait"][1][i]) << "L" << i + 1 << " alternates";
  }
  EXPECT_NO_THROW(io::plan_from_json(j));
  j["gait"][1][0] = j["gait"][1][0] == "swing" ? "support" : "swing";
  EXPECT_NE(error_of([&] { io::plan_from_json(j); }).find("gait[1]: does not match states[2]"), std::string::npos);
  j = small_plan();
  j["gait"].erase(1);
  EXPECT_EQ(error_of([&] { io::plan_from_json(j); }), "gait: must hold one row per transition (2)");
  j = small_plan();
  j["swing_profile"]["height"][10] = 1.0;
  EXPECT_NE(error_of([&] { io::plan_from_json(j); }).find("swing_profile: does not match"), std::string::npos);
  // Without the derived fields (an older file) the plan reads, and writes them out again.
  j = small_plan();
  const json gait = j["gait"];
  j.erase("gait");
  j.erase("swing_profile");
  EXPECT_EQ(io::plan_to_json(io::plan_from_json(j))["gait"], gait);
}

TEST(RobotCodec, ARobotFileMustGiveEveryDimension) {
  json r = io::robot_to_json(io::load_robot("elspider"));
  r.erase("coxa");
  EXPECT_EQ(error_of([&] { io::robot_from_json(r); }), "robot.coxa: is required");
}

TEST(TreeCodec, EveryColumnIsRequiredAndChecked) {
  // One root node, written by the codec itself; before, a missing x/y/support column was 0
  // and an on_plan that is not a boolean was false.
  TreeNodeRecord root;
  root.support = leg_bit(0) | leg_bit(5);
  root.on_plan = true;
  const json t = io::tree_to_json({root});
  EXPECT_EQ(t["support"][0], "100001");
  EXPECT_EQ(io::tree_from_json(t)[0].support, root.support);
  for (const char* key : {"x", "y", "support", "on_plan"}) {
    json bad = t;
    bad.erase(key);
    EXPECT_EQ(error_of([&] { io::tree_from_json(bad); }), std::string("tree.") + key + ": is required");
  }
  json bad = t;
  bad["on_plan"][0] = "yes";
  EXPECT_EQ(error_of([&] { io::tree_from_json(bad); }), "tree.on_plan[0]: must be true or false");
  bad = t;
  bad["support"][0] = "10x001";
  EXPECT_EQ(error_of([&] { io::tree_from_json(bad); }), "tree.support[0]: must be six of 0 and 1 (s1..s6), got \"10x001\"");
}
