// The socket layer under attack (issue 13, items 3, 5, 7, 11): slow clients, oversized
// bodies, a second server on a busy port, SIGTERM with slow clients and a long iteration.
// Every loop is bounded; the only time bounds are generous "it did not hang" ones.
#include "http_test_util.h"

#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <future>

namespace hexplan::test {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The server has closed (or reset) fd: a read sees EOF or an error at once.
bool closed_by_server(int fd) {
  pollfd p{fd, POLLIN, 0};
  if (::poll(&p, 1, 0) <= 0) return false;
  char c;
  return ::recv(fd, &c, 1, MSG_PEEK | MSG_DONTWAIT) <= 0;
}

// `n` connections that each send a request head one byte every `gap`, until told to stop
// or `budget` passes. Reports how many the server closed on its own.
class SlowClients {
public:
  SlowClients(int port, int n, std::chrono::milliseconds gap, std::chrono::milliseconds budget) {
    for (int i = 0; i < n; ++i) fds_.push_back(connect_raw(port));
    thread_ = std::thread([this, gap, budget] {
      const std::string head = "GET /api/health HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: ";
      const auto end = Clock::now() + budget;
      std::vector<bool> closed(fds_.size(), false);
      for (std::size_t k = 0; !stop_ && Clock::now() < end; ++k) {
        for (std::size_t i = 0; i < fds_.size(); ++i) {
          if (closed[i] || fds_[i] < 0) continue;
          if (closed_by_server(fds_[i]) ||
              ::send(fds_[i], k < head.size() ? &head[k] : "a", 1, MSG_NOSIGNAL | MSG_DONTWAIT) < 0) {
            closed[i] = true;
            ++closed_;
          }
        }
        std::this_thread::sleep_for(gap);
      }
      running_ = false;
    });
  }
  ~SlowClients() {
    stop_ = true;
    thread_.join();
    for (int fd : fds_)
      if (fd >= 0) ::close(fd);
  }
  bool running() const { return running_; }
  int closed() const { return closed_; }

private:
  std::vector<int> fds_;
  std::thread thread_;
  std::atomic<bool> stop_{false}, running_{true};
  std::atomic<int> closed_{0};
};

}  // namespace

// Item 3: 48 connections (as many as the server's worker threads) trickle a request head
// one byte every 100 ms. Each read arrives well within the per-read timeout, so before the
// whole-request deadline they held every thread and /api/health waited until they gave up.
TEST(HttpAttack, SlowClientsCannotStopHealth) {
  http::Limits limits;
  limits.request_deadline = 1000ms;
  TestServer server(limits);
  SlowClients slow(server.port(), 48, 100ms, 15s);
  std::this_thread::sleep_for(300ms);  // every slow connection holds a thread by now
  const auto t0 = Clock::now();
  const Reply health = get(server.port(), "/api/health");
  const double took = seconds_since(t0);
  std::printf("[ measure  ] /api/health with 48 slow clients: %.3f s\n", took);
  EXPECT_EQ(health.status, 200);
  EXPECT_TRUE(slow.running()) << "health was answered only after the slow clients gave up";
  EXPECT_TRUE(wait_until([&] { return slow.closed() == 48; }, 10s))
      << "the server closes a request that outlasts its deadline; closed: " << slow.closed();
}

// Item 11: a 2 MiB body. The server answers 413 from Content-Length, then reads and drops
// the rest before closing, so the client finishes sending and reads the 413 and its
// message (an immediate close with unread bytes resets the connection instead).
TEST(HttpAttack, AnOversizedBodyGets413TheClientCanRead) {
  TestServer server;
  for (int round = 0; round < 3; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    const int fd = connect_raw(server.port());
    ASSERT_GE(fd, 0);
    timeval tv{10, 0};
    ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
    ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    const std::size_t size = 2u << 20;
    const std::string head = "POST /api/runs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\nContent-Length: " +
                             std::to_string(size) + "\r\n\r\n";
    EXPECT_TRUE(send_raw(fd, head + std::string(size, ' '))) << "the whole body could be sent";
    std::string reply;
    char buf[4096];
    // Each recv waits at most 10 s (SO_RCVTIMEO), all of them at most 30 s.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (std::chrono::steady_clock::now() < deadline) {
      const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
      if (n <= 0) break;
      reply.append(buf, static_cast<std::size_t>(n));
    }
    ::close(fd);
    EXPECT_EQ(reply.rfind("HTTP/1.1 413", 0), 0u) << reply;
    EXPECT_NE(reply.find("payload_too_large"), std::string::npos);
    EXPECT_NE(reply.find("larger than 1048576 bytes"), std::string::npos);
  }
  EXPECT_EQ(get(server.port(), "/api/health").status, 200);
}

