// Issue 21 item 3: the memory limits are counted in measured bytes (limits.h, docs/api.md
// "Large reads and memory"): the live search trees of active runs at their max_nodes, and
// a picture at what drawing it holds (its tree's shapes and its frame buffers).
#include "http_test_util.h"

#include "http/memory.h"

namespace hexplan::test {

// Active search runs reserve params.max_nodes x live_tree_node_bytes; one that would pass
// live_tree_bytes is 429 naming params.max_nodes; a gait reserves nothing; an ended run
// gives its share back.
TEST(HttpMemoryLimits, LiveSearchTreesAreBoundedByTheirMaxNodes) {
  http::Limits limits;
  limits.live_tree_node_bytes = 1000;
  limits.live_tree_bytes = 250000;  // 250 nodes' worth
  TestServer server(limits);
  const auto step_run = [](int max_nodes) {
    return json{{"map", small_map()}, {"method", "sliding-mcts"}, {"mode", "step"}, {"params", {{"max_nodes", max_nodes}}}};
  };
  const std::string first = create_run(server.port(), step_run(200));  // 200,000 bytes reserved
  const Reply refused = post(server.port(), "/api/runs", step_run(100));
  EXPECT_EQ(refused.status, 429) << refused.body;
  EXPECT_EQ(refused.code(), "too_many_runs");
  EXPECT_EQ(refused.field(), "params.max_nodes");
  EXPECT_NE(refused.body.find("1000 bytes a node"), std::string::npos) << refused.body;
  // A gait has no tree.
  EXPECT_EQ(post(server.port(), "/api/runs", {{"map", small_map()}, {"method", "free-gait"}}).status, 201);
  EXPECT_EQ(del(server.port(), "/api/runs/" + first).status, 200);
  EXPECT_EQ(post(server.port(), "/api/runs", step_run(100)).status, 201) << "the cancelled run's share is free again";
}

// A picture that alone would hold more than max_picture_bytes is refused (422 naming w)
// before anything is drawn; the estimate grows with the pixels and, for view=tree, the nodes.
TEST(HttpMemoryLimits, APictureTooLargeToDrawIs422) {
  http::Limits limits;
  limits.max_picture_bytes = 8u << 20;
  TestServer server(limits);
  const std::string id = create_run(server.port(), {{"map", small_map()}, {"method", "free-gait"}});
  wait_run_end(server.port(), id);
  const Reply r = get(server.port(), "/api/runs/" + id + "/image.png?view=top&w=2048&h=2048");
  EXPECT_EQ(r.status, 422) << r.body;
  EXPECT_EQ(r.field(), "w");
  EXPECT_NE(r.body.find("2048x2048 picture needs about"), std::string::npos) << r.body;
  // The measured costs: 72 B a pixel up to 2048x2048, 32 B above; a tree adds a node's shapes.
  EXPECT_EQ(http::picture_bytes(limits, 0, 2048, 2048), std::size_t{2048} * 2048 * 72);
  EXPECT_EQ(http::picture_bytes(limits, 0, 4096, 4096), std::size_t{4096} * 4096 * 32);
  EXPECT_EQ(http::picture_bytes(limits, 1000, 1280, 800) - http::picture_bytes(limits, 0, 1280, 800),
            std::size_t{1000} * (64 + 1024 + 512));
}

}  // namespace hexplan::test
