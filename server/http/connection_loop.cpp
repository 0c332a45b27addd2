#include "http/connection_loop.h"

#include "http/connection.h"

#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string_view>

// httplib 0.11's own header-field parser: exported by libcpp-httplib (the server calls it
// for every request) but not declared in its split header. The loop parses a complete
// head with it, so it sees the fields (names, trimmed and %-decoded values) exactly as
// the pre-routing guard will.
namespace httplib::detail {
bool read_headers(Stream& strm, Headers& headers);
}

namespace hexplan::http {

namespace {

constexpr std::size_t kHeaderLineMax = 8192;      // CPPHTTPLIB_HEADER_MAX_LENGTH
constexpr std::size_t kRequestLineMax = 8192;     // CPPHTTPLIB_REQUEST_URI_MAX_LENGTH
constexpr auto kTick = std::chrono::milliseconds(50);  // timers are checked this often
constexpr char kContinue[] = "HTTP/1.1 100 Continue\r\n\r\n";

// Whether httplib 0.11's parse_request_line would accept the line (with its "\r\n"):
// three space-separated words, a known method, HTTP/1.0 or HTTP/1.1, at most one '?'
// part. A line it refuses is answered 400 without reading further, so the loop hands it
// over at once; misjudging only costs a worker that reads the rest of the head itself.
bool plausible_request_line(const char* s, std::size_t len, std::string_view (&words)[3]) {
  if (len > kRequestLineMax) return true;  // httplib reads the head, then answers 414
  if (len < 2 || s[len - 2] != '\r' || std::memchr(s, '\0', len)) return false;
  std::string_view line(s, len - 2);
  std::size_t count = 0;
  for (std::size_t i = 0; i <= line.size();) {
    const std::size_t j = std::min(line.find(' ', i), line.size());
    std::string_view w = line.substr(i, j - i);
    while (!w.empty() && (w.front() == '\t')) w.remove_prefix(1);
    while (!w.empty() && (w.back() == '\t')) w.remove_suffix(1);
    if (!w.empty()) {
      if (count == 3) return false;
      words[count++] = w;
    }
    i = j + 1;
  }
  if (count != 3) return false;
  static const std::string_view methods[] = {"GET",     "HEAD",    "POST",  "PUT",   "DELETE",
                                             "CONNECT", "OPTIONS", "TRACE", "PATCH", "PRI"};
  if (std::find(std::begin(methods), std::end(methods), words[0]) == std::end(methods)) return false;
  return words[2] == "HTTP/1.1" || words[2] == "HTTP/1.0";
}

}  // namespace

RequestScanner::Verdict RequestScanner::scan(const std::string& in, std::size_t head_limit, std::size_t body_limit,
                                             const BodyCheck& refuses_body) {
  if (verdict_ != Verdict::NeedMore) return verdict_;
  if (head_end_ == 0) {
    const char* base = in.data();
    while (true) {
      const void* nl = pos_ < in.size() ? std::memchr(base + pos_, '\n', in.size() - pos_) : nullptr;
      if (!nl) {
        pos_ = in.size();
        if (in.size() > head_limit) return verdict_ = Verdict::TooLarge;
        return Verdict::NeedMore;
      }
      const std::size_t p = static_cast<std::size_t>(static_cast<const char*>(nl) - base);
      const std::size_t len = p + 1 - line_start_;
      pos_ = p + 1;
      if (p + 1 > head_limit) return verdict_ = Verdict::TooLarge;
      const bool crlf = len >= 2 && base[p - 1] == '\r';
      if (lines_ == 0) {
        std::string_view words[3];
        if (!plausible_request_line(base + line_start_, len, words)) return verdict_ = Verdict::ServeNow;
        takes_body_ = words[0] == "POST" || words[0] == "PUT" || words[0] == "PATCH";
        method_ = std::string(words[0]);
        target_ = std::string(words[1]);
        line1_end_ = p + 1;
      } else if (crlf && len == 2) {
        head_end_ = p + 1;
        ++lines_;
        break;
      } else if (crlf && len > kHeaderLineMax) {
        return verdict_ = Verdict::ServeNow;  // httplib fails the head here: 400
      }
      ++lines_;
      line_start_ = p + 1;
    }
    // The framing, from the fields as httplib parses them (see read_headers above).
    httplib::detail::BufferStream head;
    head.write(base + line1_end_, head_end_ - line1_end_);
    httplib::Headers fields;
    if (!httplib::detail::read_headers(head, fields)) return verdict_ = Verdict::ServeNow;
    const auto te = fields.find("Transfer-Encoding");
    if (takes_body_ && te == fields.end() && fields.count("Content-Length") == 1) {
      const std::string& v = fields.find("Content-Length")->second;
      if (!v.empty() && v.size() <= 18 &&
          std::all_of(v.begin(), v.end(), [](unsigned char ch) { return ch >= '0' && ch <= '9'; })) {
        const std::uint64_t n = std::stoull(v);
        if (n <= body_limit) body_ = static_cast<std::size_t>(n);
      }
    }
    if (body_ > 0 && refuses_body) {
      // A body the pre-routing guard refuses unread (wrong type, compressed, a foreign
      // Host...) is answered at its head, as before: waiting for it could wait forever.
      httplib::Request req;
      req.method = method_;
      req.target = target_;
      req.path = httplib::detail::decode_url(target_.substr(0, target_.find('?')), false);
      req.headers = std::move(fields);
      bool refused = true;
      try {
        refused = refuses_body(req);
      } catch (...) {
      }
      if (refused) body_ = 0;
      fields = std::move(req.headers);
    }
    const auto ex = fields.equal_range("Expect");
    expect_continue_ = ex.first != ex.second && ex.first->second == "100-continue";
  }
  if (in.size() >= head_end_ + body_) return verdict_ = Verdict::Complete;
  return Verdict::NeedMore;
}

// ---- the loop ----

ConnectionLoop::ConnectionLoop(HardenedServer& server, const Settings& settings)
    : server_(server), settings_(settings), scratch_(64u << 10) {
  // Each connection is a descriptor: raise the soft limit to the hard one, and keep
  // 256 descriptors for everything else (map and run files, the renderer, the listener).
  rlimit rl{};
  std::size_t fds = settings_.max_connections + 256;
  if (::getrlimit(RLIMIT_NOFILE, &rl) == 0) {
    if (rl.rlim_cur < rl.rlim_max) {
      rlimit up = rl;
      up.rlim_cur = rl.rlim_max;
      if (::setrlimit(RLIMIT_NOFILE, &up) == 0) rl = up;
    }
    if (rl.rlim_cur != RLIM_INFINITY) fds = static_cast<std::size_t>(rl.rlim_cur);
  }
  limit_ = std::max<std::size_t>(1, std::min(settings_.max_connections, fds > 512 ? fds - 256 : fds / 2));

  ep_ = ::epoll_create1(EPOLL_CLOEXEC);
  wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  epoll_event ev{};
  ev.events = EPOLLIN;
  ev.data.ptr = nullptr;  // the wake-up descriptor; connections carry their Conn*
  if (ep_ < 0 || wake_fd_ < 0 || ::epoll_ctl(ep_, EPOLL_CTL_ADD, wake_fd_, &ev) != 0) {
    if (ep_ >= 0) ::close(ep_);
    if (wake_fd_ >= 0) ::close(wake_fd_);
    throw std::runtime_error(std::string("cannot start the connection loop: ") + std::strerror(errno));
  }
  pool_ = std::make_unique<httplib::ThreadPool>(static_cast<std::size_t>(std::max(1, settings_.workers)));
  thread_ = std::thread([this] { run(); });
}

ConnectionLoop::~ConnectionLoop() {
  stop();
  ::close(ep_);
  ::close(wake_fd_);
}

void ConnectionLoop::adopt(int fd) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (!closing_) {
      incoming_.push_back(fd);
      wake();
      return;
    }
  }
  ::close(fd);
}

