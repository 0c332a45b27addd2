// Issue 21 item 3: the server's memory goes back to the system. A run's search tree costs
// ~1 KB a node while it searches, most of it the untried successors of partly expanded
// nodes; once the run has ended, only the nodes are kept (~130-190 B a node in RSS). Large
// reads (?tree=1, snapshots, pictures) give back what they held when they end. Each test
// reads this process's RSS (the server runs in it) from /proc/self/status, and is bounded
// by counts (nodes, reads); the waits are bounded and only let a trim that is already
// under way finish, no figure depends on the machine's speed.
#include "http_test_util.h"

#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace hexplan::test {

namespace {

constexpr std::size_t MiB = std::size_t{1} << 20;

std::size_t rss_bytes() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmRSS:", 0) == 0) return static_cast<std::size_t>(std::stoull(line.substr(6))) * 1024;
  return 0;
}

// A Sliding-MCTS run that stops at its node cap with a tree of `nodes` nodes (N_Samp above
// the cap, so the root never slides and the tree holds every node created).
json big_tree_run(int nodes, int seed) {
  return {{"map", "random-300"},
          {"method", "sliding-mcts"},
          {"seed", seed},
          {"params", {{"max_nodes", nodes}, {"n_samp", 20000}}}};
}

// GET `path` with the body counted and dropped as it arrives (parsing 4.5 MiB of JSON on
// the client would itself leave memory in this process); the status, 0 for no answer.
int get_discarding(int port, const std::string& path, std::size_t& bytes) {
  httplib::Client cli("127.0.0.1", port);
  cli.set_read_timeout(60, 0);
  bytes = 0;
  const auto res = cli.Get(path.c_str(), [&](const char*, std::size_t n) {
    bytes += n;
    return true;
  });
  return res ? res->status : 0;
}

// Waits (at most `timeout`) for the RSS to come within `bound` bytes above `base`;
// returns the last figure read.
std::size_t rss_settles(std::size_t base, std::size_t bound, std::chrono::milliseconds timeout = 10s) {
  std::size_t now = rss_bytes();
  wait_until([&] { return (now = rss_bytes()) <= base + bound; }, timeout);
  return now;
}

}  // namespace

// An ended run keeps its tree for reading (snapshots, ?tree=1, pictures, node states), but
// not what only further search needs: 40,000 nodes kept cost < 240 B a node, where the
// same tree while searching costs ~850 B a node (before: an ended run held that for its
// whole lifetime, 34 MB here).
TEST(HttpMemory, AnEndedRunKeepsItsTreeAtAboutTheNodesOwnSize) {
  TestServer server;
  // Warm up what every run loads once (the built-in map, the planner's tables).
  wait_run_end(server.port(), create_run(server.port(), big_tree_run(2000, 9)));
  const std::size_t before = rss_bytes();
  constexpr int kNodes = 40000;
  const std::string id = create_run(server.port(), big_tree_run(kNodes, 1));
  const json run = wait_run_end(server.port(), id, 120s);
  ASSERT_EQ(run["status"], "finished") << run.dump();
  ASSERT_EQ(run["progress"]["tree_size"], kNodes) << run["result"].dump();
  // The kept tree (40,000 x 128 B = 5 MiB, ~7 MiB with the allocator's overhead) and the
  // ended run's event log (at most 4 MiB of JSON): 9.6 MiB + 8 MiB.
  const std::size_t bound = kNodes * 240 + 8 * MiB;
  const std::size_t after = rss_settles(before, bound);
  EXPECT_LE(after, before + bound) << "an ended run of " << kNodes << " nodes holds " << (after - before) / 1024
                                   << " KiB (bound " << bound / 1024 << " KiB)";
  // The tree is still there to read.
  const Reply tree = get(server.port(), "/api/runs/" + id + "?tree=1");
  ASSERT_EQ(tree.status, 200);
  EXPECT_EQ(tree.json_body["tree"]["id"].size(), static_cast<std::size_t>(kNodes));
  EXPECT_EQ(get(server.port(), "/api/runs/" + id + "/nodes/" + std::to_string(kNodes - 1)).status, 200);
}

// 24 reads of a 40,000-node tree (?tree=1, 4 at a time on 4 client threads: each holds a
// 2.5 MiB copy of the records and writes ~4.5 MiB of JSON): once they are over the RSS is
// back within 16 MiB of where it was before them (before: glibc kept the copies in the
// arenas of the threads that served them, ~55 MiB). The process runs with glibc's
// defaults (no configure_allocator), so it is the trims that bring the memory back.
TEST(HttpMemory, BigReadsGiveTheirMemoryBackWhenTheyEnd) {
  TestServer server;
  constexpr int kNodes = 40000;
  const std::string id = create_run(server.port(), big_tree_run(kNodes, 2));
  const json run = wait_run_end(server.port(), id, 120s);
  ASSERT_EQ(run["progress"]["tree_size"], kNodes) << run["result"].dump();
  constexpr int kThreads = 4, kReadsEach = 6;
  std::atomic<int> ok{0};
  const auto reads = [&](int each) {
    std::vector<std::thread> clients;
    for (int t = 0; t < kThreads; ++t)
      clients.emplace_back([&] {
        for (int k = 0; k < each; ++k) {
          std::size_t bytes = 0;
          const int status = get_discarding(server.port(), "/api/runs/" + id + "?tree=1", bytes);
          if (status == 200 && bytes > kNodes * 40u) ++ok;  // ~110 bytes of JSON a node
          else if (status != 503) ADD_FAILURE() << status << ", " << bytes << " bytes";
        }
      });
    for (auto& c : clients) c.join();
  };
  // Warm up: the code paths, and the allocator's arenas of the threads that serve reads.
  // As many reads as are measured: which of the pool's workers serve them depends on the
  // machine's load, and a worker that serves its first big read during the measured reads
  // keeps its arena's residue (a run under load with a warm-up of 2 reads per client
  // ended 16.5 MiB above, 0.5 MiB over the bound).
  reads(kReadsEach);
  ok = 0;
  const std::size_t before = rss_bytes();
  reads(kReadsEach);
  EXPECT_GE(ok.load(), kReadsEach) << "the budget serves at least one read at a time";
  // Thread stacks and per-thread allocator state of the threads that served them stay:
  // 16 MiB (before: ~55 MiB).
  const std::size_t bound = 16 * MiB;
  const std::size_t after = rss_settles(before, bound);
  EXPECT_LE(after, before + bound) << ok.load() << " reads of " << kNodes << " nodes left " << (after - before) / 1024
                                   << " KiB more resident (bound " << bound / 1024 << " KiB)";
}

}  // namespace hexplan::test
