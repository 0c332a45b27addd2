// Whole requests, head first, through the server's connection loop: the bytes are sent on
// one end of a socket pair and the server serves the other end (pipelined requests,
// framing, the pre-routing guard, every route). The server is bound, never run; its
// answers are read and dropped by a thread so that no write blocks.
#include "fuzz_common.h"
#include "http/server.h"

#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>
#include <thread>

using namespace hexplan;

namespace {
http::Server& server() {
  static http::Server* s = [] {
    http::ServerConfig cfg;
    cfg.port = 0;
    const auto dir = std::filesystem::temp_directory_path() / ("hexplan-fuzz-serve-" + std::to_string(::getpid()));
    cfg.maps_dir = dir / "maps";
    cfg.web_dir = dir / "web";
    cfg.limits.request_deadline = std::chrono::milliseconds(200);
    cfg.limits.linger_time = std::chrono::milliseconds(50);
    cfg.limits.max_time_s = 1;       // runs the fuzzer starts end within a second
    cfg.limits.max_nodes = 20000;
    auto* srv = new http::Server(cfg);
    srv->bind();
    return srv;
  }();
  return *s;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  http::Server& srv = server();
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0) return 0;
  std::thread client([fd = fds[0], data, size] {
    std::size_t off = 0;
    while (off < size) {
      const ssize_t n = ::send(fd, data + off, size - off, MSG_NOSIGNAL);
      if (n <= 0) break;
      off += static_cast<std::size_t>(n);
    }
    ::shutdown(fd, SHUT_WR);
    char buf[65536];
    while (::recv(fd, buf, sizeof buf, 0) > 0) {
    }
    ::close(fd);
  });
  srv.serve_connection(fds[1]);  // closes fds[1]
  client.join();
  return 0;
}
