#include "http/connection.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <memory>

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

// The stream a worker serves one request from: the bytes the loop read for it (Conn::in),
// then, if httplib asks for more, what Conn::feed says: the socket (with poll-based
// timeouts, as httplib's SocketStream), a failed read, or the end of the stream. Bytes
// read past the request stay in Conn::in for the next one (pipelining).
//
// Every wait is cut into 50 ms slices that give up once the server is stopping, and reads
// also give up at the request's deadline (HardenedServer::set_request_deadline), so a
// request the loop handed over before it was complete (a form httplib judges itself)
// holds a worker for a bounded time only and never delays a stop.
class ConnStream final : public httplib::Stream {
public:
  ConnStream(Conn& c, long read_ms, long write_ms, const std::atomic<bool>& stopping)
      : c_(c), read_ms_(read_ms), write_ms_(write_ms), stopping_(stopping) {}

  bool buffered() const { return c_.consumed < c_.in.size(); }
  // Bytes the next request may read (see HardenedServer::set_request_byte_limit).
  void set_budget(std::size_t bytes) { budget_ = bytes; }
  // Reads fail after this point (the whole request: line, headers and body).
  void set_deadline(Clock::time_point t) { deadline_ = t; }
  // The loop has answered "100 Continue" already: drop httplib's own.
  void drop_continue(bool on) { drop_continue_ = on; }
  bool is_readable() const override {
    return buffered() || (c_.feed == Conn::Feed::Socket && wait_sliced(POLLIN, read_ms_, deadline_) > 0);
  }
  bool is_writable() const override { return wait_sliced(POLLOUT, write_ms_, Clock::time_point::max()) > 0; }

  ssize_t read(char* ptr, size_t size) override {
    if (budget_ == 0) return -1;
    size = std::min(size, budget_);
    const ssize_t n = read_some(ptr, size);
    if (n > 0) budget_ -= static_cast<size_t>(n);
    return n;
  }