// Item 7: no SO_REUSEPORT. A second server on a busy port fails to start, with an error
// naming the port, instead of sharing the connections with the first.
TEST(HttpAttack, ASecondServerOnABusyPortFails) {
  TestServer first;
  http::ServerConfig cfg;
  cfg.port = first.port();
  cfg.maps_dir = first.temp_dir() / "other-maps";
  cfg.web_dir = first.web_dir();
  http::Server second(cfg);
  try {
    second.bind();
    ADD_FAILURE() << "a second server bound the busy port " << first.port();
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(std::to_string(first.port())), std::string::npos) << what;
    EXPECT_NE(what.find("in use"), std::string::npos) << what;
  }
  // Every request still reaches the first server (a map saved there is found each time).
  ASSERT_EQ(put(first.port(), "/api/maps/only-here", small_map()).status, 201);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(get(first.port(), "/api/maps/only-here").status, 200);
}

// Item 7: the listen backlog is the configured 128, not httplib's 5 (ss shows a listening
// socket's backlog as its Send-Q).
TEST(HttpAttack, TheListenBacklogIsWide) {
  TestServer server;
  const std::string cmd = "ss -ltnH 'sport = :" + std::to_string(server.port()) + "' 2>/dev/null";
  FILE* p = ::popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char line[512] = {0};
  const bool got = std::fgets(line, sizeof line, p) != nullptr;
  ::pclose(p);
  // ss comes with iproute2, a test package of scripts/setup.sh: without it the test fails.
  ASSERT_TRUE(got) << "ss (iproute2) did not list the listening socket: " << cmd;
  // "LISTEN 0 128 127.0.0.1:PORT ...": state, Recv-Q, Send-Q (the backlog).
  char state[32] = {0};
  unsigned recv_q = 0, backlog = 0;
  ASSERT_EQ(std::sscanf(line, "%31s %u %u", state, &recv_q, &backlog), 3) << line;
  EXPECT_EQ(backlog, 128u) << line;
}

// Item 5: SIGTERM ends `hexplan serve` within its budget whatever is going on: slow
// clients trickling request heads (before, each held the stop until its request was
// complete: 20 s here), a client that never reads its stream, and a Fast-MCTS run in the
// middle of its first iteration (rollouts of up to 10,000 steps per child on a 1,000 m
// corridor; ~0.5 s on this build, once 22 s).
TEST(HttpAttack, SigtermStopsTheServerWhateverClientsAndRunsDo) {
  const std::filesystem::path maps = std::filesystem::temp_directory_path() / ("hexplan-sigterm-" + std::to_string(::getpid()));
  int port = 0;
  const pid_t pid = start_serve(maps, port);
  ASSERT_GT(pid, 0);
  ASSERT_GT(port, 0);
  const json corridor = {{"format", "hexplan.map/1"},
                         {"name", "corridor"},
                         {"bounds", {{"xmin", -1}, {"xmax", 1000}, {"ymin", -1}, {"ymax", 1}}},
                         {"start", {{"x", 0}, {"y", 0}, {"yaw", 0}}},
                         {"goal", {{"x", 999}, {"y", 0}}},
                         {"resolution", 0.1},
                         {"regions", json::array({{{"shape", "rect"}, {"min", {-1, -0.5}}, {"max", {1000, 0.5}}}})}};
  const std::string id = create_run(port, {{"map", corridor},
                                           {"method", "fast-mcts-expert"},
                                           {"params", {{"footholds_per_action", 8}, {"foothold_top_k", 16}, {"step_cap", 10000}}}});
  SlowClients slow(port, 8, 200ms, 20s);
  SseReader idle(port, "/api/runs/" + id + "/events");  // never read after its head
  std::this_thread::sleep_for(500ms);
  const auto t0 = Clock::now();
  ::kill(pid, SIGTERM);
  int status = 0;
  const bool exited = wait_until([&] { return ::waitpid(pid, &status, WNOHANG) == pid; }, 10s);
  const double took = seconds_since(t0);
  if (!exited) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
  }
  std::printf("[ measure  ] SIGTERM with slow clients, an unread stream and a long iteration: exited after %.3f s\n", took);
  // The one bound is the wait itself: the stop waits 1.5 s and then abandons running work,
  // while without that rule the slow clients alone hold the server 20 s and the iteration
  // longer. (No tighter timing assertion: the figure above is printed, not tested.)
  ASSERT_TRUE(exited) << "serve did not stop within 10 s of SIGTERM";
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  std::error_code ec;
  std::filesystem::remove_all(maps, ec);
}

}  // namespace hexplan::test
