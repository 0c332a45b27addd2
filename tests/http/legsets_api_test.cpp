// GET /api/legsets: what each set of broken legs allows the server's robot (docs/api.md),
// checked against answers derived here from the robot file and docs/model.md, not from the
// server's code: §7.4 (three neighbouring legs can never hold the COG; the Elspider's L4 L5
// L6 reach at most y = -0.29 + 0.86 sin 15° = -0.067 m, so such a set leaves the COG that
// far outside; of the 15 pairs only the opposite ones L1+L4, L2+L5, L3+L6 can walk) and §6.6
// (up from the start, the usable legs at their nominal footholds must hold the COG bm_min
// inside: the widest gap between their bearings decides).
#include "http_test_util.h"
#include "io/files.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

namespace hexplan::test {

namespace {

constexpr double kPi = 3.14159265358979323846;
double rad(double d) { return d * kPi / 180; }

std::vector<int> ints(const json& a) {
  std::vector<int> out;
  for (const json& v : a) out.push_back(v.get<int>());
  return out;
}
// Legs (1-6) all next to each other around the body (L6 and L1 are neighbours).
bool in_a_row(const std::vector<int>& legs) {
  const std::set<int> s(legs.begin(), legs.end());
  for (int start : legs) {
    bool all = true;
    for (std::size_t k = 0; k < legs.size(); ++k) all = all && s.count(((start - 1 + static_cast<int>(k)) % 6) + 1);
    if (all) return true;
  }
  return false;
}
std::string name(const std::vector<int>& legs) {
  std::string s;
  for (int l : legs) s += (s.empty() ? "L" : "+L") + std::to_string(l);
  return s;
}

}  // namespace

TEST(HttpLegsetsApi, EverySetAnsweredAsDocsModelSection7_4Says) {
  TestServer server;
  const RobotGeometry robot = io::load_robot("elspider");
  // §7.4's figure from the robot file: the outer corner of L6's sector (coxa end at bearing
  // -30°, the sector's edge at -30° + 45°) is as far towards +y as L4 L5 L6 reach.
  const double apex = robot.body_radius + robot.coxa;
  const double b6 = robot.hip_bearing_deg[5];
  const double reach_y = apex * std::sin(rad(b6)) + robot.workspace_r_max * std::sin(rad(b6 + robot.workspace_half_angle_deg));
  ASSERT_NEAR(reach_y, -0.29 + 0.86 * std::sin(rad(15)), 1e-12);
  ASSERT_NEAR(reach_y, -0.067, 0.0005);

  const Reply r = get(server.port(), "/api/legsets");
  ASSERT_EQ(r.status, 200) << r.body;
  const json& body = r.json_body;
  EXPECT_EQ(body["robot"], "elspider");
  const double bm_min = body["bm_min"].get<double>();
  // the parameter registry's default, which a run starts from
  const json params = get(server.port(), "/api/params").json_body;
  for (const json& p : params)
    if (p["name"] == "bm_min") {
      EXPECT_EQ(bm_min, p["default"].get<double>());
    }
  const json& sets = body["sets"];
  ASSERT_EQ(sets.size(), 63u) << "every non-empty set of the six legs";
  std::set<std::vector<int>> seen;
  int pairs = 0, pairs_walking = 0;
  for (const json& s : sets) {
    const std::vector<int> broken = ints(s["broken"]);
    EXPECT_TRUE(seen.insert(broken).second) << name(broken) << " twice";
    std::vector<int> working;
    for (int l = 1; l <= 6; ++l)
      if (std::find(broken.begin(), broken.end(), l) == broken.end()) working.push_back(l);
    EXPECT_EQ(ints(s["working"]), working) << name(broken);
    const json& w = s["walk"];
    SCOPED_TRACE(name(broken) + ": " + s.dump());
    if (working.size() < 4) {
      // one swinging leaves fewer than three to hold the body
      EXPECT_FALSE(w["possible"].get<bool>());
      EXPECT_TRUE(w["leg"].is_null());
      EXPECT_NE(w["reason"].get<std::string>().find("only " + std::to_string(working.size()) + " working legs"), std::string::npos);
      continue;
    }
    if (broken.size() == 1) {
      EXPECT_TRUE(w["possible"].get<bool>()) << "a single broken leg walks";
    }
    if (broken.size() == 2) {
      ++pairs;
      const bool opposite = broken[1] - broken[0] == 3;
      EXPECT_EQ(w["possible"].get<bool>(), opposite) << "of the pairs only the opposite ones walk";
      pairs_walking += w["possible"].get<bool>() ? 1 : 0;
    }
    if (w["possible"].get<bool>()) {
      EXPECT_TRUE(w["leg"].is_null());
      EXPECT_TRUE(w["holders"].empty());
      EXPECT_EQ(w["reason"], "");
      continue;
    }
    // the leg that cannot swing is a working one, the holders are the other working legs
    const int leg = w["leg"].get<int>();
    EXPECT_NE(std::find(working.begin(), working.end(), leg), working.end());
    std::vector<int> holders = working;
    holders.erase(std::find(holders.begin(), holders.end(), leg));
    EXPECT_EQ(ints(w["holders"]), holders);
    EXPECT_LT(w["margin"].get<double>(), bm_min);
    if (working.size() == 4) {
      // a non-opposite pair: while that leg swings, three neighbours hold the body, and
      // wherever their feet stand the COG stays outside their polygon by the figure
      EXPECT_TRUE(in_a_row(holders)) << "holders " << name(holders);
      EXPECT_NEAR(w["margin"].get<double>(), reach_y, 1e-6);
      EXPECT_NE(w["reason"].get<std::string>().find("L" + std::to_string(leg) + " swing"), std::string::npos);
    }
  }
  EXPECT_EQ(pairs, 15);
  EXPECT_EQ(pairs_walking, 3);
}

// §6.6, up from the start: the usable legs stand at their nominal footholds (radius body +
// coxa + nominal reach at the hip bearings). Their polygon holds the COG at R cos(g / 2),
// g the widest gap between consecutive usable bearings (the chord across that gap is the
// nearest edge) while g <= 180°; past 180° the COG is outside.
TEST(HttpLegsetsApi, StandingAnswersFollowTheNominalFeet) {
  TestServer server;
  const RobotGeometry robot = io::load_robot("elspider");
  const double R = robot.body_radius + robot.coxa + robot.nominal_reach;
  for (double bm_min : {0.05, 0.3, 0.6}) {
    const std::string path = "/api/legsets?bm_min=" + std::to_string(bm_min);
    const Reply r = get(server.port(), path);
    if (bm_min > 0.5) {  // the parameter's range (GET /api/params: bm_min in [0, 0.5])
      EXPECT_EQ(r.status, 400) << r.body;
      EXPECT_EQ(r.field(), "bm_min");
      continue;
    }
    ASSERT_EQ(r.status, 200) << r.body;
    EXPECT_DOUBLE_EQ(r.json_body["bm_min"].get<double>(), bm_min);
    for (const json& s : r.json_body["sets"]) {
      const std::vector<int> usable = ints(s["stand"]["usable"]);
      SCOPED_TRACE(path + " " + s.dump());
      EXPECT_EQ(usable, ints(s["working"]));
      if (usable.size() < 3) {
        EXPECT_FALSE(s["stand"]["possible"].get<bool>());
        EXPECT_TRUE(s["stand"]["margin"].is_null());
        continue;
      }
      std::vector<double> b;
      for (int l : usable) b.push_back(robot.hip_bearing_deg[static_cast<std::size_t>(l - 1)]);
      std::sort(b.begin(), b.end());
      double gap = 360 - (b.back() - b.front());
      for (std::size_t i = 1; i < b.size(); ++i) gap = std::max(gap, b[i] - b[i - 1]);
      const double m = s["stand"]["margin"].get<double>();
      if (gap <= 180 + 1e-9) {
        EXPECT_NEAR(m, R * std::cos(rad(gap / 2)), 1e-9);
        if (gap < 180 - 1e-9) {
          EXPECT_EQ(s["stand"]["possible"].get<bool>(), R * std::cos(rad(gap / 2)) >= bm_min);
        } else {
          EXPECT_FALSE(s["stand"]["possible"].get<bool>()) << "the COG on an edge, less than bm_min inside";
        }
      } else {
        EXPECT_LT(m, 0);
        EXPECT_FALSE(s["stand"]["possible"].get<bool>());
      }
    }
  }
}

TEST(HttpLegsetsApi, OneSetAsTheWholeListSaysAndBadQueriesRefused) {
  TestServer server;
  const json all = get(server.port(), "/api/legsets?bm_min=0.05").json_body["sets"];
  for (const std::string& q : {std::string("1,3"), std::string("1,4"), std::string("5"), std::string("2,3,4"), std::string("6,1")}) {
    const Reply r = get(server.port(), "/api/legsets?bm_min=0.05&broken=" + q);
    ASSERT_EQ(r.status, 200) << q << ": " << r.body;
    ASSERT_EQ(r.json_body["sets"].size(), 1u);
    const json& one = r.json_body["sets"][0];
    bool found = false;
    for (const json& s : all)
      if (s["broken"] == one["broken"]) {
        EXPECT_EQ(s, one) << q;
        found = true;
      }
    EXPECT_TRUE(found) << q;
  }
  for (const std::string& q : {std::string("broken="), std::string("broken=0"), std::string("broken=7"), std::string("broken=1,1"),
                               std::string("broken=1,"), std::string("broken=1;2"), std::string("bm_min=abc"), std::string("bm_min=-0.1"),
                               std::string("bm_min=nan"), std::string("bm_min=0.05x"), std::string("legs=1")}) {
    const Reply r = get(server.port(), "/api/legsets?" + q);
    EXPECT_EQ(r.status, 400) << q << ": " << r.body;
    EXPECT_EQ(r.code(), "bad_request") << q;
    EXPECT_EQ(r.field(), q.substr(0, q.find('='))) << q;
  }
  EXPECT_EQ(post(server.port(), "/api/legsets", json::object()).status, 405);
}

}  // namespace hexplan::test