void ConnectionLoop::wake() {
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t n = ::write(wake_fd_, &one, sizeof one);
}

void ConnectionLoop::stop() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    closing_ = true;
  }
  quit_ = true;
  wake();
  if (thread_.joinable()) thread_.join();
  // Requests being served end (handlers see the stop); queued ones are closed unserved.
  if (pool_) {
    pool_->shutdown();
    pool_.reset();
  }
}

ConnectionCounts ConnectionLoop::counts() const {
  ConnectionCounts c;
  c.idle = n_idle_;
  c.reading = n_reading_;
  c.busy = n_busy_;
  c.lingering = n_lingering_;
  c.limit = limit_;
  c.evicted = evicted_;
  c.refused = refused_;
  return c;
}

// The loop. It guarantees:
//  - no worker waits for a client: a worker gets a connection only once its request is
//    complete in memory (or is a form httplib answers from what is there: a bad line, a
//    refused body, a head too large, a request past its deadline), so idle and slow
//    clients cost a descriptor and their buffered bytes, never a thread;
//  - every connection is bounded in time: an idle one is closed after the keep-alive
//    timeout, a request that is arriving after the read timeout without a byte or its
//    deadline from its first byte (within one 50 ms tick), a lingering close after its
//    time or bytes;
//  - in memory: a head at most the head limit, a body at most the body limit, and the
//    bodies buffered over all connections at most Settings::buffer_budget (past it a
//    body is read by its worker, as a stuck client's was before);
//  - in number: at most limit() connections; a new one past it first closes a lingering
//    one, else the one idle the longest, else the request that began the earliest; only
//    when every connection is on a worker is the new one closed instead;
//  - a stop (HardenedServer::begin_stop) closes every connection the loop holds at once.
void ConnectionLoop::run() {
  std::vector<epoll_event> events(256);
  auto next_sweep = Clock::now() + kTick;
  while (!quit_) {
    const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(next_sweep - Clock::now()).count();
    const int n = ::epoll_wait(ep_, events.data(), static_cast<int>(events.size()),
                               static_cast<int>(std::clamp<long long>(wait, 0, kTick.count())));
    for (int i = 0; i < n; ++i) {
      if (events[i].data.ptr == nullptr) {
        std::uint64_t count;
        [[maybe_unused]] const ssize_t r = ::read(wake_fd_, &count, sizeof count);
        continue;
      }
      on_event(static_cast<Conn*>(events[i].data.ptr), events[i].events);
    }
    std::vector<int> incoming;
    std::vector<std::pair<Conn*, After>> returned;
    {
      std::lock_guard<std::mutex> lock(mu_);
      incoming.swap(incoming_);
      returned.swap(returned_);
    }
    for (const auto& [c, after] : returned) resume(c, after);
    for (int fd : incoming) admit(fd);
    if (server_.stopping()) close_all();
    const auto now = Clock::now();
    if (now >= next_sweep) {
      sweep(now);
      next_sweep = now + kTick;
    }
  }
  close_all();
  std::vector<int> incoming;
  std::vector<std::pair<Conn*, After>> returned;
  {
    std::lock_guard<std::mutex> lock(mu_);  // closing_ is set: nothing more arrives
    incoming.swap(incoming_);
    returned.swap(returned_);
  }
  for (const auto& entry : returned) close_conn(entry.first);
  for (int fd : incoming) ::close(fd);
}

