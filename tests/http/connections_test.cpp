// Idle and slow connections hold no worker (issue 21 item 2): one event loop reads every
// request's head and body and hands workers complete requests only, so /api/health is
// answered while a thousand connections sit idle or trickle their heads; and past the
// connection limit the oldest idle connections are closed first, then the requests that
// began the earliest. Bounded by counts; the only times are generous liveness bounds (a
// server that cannot answer fails them after a few seconds instead of hanging).
#include "http_test_util.h"

#include <netinet/in.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <fstream>

namespace hexplan::test {

namespace {

namespace fs = std::filesystem;

// A server whose connection counts the test can read (TestServer hides its http::Server).
class LoopServer {
public:
  explicit LoopServer(http::Limits limits) {
    static std::atomic<int> counter{0};
    temp_ = fs::temp_directory_path() / ("hexplan-conn-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::remove_all(temp_);
    fs::create_directories(temp_ / "web");
    std::ofstream(temp_ / "web" / "index.html") << "<!doctype html>\n";
    http::ServerConfig cfg;
    cfg.port = 0;
    cfg.maps_dir = temp_ / "maps";
    cfg.web_dir = temp_ / "web";
    cfg.limits = std::move(limits);
    server_ = std::make_unique<http::Server>(cfg);
    port_ = server_->bind();
    thread_ = std::thread([this] { server_->run(); });
    // The loop starts when run() starts listening.
    if (!wait_until([&] { return server_->connection_counts().limit > 0; }, 5s)) ADD_FAILURE() << "the loop did not start";
  }
  ~LoopServer() {
    server_->stop();
    thread_.join();
    std::error_code ec;
    fs::remove_all(temp_, ec);
  }
  int port() const { return port_; }
  http::ConnectionCounts counts() const { return server_->connection_counts(); }

private:
  fs::path temp_;
  std::unique_ptr<http::Server> server_;
  std::thread thread_;
  int port_ = 0;
};

// Limits under which the server closes nothing on its own while a test runs.
http::Limits patient_limits() {
  http::Limits limits;
  limits.keep_alive_timeout = 60s;
  limits.read_timeout = 60s;
  limits.request_deadline = 60s;
  return limits;
}

// Enough descriptors for `n` client ends and `n` server ends in this one process.
bool enough_descriptors(std::size_t n) {
  rlimit rl{};
  if (::getrlimit(RLIMIT_NOFILE, &rl) != 0) return false;
  if (rl.rlim_cur < rl.rlim_max) {
    rl.rlim_cur = rl.rlim_max;
    ::setrlimit(RLIMIT_NOFILE, &rl);
    ::getrlimit(RLIMIT_NOFILE, &rl);
  }
  return rl.rlim_cur == RLIM_INFINITY || rl.rlim_cur >= 2 * n + 600;
}

// The server has closed (or reset) fd: a read sees EOF or an error at once.
bool closed_by_server(int fd) {
  pollfd p{fd, POLLIN, 0};
  if (::poll(&p, 1, 0) <= 0) return false;
  char c;
  return ::recv(fd, &c, 1, MSG_PEEK | MSG_DONTWAIT) <= 0;
}

// GET /api/health on a new connection; the status, or 0 when no whole answer came within
// `limit` (a liveness bound: an answer is expected in milliseconds).
int health(int port, std::chrono::milliseconds limit = 5000ms) {
  const int fd = connect_raw(port);
  if (fd < 0) return 0;
  send_raw(fd, "GET /api/health HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
  std::string reply;
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    char buf[4096];
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) break;
    reply.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  if (reply.rfind("HTTP/1.1 ", 0) != 0 || reply.find("\"status\"") == std::string::npos) return 0;
  return std::stoi(reply.substr(9, 3));
}

struct Fds {
  std::vector<int> fds;
  ~Fds() {
    for (int fd : fds)
      if (fd >= 0) ::close(fd);
  }
};

// How many of `fds` the server has closed.
int count_closed(const std::vector<int>& fds) {
  int n = 0;
  for (int fd : fds) n += closed_by_server(fd);
  return n;
}

}  // namespace

// 1000 connections that send nothing: before, each held one of the 48 workers for its
// 2 s keep-alive wait, and a health request queued behind them for ~40 s.
TEST(HttpConnections, HealthIsAnsweredWhileAThousandIdleConnectionsStayOpen) {
  constexpr std::size_t kIdle = 1000;
  if (!enough_descriptors(kIdle)) GTEST_SKIP() << "RLIMIT_NOFILE is too low for " << kIdle << " connections";
  LoopServer server(patient_limits());
  Fds idle;
  for (std::size_t i = 0; i < kIdle; ++i) {
    idle.fds.push_back(connect_raw(server.port()));
    ASSERT_GE(idle.fds.back(), 0) << "connection " << i;
  }
  ASSERT_TRUE(wait_until([&] { return server.counts().idle >= kIdle; }, 20s))
      << "the server holds " << server.counts().idle << " idle connections";
  for (int round = 0; round < 5; ++round) EXPECT_EQ(health(server.port()), 200) << "round " << round;
  EXPECT_EQ(count_closed(idle.fds), 0) << "the server keeps idle connections below its limit";
  EXPECT_GE(server.counts().idle, kIdle);
  EXPECT_EQ(server.counts().evicted, 0u);
}

// 1000 connections that each send one byte of a request head every 100 ms (a head that
// never ends): before, each held a worker until its request deadline.
TEST(HttpConnections, HealthIsAnsweredWhileAThousandConnectionsTrickleTheirHeads) {
  constexpr std::size_t kSlow = 1000;
  if (!enough_descriptors(kSlow)) GTEST_SKIP() << "RLIMIT_NOFILE is too low for " << kSlow << " connections";
  LoopServer server(patient_limits());
  Fds slow;
  for (std::size_t i = 0; i < kSlow; ++i) {
    slow.fds.push_back(connect_raw(server.port()));
    ASSERT_GE(slow.fds.back(), 0) << "connection " << i;
  }
  std::atomic<bool> stop{false};
  std::atomic<int> send_failures{0};
  std::thread trickle([&] {
    const std::string head = "GET /api/health HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: ";
    for (std::size_t k = 0; !stop && k < 600; ++k) {  // at most 60 s
      for (int fd : slow.fds)
        if (::send(fd, k < head.size() ? &head[k] : "a", 1, MSG_NOSIGNAL | MSG_DONTWAIT) != 1) ++send_failures;
      std::this_thread::sleep_for(100ms);
    }
  });
  const bool reading = wait_until([&] { return server.counts().reading >= kSlow; }, 20s);
  int statuses[5] = {0};
  if (reading)
    for (int& s : statuses) s = health(server.port());
  const int closed = count_closed(slow.fds);
  const http::ConnectionCounts counts = server.counts();
  stop = true;
  trickle.join();
  ASSERT_TRUE(reading) << "the server reads " << counts.reading << " trickling requests";
  for (int s : statuses) EXPECT_EQ(s, 200);
  EXPECT_EQ(closed, 0) << "no trickling connection was closed before its deadline";
  EXPECT_EQ(send_failures, 0);
  EXPECT_GE(counts.reading, kSlow) << "every trickling request is still being read, none by a worker";
}

// Past the limit (50 here) a new connection closes the connection idle the longest; when
// no connection is idle, the request that began the earliest.
TEST(HttpConnections, PastTheLimitTheOldestIdleConnectionsCloseFirst) {
  http::Limits limits = patient_limits();
  limits.max_connections = 50;
  LoopServer server(limits);
  ASSERT_EQ(server.counts().limit, 50u);
  const auto connect_one = [&](Fds& into) {
    into.fds.push_back(connect_raw(server.port()));
    ASSERT_GE(into.fds.back(), 0);
  };
  // 20 requests in progress (a request line, no end of head), each read before the next.
  Fds partial;
  for (std::size_t i = 0; i < 20; ++i) {
    connect_one(partial);
    ASSERT_TRUE(send_raw(partial.fds.back(), "GET /api/health HTTP/1.1\r\n"));
    ASSERT_TRUE(wait_until([&] { return server.counts().reading == i + 1; }, 10s)) << "partial " << i;
  }
  // 30 idle connections, each taken in before the next: 50 in all, the limit.
  Fds idle;
  for (std::size_t i = 0; i < 30; ++i) {
    connect_one(idle);
    ASSERT_TRUE(wait_until([&] { return server.counts().idle == i + 1; }, 10s)) << "idle " << i;
  }
  // 10 more: each closes the oldest idle one, idle[0] to idle[9]; the requests in progress stay.
  Fds fresh;
  for (std::size_t i = 0; i < 10; ++i) {
    connect_one(fresh);
    ASSERT_TRUE(wait_until([&] { return server.counts().evicted == i + 1 && server.counts().idle == 30; }, 10s))
        << "fresh " << i << ": evicted " << server.counts().evicted;
  }
  for (std::size_t i = 0; i < idle.fds.size(); ++i) {
    if (i < 10) EXPECT_TRUE(wait_until([&] { return closed_by_server(idle.fds[i]); }, 5s)) << "idle " << i << " was the oldest";
    else EXPECT_FALSE(closed_by_server(idle.fds[i])) << "idle " << i;
  }
  EXPECT_EQ(count_closed(partial.fds), 0) << "idle connections go before requests in progress";
  EXPECT_EQ(count_closed(fresh.fds), 0);

  // Every open connection starts a request: none is idle. A new connection now closes the
  // request that began the earliest (partial[0]); it is then the only idle connection, so
  // the next new one closes it, and so on: of 5 new ones, the first 4 are closed.
  std::vector<int> still_open;
  for (std::size_t i = 10; i < idle.fds.size(); ++i) still_open.push_back(idle.fds[i]);
  for (int fd : fresh.fds) still_open.push_back(fd);
  for (int fd : still_open) ASSERT_TRUE(send_raw(fd, "GET /api/health HTTP/1.1\r\n"));
  ASSERT_TRUE(wait_until([&] { return server.counts().reading == 50 && server.counts().idle == 0; }, 10s));
  Fds late;
  for (std::size_t i = 0; i < 5; ++i) {
    connect_one(late);
    ASSERT_TRUE(wait_until([&] { return server.counts().evicted == 10 + i + 1 && server.counts().idle == 1; }, 10s))
        << "late " << i << ": evicted " << server.counts().evicted;
  }
  EXPECT_TRUE(wait_until([&] { return closed_by_server(partial.fds[0]); }, 5s)) << "the earliest request in progress";
  for (std::size_t i = 1; i < partial.fds.size(); ++i) EXPECT_FALSE(closed_by_server(partial.fds[i])) << "partial " << i;
  for (std::size_t i = 0; i < 4; ++i)
    EXPECT_TRUE(wait_until([&] { return closed_by_server(late.fds[i]); }, 5s)) << "late " << i << " was the only idle one";
  EXPECT_FALSE(closed_by_server(late.fds[4]));
  EXPECT_EQ(count_closed(still_open), 0);
  EXPECT_EQ(server.counts().refused, 0u);
}

// A body that arrives in pieces is read by the loop (no worker is busy meanwhile), then
// answered; the keep-alive connection goes back to the loop and serves a second request.
TEST(HttpConnections, ABodyInPiecesHoldsNoWorkerAndTheConnectionIsKeptAlive) {
  LoopServer server(patient_limits());
  const int fd = connect_raw(server.port());
  ASSERT_GE(fd, 0);
  const std::string body = small_map().dump();
  ASSERT_TRUE(send_raw(fd, "PUT /api/maps/in-pieces HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                           "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body.substr(0, 10)));
  ASSERT_TRUE(wait_until([&] { return server.counts().reading == 1; }, 10s));
  const http::ConnectionCounts mid = server.counts();
  EXPECT_EQ(mid.busy, 0u) << "a request still arriving holds no worker";
  ASSERT_TRUE(send_raw(fd, body.substr(10, 20)));
  ASSERT_TRUE(send_raw(fd, body.substr(30) + "GET /api/health HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n"));
  std::string got;
  const auto end = std::chrono::steady_clock::now() + 5s;
  while (std::chrono::steady_clock::now() < end) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    char buf[4096];
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) break;
    got.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  EXPECT_EQ(got.rfind("HTTP/1.1 201 ", 0), 0u) << got;
  const std::size_t second = got.find("HTTP/1.1 200 ");
  EXPECT_NE(second, std::string::npos) << "the pipelined health request on the same connection: " << got;
  EXPECT_EQ(got.find("HTTP/1.1 ", 1), second) << "two answers, in order";
  EXPECT_EQ(get(server.port(), "/api/maps/in-pieces").status, 200);
}

// serve_connection (the fuzz target's way in) waits for whole requests with the same
// scanner on the calling thread: pipelined requests, a body split from its head, and a
// half-closed client whose last request is still answered.
TEST(HttpConnections, ServeConnectionOnTheCallingThreadAnswersWholeRequests) {
  const fs::path temp = fs::temp_directory_path() / ("hexplan-conn-sync-" + std::to_string(::getpid()));
  http::ServerConfig cfg;
  cfg.port = 0;
  cfg.maps_dir = temp / "maps";
  cfg.web_dir = temp / "web";
  cfg.limits = patient_limits();
  http::Server server(cfg);
  server.bind();
  int fds[2];
  ASSERT_EQ(::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds), 0);
  std::string got;
  std::thread client([&, fd = fds[0]] {
    const std::string body = "{}";
    send_raw(fd, "GET /api/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\nPUT /api/maps/sync HTTP/1.1\r\nHost: 127.0.0.1\r\n"
                 "Content-Type: application/json\r\nContent-Length: 2\r\n\r\n");
    std::this_thread::sleep_for(50ms);  // the body comes in its own segment
    send_raw(fd, body + "GET /api/methods HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
    ::shutdown(fd, SHUT_WR);
    char buf[4096];
    while (true) {
      pollfd p{fd, POLLIN, 0};
      if (::poll(&p, 1, 5000) <= 0) break;  // liveness bound
      const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
      if (n <= 0) break;
      got.append(buf, static_cast<std::size_t>(n));
    }
    ::close(fd);
  });
  server.serve_connection(fds[1]);  // returns once the client has closed
  client.join();
  int answers = 0;
  for (std::size_t at = got.find("HTTP/1.1 "); at != std::string::npos; at = got.find("HTTP/1.1 ", at + 1)) ++answers;
  EXPECT_EQ(answers, 3) << got;
  EXPECT_EQ(got.rfind("HTTP/1.1 200 ", 0), 0u) << got;
  EXPECT_NE(got.find("HTTP/1.1 201 "), std::string::npos) << got;
  std::error_code ec;
  fs::remove_all(temp, ec);
}

// A client that asks for "100 Continue" gets exactly one (the loop sends it before the
// body, the worker's copy is dropped) and then its answer (an empty map is a valid map).
TEST(HttpConnections, AnExpectContinueRequestGetsOneContinueThenItsAnswer) {
  LoopServer server(patient_limits());
  const int fd = connect_raw(server.port());
  ASSERT_GE(fd, 0);
  ASSERT_TRUE(send_raw(fd, "PUT /api/maps/expect-test HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                           "Expect: 100-continue\r\nConnection: close\r\nContent-Length: 2\r\n\r\n"));
  std::string got;
  const auto read_until = [&](const std::function<bool()>& done) {
    const auto end = std::chrono::steady_clock::now() + 5s;
    while (!done() && std::chrono::steady_clock::now() < end) {
      pollfd p{fd, POLLIN, 0};
      if (::poll(&p, 1, 50) <= 0) continue;
      char buf[4096];
      const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
      if (n <= 0) return;
      got.append(buf, static_cast<std::size_t>(n));
    }
  };
  read_until([&] { return got.find("\r\n\r\n") != std::string::npos; });
  ASSERT_EQ(got, "HTTP/1.1 100 Continue\r\n\r\n");
  ASSERT_TRUE(send_raw(fd, "{}"));
  read_until([] { return false; });  // to the close
  ::close(fd);
  EXPECT_EQ(got.find("100 Continue", 10), std::string::npos) << got;
  EXPECT_NE(got.find("\r\n\r\nHTTP/1.1 201 "), std::string::npos) << "the map is saved: " << got;
}

}  // namespace hexplan::test