  ssize_t write(const char* ptr, size_t size) override {
    static const char kContinue[] = "HTTP/1.1 100 Continue\r\n\r\n";
    if (drop_continue_ && size == sizeof kContinue - 1 && std::memcmp(ptr, kContinue, size) == 0) {
      drop_continue_ = false;
      return static_cast<ssize_t>(size);
    }
    if (!is_writable()) return -1;
    while (true) {
      const ssize_t n = ::send(c_.fd, ptr, size, MSG_NOSIGNAL);
      if (n < 0 && errno == EINTR) continue;
      return n;
    }
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    sockaddr_storage addr{};
    socklen_t len = sizeof addr;
    if (::getpeername(c_.fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0) address_of(addr, ip, port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    sockaddr_storage addr{};
    socklen_t len = sizeof addr;
    if (::getsockname(c_.fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0) address_of(addr, ip, port);
  }
  socket_t socket() const override { return c_.fd; }

private:
  // Up to `ms` (and not past `until`) in slices, giving up when the server stops.
  int wait_sliced(short events, long ms, Clock::time_point until) const {
    const auto end = std::min(until, Clock::now() + std::chrono::milliseconds(ms));
    while (!stopping_) {
      const long left = static_cast<long>(std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now()).count());
      if (left <= 0) return 0;
      const int r = wait_fd(c_.fd, events, std::min(left, 50L));
      if (r != 0) return r;
    }
    return 0;
  }

  ssize_t read_some(char* ptr, size_t size) {
    if (!buffered()) {
      if (c_.feed == Conn::Feed::Starved) return -1;
      if (c_.feed == Conn::Feed::Eof) return 0;
      if (!is_readable()) return -1;
      char buf[16384];
      ssize_t n;
      do n = ::recv(c_.fd, buf, sizeof buf, 0);
      while (n < 0 && errno == EINTR);
      if (n <= 0) return n;
      c_.in.append(buf, static_cast<size_t>(n));
    }
    const size_t n = std::min(size, c_.in.size() - c_.consumed);
    std::memcpy(ptr, c_.in.data() + c_.consumed, n);
    c_.consumed += n;
    return static_cast<ssize_t>(n);
  }

  Conn& c_;
  long read_ms_, write_ms_;
  const std::atomic<bool>& stopping_;
  Clock::time_point deadline_ = Clock::time_point::max();
  size_t budget_ = static_cast<size_t>(-1);
  bool drop_continue_ = false;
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

// httplib's accept loop hands each accepted socket to its task queue. This one runs the
// task (process_and_close_socket) at once on the accept thread, which gives the socket
// to the event loop; the loop's workers are the real pool. httplib creates the queue when
// it starts listening and shuts it down when the listener closes.
class LoopQueue final : public httplib::TaskQueue {
public:
  explicit LoopQueue(HardenedServer& s) : s_(s) { s_.start_loop(); }
  void enqueue(std::function<void()> fn) override { fn(); }
  void shutdown() override { s_.stop_loop(); }

private:
  HardenedServer& s_;
};

HardenedServer::HardenedServer() {
  new_task_queue = [this] { return new LoopQueue(*this); };
}

HardenedServer::~HardenedServer() { stop_loop(); }

void HardenedServer::begin_stop() {
  stopping_ = true;
  std::lock_guard<std::mutex> lock(loop_mu_);
  if (loop_) loop_->wake();
}

void HardenedServer::start_loop() {
  ConnectionLoop::Settings st;
  st.workers = workers_;
  st.max_connections = max_connections_;
  st.head_limit = head_byte_limit_;
  st.body_limit = payload_max_length_;
  st.keep_alive = keep_alive_;
  st.read_timeout = read_idle_;
  st.deadline = request_deadline_;
  st.linger_bytes = linger_bytes_;
  st.linger_time = linger_time_;
  st.requests_per_connection = keep_alive_max_count_;
  st.refuses_body = refuses_body_;
  auto loop = std::make_unique<ConnectionLoop>(*this, st);
  std::lock_guard<std::mutex> lock(loop_mu_);
  loop_ = std::move(loop);
}

void HardenedServer::stop_loop() {
  std::unique_ptr<ConnectionLoop> loop;
  {
    std::lock_guard<std::mutex> lock(loop_mu_);
    if (!loop_) return;
    loop_->stop();  // under the lock: counts() and wake() never see it half gone
    loop = std::move(loop_);
  }
}

ConnectionCounts HardenedServer::connection_counts() const {
  std::lock_guard<std::mutex> lock(loop_mu_);
  return loop_ ? loop_->counts() : ConnectionCounts{};
}

bool HardenedServer::process_and_close_socket(socket_t sock) {
  // Called on the accept thread, which made loop_ (start_loop) and is the only one to
  // end it (stop_loop), so no lock is needed to read it here.
  if (loop_) loop_->adopt(sock);
  else serve_blocking(sock);
  return true;
}

After HardenedServer::serve_request(Conn& c) {
  Connection conn;
  conn.fd = c.fd;
  tls_connection = &conn;
  After after = After::Close;
  try {
    ConnStream strm(c, to_ms(read_timeout_sec_, read_timeout_usec_), to_ms(write_timeout_sec_, write_timeout_usec_),
                    stopping_);
    strm.set_budget(request_byte_limit_);
    // The whole request (line, headers, body) must arrive within the deadline from its
    // first byte (c.since); this binds only the reads of a request handed over before it
    // was complete. (Only reads see it: a long response, e.g. an event stream, is not cut.)
    strm.set_deadline(c.since + request_deadline_);
    strm.drop_continue(c.continue_sent);
    bool connection_closed = false;
    conn.close_after = false;
    const bool last = c.requests_left <= 1 || stopping_;
    // httplib would cut every response to the request's Range, error bodies included
    // (a multi-range request even gets a multipart error): it never sees a range; the
    // static route serves one itself and answers the others 416, whole.
    const bool ok = process_request(strm, last, connection_closed, [](httplib::Request& req) {
      req.ranges.clear();
      gzip_not_brotli(req);
    });
    if (c.requests_left > 0) --c.requests_left;
    // Only a refused body lingers (a request that timed out or could not be parsed has
    // nothing the client waits to read).
    if (conn.close_after) after = After::Linger;
    else if (ok && !connection_closed && !last && c.feed == Conn::Feed::Socket && !stopping_ &&
             svr_sock_ != INVALID_SOCKET)
      after = After::KeepAlive;
  } catch (...) {
    // Never let an exception reach the thread pool (it would end the process).
  }
  tls_connection = nullptr;
  // What this request used goes; a pipelined next request stays.
  c.in.erase(0, c.consumed);
  c.consumed = 0;
  if (c.in.empty() && c.in.capacity() > (64u << 10)) std::string().swap(c.in);
  return after;
}

// The event loop's work done on the calling thread, one connection: wait for a complete
// request with the same scanner, limits and timeouts, serve it, and again.
void HardenedServer::serve_blocking(int sock) {
  Conn c(sock);
  c.requests_left = keep_alive_max_count_;
  After after = After::Close;
  while (!stopping_) {
    c.scan.reset();
    c.continue_sent = false;
    c.feed = Conn::Feed::Socket;
    const auto idle_since = Clock::now();
    c.since = idle_since;  // a pipelined request left in c.in starts now
    c.last_byte = idle_since;
    while (true) {  // until the request is ready to serve (break) or there is none (done)
      const auto now = Clock::now();
      if (!c.in.empty()) {
        const auto v = c.scan.scan(c.in, head_byte_limit_, payload_max_length_, refuses_body_);
        if (v == RequestScanner::Verdict::TooLarge) c.feed = Conn::Feed::Starved;
        if (v != RequestScanner::Verdict::NeedMore) break;
        if (c.scan.wants_continue(c.in) && !c.continue_sent) {
          static const char kContinue[] = "HTTP/1.1 100 Continue\r\n\r\n";
          ::send(sock, kContinue, sizeof kContinue - 1, MSG_NOSIGNAL);
          c.continue_sent = true;
        }
      }
      const auto until = c.in.empty() ? idle_since + keep_alive_
                                      : std::min(c.since + request_deadline_, c.last_byte + read_idle_);
      if (now >= until || stopping_) {
        if (c.in.empty() || !c.scan.has_request_line()) goto done;  // nothing to answer
        c.feed = Conn::Feed::Starved;
        break;
      }
      const long left = static_cast<long>(std::chrono::duration_cast<std::chrono::milliseconds>(until - now).count());
      const int r = wait_fd(sock, POLLIN, std::min(std::max(left, 1L), 50L));
      if (r < 0) goto done;
      if (r == 0) continue;
      char buf[16384];
      const ssize_t n = ::recv(sock, buf, sizeof buf, 0);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        if (c.in.empty()) goto done;
        c.feed = Conn::Feed::Eof;
        break;
      }
      if (c.in.empty()) c.since = Clock::now();
      c.last_byte = Clock::now();
      c.in.append(buf, static_cast<std::size_t>(n));
    }
    after = serve_request(c);
    if (after != After::KeepAlive) break;
  }
done:
  if (after == After::Linger && !stopping_) linger_close(sock);
  ::shutdown(sock, SHUT_RDWR);
  ::close(sock);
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
