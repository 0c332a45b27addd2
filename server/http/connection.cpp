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

using Clock = std::chrono::steady_clock;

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
//
// Every wait is cut into 50 ms slices that give up once the server is stopping, and reads
// also give up at the request's deadline (HardenedServer::set_request_deadline), so a
// slow client can hold a worker thread for a bounded time only and never delays a stop.
class ConnStream final : public httplib::Stream {
public:
  ConnStream(int fd, long read_ms, long write_ms, const std::atomic<bool>& stopping)
      : fd_(fd), read_ms_(read_ms), write_ms_(write_ms), stopping_(stopping) {}

  bool buffered() const { return off_ < len_; }
  // Bytes the next request may read (see HardenedServer::set_request_byte_limit).
  void set_budget(std::size_t bytes) { budget_ = bytes; }
  // Reads fail after this point (the whole request: line, headers and body).
  void set_deadline(Clock::time_point t) { deadline_ = t; }
  bool is_readable() const override { return buffered() || wait_sliced(POLLIN, read_ms_, deadline_) > 0; }
  bool is_writable() const override { return wait_sliced(POLLOUT, write_ms_, Clock::time_point::max()) > 0; }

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
  // Up to `ms` (and not past `until`) in slices, giving up when the server stops.
  int wait_sliced(short events, long ms, Clock::time_point until) const {
    const auto end = std::min(until, Clock::now() + std::chrono::milliseconds(ms));
    while (!stopping_) {
      const long left = static_cast<long>(std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now()).count());
      if (left <= 0) return 0;
      const int r = wait_fd(fd_, events, std::min(left, 50L));
      if (r != 0) return r;
    }
    return 0;
  }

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
  const std::atomic<bool>& stopping_;
  Clock::time_point deadline_ = Clock::time_point::max();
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

// A lingering close (as nginx does): after a response that refused a body unread, stop
// sending, then read and discard what the client still sends, bounded in bytes and time,
// so that the client reads the answer instead of a reset (closing a socket with unread
// bytes makes the kernel send RST, which can destroy the response in flight).
void HardenedServer::linger_close(int sock) const {
  ::shutdown(sock, SHUT_WR);
  char buf[16384];
  std::size_t drained = 0;
  const auto end = Clock::now() + linger_time_;
  while (drained < linger_bytes_ && !stopping_ && Clock::now() < end) {
    if (wait_fd(sock, POLLIN, 50) <= 0) continue;
    const ssize_t n = ::recv(sock, buf, sizeof buf, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // the client closed: everything it sent has been read
    drained += static_cast<std::size_t>(n);
  }
}

bool HardenedServer::process_and_close_socket(socket_t sock) {
  Connection conn;
  conn.fd = sock;
  tls_connection = &conn;
  bool linger = false;
  try {
    ConnStream strm(sock, to_ms(read_timeout_sec_, read_timeout_usec_), to_ms(write_timeout_sec_, write_timeout_usec_),
                    stopping_);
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
      // The whole request (line, headers, body) must arrive within the deadline from its
      // first byte: a client sending a byte a second cannot hold this thread for long.
      strm.set_deadline(Clock::now() + request_deadline_);
      // httplib would cut every response to the request's Range, error bodies included
      // (a multi-range request even gets a multipart error): it never sees a range; the
      // static route serves one itself and answers the others 416, whole.
      // (Only reads see the deadline: a long response, e.g. an event stream, is not cut.)
      const bool ok = process_request(strm, count == 1 || stopping_, connection_closed,
                                      [](httplib::Request& req) {
                                        req.ranges.clear();
                                        gzip_not_brotli(req);
                                      });
      // Only a refused body lingers (a request that timed out or could not be parsed has
      // nothing the client waits to read).
      linger = conn.close_after;
      if (!ok || connection_closed || conn.close_after) break;
    }
  } catch (...) {
    // Never let an exception reach the thread pool (it would end the process).
  }
  tls_connection = nullptr;
  if (linger) linger_close(sock);
  ::shutdown(sock, SHUT_RDWR);
  ::close(sock);
  return true;
}

void HardenedServer::widen_backlog(int backlog) {
  // httplib listens with a backlog of 5; listen() again on the bound socket raises it.
  if (svr_sock_ != INVALID_SOCKET) ::listen(svr_sock_, backlog);
}

void exclusive_socket_options(socket_t sock) {
  // httplib's default also sets SO_REUSEPORT, which lets a second server bind the same
  // port and split the connections with the first. SO_REUSEADDR alone allows a restart
  // while old connections are in TIME_WAIT but never two listeners.
  int yes = 1;
  ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
}

}  // namespace hexplan::http
