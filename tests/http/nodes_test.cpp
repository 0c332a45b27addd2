// GET /api/runs/{id}/nodes/{n}: a tree node's full state, with answers that follow from the
// rules: the root of a fresh Sliding-MCTS is the start (body at the map's start, no parent,
// depth 0, no support state yet), a broken leg is up with the reason "broken", one
// iteration expands exactly one child under the root (ids are arena indices: node 1).
#include "http_test_util.h"

namespace hexplan::test {

// L5 broken at the start. Under the paper preset it is up from the start; under the
// extended one (the default) it was broken while standing on all six and still stands at the
// root (docs/model.md §7.3). A child of the root then either lifts it (the body moves on
// the other five) or holds it as a support leg with the body still (a re-placement): never
// a body move with the broken leg on the ground. Once up it stays up.
class HttpNodeState : public ::testing::TestWithParam<const char*> {};

TEST_P(HttpNodeState, RootAndFirstChildOfASteppedSlidingMcts) {
  const bool paper = std::string(GetParam()) == "paper";
  TestServer server;
  const std::string id = create_run(server.port(), {{"map", "flat"}, {"method", "sliding-mcts"}, {"seed", 1},
                                                    {"mode", "step"}, {"broken_legs", {5}},
                                                    {"params", {{"preset", GetParam()}}}});
  Reply r = get(server.port(), "/api/runs/" + id + "/nodes/0");
  ASSERT_EQ(r.status, 200) << r.body;
  json n = r.json_body;
  EXPECT_EQ(n["id"], 0);
  EXPECT_TRUE(n["parent"].is_null());
  EXPECT_EQ(n["depth"], 0);
  EXPECT_TRUE(n["support_state"].is_null());
  EXPECT_EQ(n["children"], json::array());
  EXPECT_EQ(n["search_root"], true);
  // flat's start is (0, 0) with yaw 0
  EXPECT_DOUBLE_EQ(n["body"][0].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(n["body"][1].get<double>(), 0.0);
  ASSERT_EQ(n["feet"].size(), 6u);
  ASSERT_EQ(n["contact"].size(), 6u);
  // L5 (index 4) is broken; under the paper preset it is up, faulty, and says why; under
  // the extended one it stands. flat has footholds for the others.
  for (int i = 0; i < 6; ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(n["broken"][i], i == 4);
    const bool up = paper && i == 4;
    EXPECT_EQ(n["contact"][i], !up);
    EXPECT_EQ(n["fault"][i], up);
    if (up) EXPECT_EQ(n["fault_reason"][i], "broken");
    else EXPECT_TRUE(n["fault_reason"][i].is_null());
  }
  // one iteration: one new child of the root, node 1
  ASSERT_EQ(post(server.port(), "/api/runs/" + id + "/step", {{"iterations", 1}}).status, 200);
  n = get(server.port(), "/api/runs/" + id + "/nodes/0").json_body;
  EXPECT_EQ(n["children"], json({1}));
  EXPECT_EQ(n["visits"], 1);
  r = get(server.port(), "/api/runs/" + id + "/nodes/1");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json_body["parent"], 0);
  EXPECT_EQ(r.json_body["depth"], 1);
  EXPECT_EQ(r.json_body["visits"], 1);
  EXPECT_TRUE(r.json_body["support_state"].is_string());
  EXPECT_EQ(r.json_body["support_state"].get<std::string>().size(), 6u);
  EXPECT_EQ(r.json_body["broken"][4], true);
  const bool holds = r.json_body["support_state"].get<std::string>()[4] == '1';
  if (paper || !holds) {
    // lifted (or up from the start): the broken leg is not on the ground and says why
    EXPECT_EQ(r.json_body["support_state"].get<std::string>()[4], '0');
    EXPECT_EQ(r.json_body["contact"][4], false);
    EXPECT_EQ(r.json_body["fault_reason"][4], "broken");
  } else {
    // held as a support leg: it still stands and the body has not moved from the root's
    EXPECT_EQ(r.json_body["contact"][4], true);
    EXPECT_DOUBLE_EQ(r.json_body["body"][0].get<double>(), 0.0);
    EXPECT_DOUBLE_EQ(r.json_body["body"][1].get<double>(), 0.0);
  }
  del(server.port(), "/api/runs/" + id);
}

INSTANTIATE_TEST_SUITE_P(Presets, HttpNodeState, ::testing::Values("paper", "extended"),
                         [](const ::testing::TestParamInfo<const char*>& p) { return std::string(p.param); });

TEST(HttpNodes, BadNodesAndGaitsAreClearErrors) {
  TestServer server;
  const std::string id = create_run(server.port(), {{"map", "flat"}, {"method", "sliding-mcts"}, {"mode", "step"}});
  Reply r = get(server.port(), "/api/runs/" + id + "/nodes/2");  // the tree holds node 0 only
  EXPECT_EQ(r.status, 404) << r.body;
  EXPECT_NE(r.body.find("no node 2"), std::string::npos) << r.body;
  r = get(server.port(), "/api/runs/" + id + "/nodes/abc");
  EXPECT_EQ(r.status, 400) << r.body;
  r = get(server.port(), "/api/runs/" + id + "/nodes/-1");
  EXPECT_EQ(r.status, 400) << r.body;
  r = get(server.port(), "/api/runs/nosuchrun/nodes/0");
  EXPECT_EQ(r.status, 404) << r.body;
  del(server.port(), "/api/runs/" + id);
  const std::string gait = create_run(server.port(), {{"map", "flat"}, {"method", "tripod"}, {"mode", "step"}});
  r = get(server.port(), "/api/runs/" + gait + "/nodes/0");
  EXPECT_EQ(r.status, 409) << r.body;
  EXPECT_NE(r.body.find("gait"), std::string::npos) << r.body;
  del(server.port(), "/api/runs/" + gait);
}

}  // namespace hexplan::test

namespace hexplan::test {

// A browser accepts "gzip, deflate, br": the answer is gzip (brotli at httplib's quality
// takes seconds for a large random field); a client that accepts only brotli gets the
// body uncompressed.
TEST(HttpEncoding, GzipRatherThanBrotli) {
  TestServer server;
  const auto ask = [&](const std::string& accept) {
    return raw_request(server.port(), "GET /api/methods HTTP/1.1\r\nHost: 127.0.0.1\r\nAccept-Encoding: " + accept +
                                          "\r\nConnection: close\r\n\r\n").bytes;
  };
  std::string r = ask("gzip, deflate, br");
  EXPECT_NE(r.find("HTTP/1.1 200"), std::string::npos) << r.substr(0, 200);
  EXPECT_NE(r.find("Content-Encoding: gzip"), std::string::npos) << r.substr(0, 300);
  r = ask("br");
  EXPECT_NE(r.find("HTTP/1.1 200"), std::string::npos) << r.substr(0, 200);
  EXPECT_EQ(r.find("Content-Encoding"), std::string::npos) << r.substr(0, 300);
  EXPECT_NE(r.find("sliding-mcts"), std::string::npos);
}

}  // namespace hexplan::test
