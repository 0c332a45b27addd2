#include "http/connection.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

namespace hexplan::http {

namespace {

thread_local Connection* tls_connection = nullptr;

// Waits up to `ms` for `events` on fd; >0 ready, 0 timeout, <0 error (EINTR retried).
int wait_fd(int fd, short events, long ms) {
  pollfd p{fd, events, 0};
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
  while (true) {
    const long left = static_cast<long>(
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count());
    const int r = ::poll(&p, 1, static_cast<int>(left > 0 ? left : 0));
    if (r < 0 && errno == EINTR) continue;
    if (r > 0 && (p.revents & (POLLERR | POLLNVAL))) return -1;
    return r;
  }
}

long to_ms(time_t sec, time_t usec) { return static_cast<long>(sec) * 1000 + static_cast<long>(usec) / 1000; }

void address_of(const sockaddr_storage& addr, std::string& ip, int& port) {
  char buf[INET6_ADDRSTRLEN] = {0};
  if (addr.ss_family == AF_INET) {
    const auto* a = reinterpret_cast<const sockaddr_in*>(&addr);
    ::inet_ntop(AF_INET, &a->sin_addr, buf, sizeof buf);
    port = ntohs(a->sin_port);
  } else if (addr.ss_family == AF_INET6) {
    const auto* a = reinterpret_cast<const sockaddr_in6*>(&addr);
    ::inet_ntop(AF_INET6, &a->sin6_addr, buf, sizeof buf);
    port = ntohs(a->sin6_port);
  }
  ip = buf;
}

// A buffered socket stream with poll-based timeouts (what httplib's SocketStream does).
// The read buffer lives as long as the connection: bytes of a pipelined next request
// stay in it between requests.
class ConnStream final : public httplib::Stream {
public:
  ConnStream(int fd, long read_ms, long write_ms) : fd_(fd), read_ms_(read_ms), write_ms_(write_ms) {}

  bool buffered() const { return off_ < len_; }
  // Bytes the next request may read (see HardenedServer::set_request_byte_limit).
  void set_budget(std::size_t bytes) { budget_ = bytes; }
  bool is_readable() const override { return buffered() || wait_fd(fd_, POLLIN, read_ms_) > 0; }
  bool is_writable() const override { return wait_fd(fd_, POLLOUT, write_ms_) > 0; }

  ssize_t read(char* ptr, size_t size) override {
    if (budget_ == 0) return -1;
    size = std::min(size, budget_);
    const ssize_t n = read_some(ptr, size);
    if (n > 0) budget_ -= static_cast<size_t>(n);
    return n;
  }

  ssize_t write(const char* ptr, size_t size) override {
    if (!is_writable()) return -1;
    while (true) {
      const ssize_t n = ::send(fd_, ptr, size, MSG_NOSIGNAL);
      if (n < 0 && errno == EINTR) continue;
      return n;
    }
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    sockaddr_storage addr{};
    socklen_t len = sizeof addr;
    if (::getpeername(fd_, reinterpret_cast<sockaddr*>(&addr), &len) == 0) address_of(addr, ip, port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    sockaddr_storage addr{};
    socklen_t len = sizeof addr;
    if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &len) == 0) address_of(addr, ip, port);
  }
  socket_t socket() const override { return fd_; }

private:
  ssize_t read_some(char* ptr, size_t size) {
    if (buffered()) return take(ptr, size);
    if (!is_readable()) return -1;
    if (size >= sizeof buf_) return recv_retry(ptr, size);
    const ssize_t n = recv_retry(buf_, sizeof buf_);
    if (n <= 0) return n;
    off_ = 0;
    len_ = static_cast<size_t>(n);
    return take(ptr, size);
  }
  ssize_t take(char* ptr, size_t size) {
    const size_t n = std::min(size, len_ - off_);
    std::memcpy(ptr, buf_ + off_, n);
    off_ += n;
    return static_cast<ssize_t>(n);
  }
  ssize_t recv_retry(char* ptr, size_t size) {
    while (true) {
      const ssize_t n = ::recv(fd_, ptr, size, 0);
      if (n < 0 && errno == EINTR) continue;
      return n;
    }
  }

  int fd_;
  long read_ms_, write_ms_;
  size_t budget_ = static_cast<size_t>(-1);
  char buf_[4096];
  size_t off_ = 0, len_ = 0;
};

}  // namespace

bool Connection::peer_gone() const {
  if (fd < 0) return true;
  pollfd p{fd, POLLRDHUP, 0};
  const int r = ::poll(&p, 1, 0);
  return r > 0 && (p.revents & (POLLRDHUP | POLLHUP | POLLERR | POLLNVAL));
}

Connection* current_connection() { return tls_connection; }

void close_after_response(httplib::Response& res) {
  if (tls_connection) tls_connection->close_after = true;
  res.set_header("Connection", "close");
}

namespace {

// httplib compresses JSON with brotli whenever the client accepts it (every browser does),
// at its fixed top quality: 17 s for the 4 MB of a 100,000-point random field, against
// 0.6 s with gzip. So a request that accepts gzip is answered with gzip, and one that
// accepts only brotli without compression.
void gzip_not_brotli(httplib::Request& req) {
  auto it = req.headers.find("Accept-Encoding");
  if (it == req.headers.end()) return;
  if (it->second.find("gzip") != std::string::npos) it->second = "gzip";
  else if (it->second.find("br") != std::string::npos) req.headers.erase(it);
}

}  // namespace

bool HardenedServer::process_and_close_socket(socket_t sock) {
  Connection conn;
  conn.fd = sock;
  tls_connection = &conn;
  try {
    ConnStream strm(sock, to_ms(read_timeout_sec_, read_timeout_usec_), to_ms(write_timeout_sec_, write_timeout_usec_));
    const long keep_alive_ms = static_cast<long>(keep_alive_timeout_sec_) * 1000;
    for (size_t count = keep_alive_max_count_; count > 0; --count) {
      // Wait for the next request in short slices so that a stop is noticed at once.
      bool ready = strm.buffered();
      for (long waited = 0; !ready && waited < keep_alive_ms && !stopping_; waited += 50) {
        const int r = wait_fd(sock, POLLIN, 50);
        if (r < 0) break;
        ready = r > 0;
      }
      if (!ready || stopping_ || svr_sock_ == INVALID_SOCKET) break;
      bool connection_closed = false;
      conn.close_after = false;
      strm.set_budget(request_byte_limit_);
      // httplib cuts every response to the request's Range, error bodies included (a
      // multi-range request even gets a multipart error): ranges stay only where the
      // filter allows them; the pre-routing guard answers the others 416, whole.
      const bool ok = process_request(strm, count == 1 || stopping_, connection_closed, [this](httplib::Request& req) {
        if (!req.ranges.empty() && !(range_filter_ && req.ranges.size() == 1 && range_filter_(req))) req.ranges.clear();
        gzip_not_brotli(req);
      });
      if (!ok || connection_closed || conn.close_after) break;
    }
  } catch (...) {
    // Never let an exception reach the thread pool (it would end the process).
  }
  tls_connection = nullptr;
  ::shutdown(sock, SHUT_RDWR);
  ::close(sock);
  return true;
}

}  // namespace hexplan::http