std::list<Conn*>* ConnectionLoop::list_of(Conn::State s) {
  switch (s) {
    case Conn::State::Idle: return &idle_;
    case Conn::State::Reading: return &reading_;
    case Conn::State::Lingering: return &lingering_;
    case Conn::State::Busy: return nullptr;
  }
  return nullptr;
}

static std::atomic<std::size_t>& count_of(Conn::State s, std::atomic<std::size_t>& idle, std::atomic<std::size_t>& reading,
                                   std::atomic<std::size_t>& busy, std::atomic<std::size_t>& lingering) {
  switch (s) {
    case Conn::State::Idle: return idle;
    case Conn::State::Reading: return reading;
    case Conn::State::Lingering: return lingering;
    case Conn::State::Busy: return busy;
  }
  return busy;
}

void ConnectionLoop::set_state(Conn* c, Conn::State s) {
  if (std::list<Conn*>* from = list_of(c->state)) from->erase(c->pos);
  --count_of(c->state, n_idle_, n_reading_, n_busy_, n_lingering_);
  c->state = s;
  if (std::list<Conn*>* to = list_of(s)) c->pos = to->insert(to->end(), c);
  ++count_of(s, n_idle_, n_reading_, n_busy_, n_lingering_);
}

void ConnectionLoop::close_conn(Conn* c) {
  if (std::list<Conn*>* from = list_of(c->state)) from->erase(c->pos);
  --count_of(c->state, n_idle_, n_reading_, n_busy_, n_lingering_);
  buffered_ -= c->reserved;
  ::shutdown(c->fd, SHUT_RDWR);
  ::close(c->fd);  // also leaves the epoll set
  --open_;
  delete c;
}

void ConnectionLoop::close_all() {
  for (std::list<Conn*>* l : {&idle_, &reading_, &lingering_})
    while (!l->empty()) close_conn(l->front());
}

bool ConnectionLoop::evict_one() {
  for (std::list<Conn*>* l : {&lingering_, &idle_, &reading_})
    if (!l->empty()) {
      close_conn(l->front());
      ++evicted_;
      return true;
    }
  return false;
}

void ConnectionLoop::admit(int fd) {
  if (server_.stopping()) {
    ::close(fd);
    return;
  }
  while (open_ >= limit_)
    if (!evict_one()) {
      ::close(fd);
      ++refused_;
      return;
    }
  Conn* c = new Conn(fd);
  c->requests_left = settings_.requests_per_connection;
  c->since = Clock::now();
  c->state = Conn::State::Busy;  // not listed yet
  ++n_busy_;
  ++open_;
  set_state(c, Conn::State::Idle);
  epoll_event ev{};
  ev.events = EPOLLIN | EPOLLRDHUP;
  ev.data.ptr = c;
  if (::epoll_ctl(ep_, EPOLL_CTL_ADD, fd, &ev) != 0) close_conn(c);
}

void ConnectionLoop::on_event(Conn* c, std::uint32_t /*events*/) {
  // Whatever epoll reports (data, a half close, an error), a read says which.
  if (c->state == Conn::State::Lingering) {
    // Drop what the client still sends; a few reads a turn, so one cannot starve the rest.
    for (int k = 0; k < 4; ++k) {
      const ssize_t n = ::recv(c->fd, scratch_.data(), std::min(scratch_.size(), c->linger_left), MSG_DONTWAIT);
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return;
      if (n <= 0 || (c->linger_left -= static_cast<std::size_t>(n)) == 0) {
        close_conn(c);
        return;
      }
    }
    return;
  }
  on_readable(c);
}

void ConnectionLoop::on_readable(Conn* c) {
  // Read no further than this request can reach, so the bytes of a pipelined next request
  // wait in the kernel, not in memory.
  std::size_t want = c->scan.head_done() ? c->scan.request_bytes() - c->in.size()
                                         : settings_.head_limit + 1 - std::min(c->in.size(), settings_.head_limit);
  want = std::clamp<std::size_t>(want, 1, scratch_.size());
  const ssize_t n = ::recv(c->fd, scratch_.data(), want, MSG_DONTWAIT);
  if (n < 0) {
    if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) close_conn(c);
    return;
  }
  if (n == 0) {
    // The client closed: nothing to answer on an idle connection; a partial request is
    // answered as httplib answers one that ends early (the client may still read).
    if (c->in.empty()) close_conn(c);
    else dispatch(c, Conn::Feed::Eof);
    return;
  }
  const auto now = Clock::now();
  if (c->state == Conn::State::Idle) {
    c->since = now;  // the request's first byte: its deadline runs from here
    set_state(c, Conn::State::Reading);
  }
  c->last_byte = now;
  c->in.append(scratch_.data(), static_cast<std::size_t>(n));
  advance(c);
}

void ConnectionLoop::advance(Conn* c) {
  switch (c->scan.scan(c->in, settings_.head_limit, settings_.body_limit, settings_.refuses_body)) {
    case RequestScanner::Verdict::NeedMore:
      if (c->scan.head_done() && c->reserved == 0 && c->scan.body_bytes() > 0) {
        if (buffered_ + c->scan.body_bytes() > settings_.buffer_budget) {
          dispatch(c, Conn::Feed::Socket);  // too many bodies in memory: its worker reads it
          return;
        }
        c->reserved = c->scan.body_bytes();
        buffered_ += c->reserved;
      }
      if (!c->continue_sent && c->scan.wants_continue(c->in)) {
        // What httplib would answer to the head before reading the body; the worker's
        // stream drops httplib's own copy (ConnStream::drop_continue).
        ::send(c->fd, kContinue, sizeof kContinue - 1, MSG_DONTWAIT | MSG_NOSIGNAL);
        c->continue_sent = true;
      }
      return;
    case RequestScanner::Verdict::Complete:
    case RequestScanner::Verdict::ServeNow: dispatch(c, Conn::Feed::Socket); return;
    case RequestScanner::Verdict::TooLarge: dispatch(c, Conn::Feed::Starved); return;
  }
}

void ConnectionLoop::dispatch(Conn* c, Conn::Feed feed) {
  ::epoll_ctl(ep_, EPOLL_CTL_DEL, c->fd, nullptr);
  buffered_ -= c->reserved;  // the worker pool bounds what its requests hold
  c->reserved = 0;
  c->feed = feed;
  set_state(c, Conn::State::Busy);
  pool_->enqueue([this, c] { serve(c); });
}

void ConnectionLoop::serve(Conn* c) {
  After after = After::Close;
  if (!server_.stopping()) after = server_.serve_request(*c);
  // The answer is out: end our side now so the client sees it end, then drop its rest.
  if (after == After::Linger) ::shutdown(c->fd, SHUT_WR);
  give_back(c, after);
}

void ConnectionLoop::give_back(Conn* c, After after) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (!closing_) {
      returned_.emplace_back(c, after);
      wake();
      return;
    }
  }
  // The loop has ended: close it here.
  --n_busy_;
  ::shutdown(c->fd, SHUT_RDWR);
  ::close(c->fd);
  delete c;
}

void ConnectionLoop::resume(Conn* c, After after) {
  const auto now = Clock::now();
  if (after == After::Close || server_.stopping()) {
    close_conn(c);
    return;
  }
  epoll_event ev{};
  ev.events = EPOLLIN | EPOLLRDHUP;
  ev.data.ptr = c;
  if (::epoll_ctl(ep_, EPOLL_CTL_ADD, c->fd, &ev) != 0) {
    close_conn(c);
    return;
  }
  c->since = now;
  if (after == After::Linger) {
    c->linger_left = std::max<std::size_t>(1, settings_.linger_bytes);
    set_state(c, Conn::State::Lingering);
    return;
  }
  c->scan.reset();
  c->continue_sent = false;
  c->feed = Conn::Feed::Socket;
  if (c->in.empty()) {
    set_state(c, Conn::State::Idle);
    return;
  }
  // A pipelined request already here: its deadline runs from now.
  c->last_byte = now;
  set_state(c, Conn::State::Reading);
  advance(c);
}

void ConnectionLoop::expire(Conn* c) {
  // Before its request line, httplib would close without an answer; after it, it answers
  // what it has (400) as its reads fail.
  if (!c->scan.has_request_line()) close_conn(c);
  else dispatch(c, Conn::Feed::Starved);
}

void ConnectionLoop::sweep(Clock::time_point now) {
  while (!idle_.empty() && now - idle_.front()->since >= settings_.keep_alive) close_conn(idle_.front());
  while (!lingering_.empty() && now - lingering_.front()->since >= settings_.linger_time) close_conn(lingering_.front());
  for (auto it = reading_.begin(); it != reading_.end();) {
    Conn* c = *it++;  // expire() takes c off the list
    if (now - c->since >= settings_.deadline || now - c->last_byte >= settings_.read_timeout) expire(c);
  }
}

}  // namespace hexplan::http
