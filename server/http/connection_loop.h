#pragma once
// The event loop under HardenedServer (connection.h): one thread that owns every accepted
// socket while it is idle or its request is still arriving, and a pool of workers that
// only ever see complete requests. Internal to server/http (connection.cpp, tests of the
// server go through HardenedServer).
#include <Eigen/Core>  // before httplib.h (its <resolv.h> defines _res)

#include <httplib.h>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace hexplan::http {

class HardenedServer;
using Clock = std::chrono::steady_clock;

// Finds where one request ends in the bytes read so far, by the rules httplib 0.11 reads
// it with (so the worker that parses it never waits for a byte): the request line ends at
// its '\n'; the head ends at the first later line that is exactly "\r\n" (httplib skips
// lines that do not end in CRLF and fails on a CRLF line past 8 KiB); the body is the
// Content-Length of a POST, PUT or PATCH with one valid Content-Length no larger than the
// body limit and no Transfer-Encoding. Every other framing (chunked, several or bad
// lengths, too large) is refused unread by the pre-routing guard, so the request is
// complete at its head. Incremental: each byte is looked at once.
class RequestScanner {
public:
  enum class Verdict {
    NeedMore,  // the request is not complete yet
    Complete,  // head and body are all in the buffer
    ServeNow,  // httplib answers this head without reading more (a bad request line or
               // header line), or reads its body itself: hand it over as it is
    TooLarge,  // the head passed the head limit without ending: httplib reads what there
               // is, fails and answers 400
  };
  // True when the request will be answered without its body being read (the server's
  // pre-routing guard); then the request is complete at its head.
  using BodyCheck = std::function<bool(const httplib::Request&)>;
  // `in` holds the request from its first byte (and perhaps bytes after it).
  Verdict scan(const std::string& in, std::size_t head_limit, std::size_t body_limit, const BodyCheck& refuses_body);
  // The request line is complete (before it, a request that times out has no answer).
  bool has_request_line() const { return lines_ > 0; }
  // The head asked for "100-continue" and its body has not all arrived.
  bool wants_continue(const std::string& in) const {
    return expect_continue_ && head_end_ > 0 && in.size() < head_end_ + body_;
  }
  std::size_t body_bytes() const { return body_; }
  std::size_t request_bytes() const { return head_end_ + body_; }  // once the head is done
  bool head_done() const { return head_end_ > 0; }
  void reset() { *this = RequestScanner(); }

private:
  Verdict verdict_ = Verdict::NeedMore;
  std::size_t pos_ = 0;         // next byte to look at
  std::size_t line_start_ = 0;  // start of the line being read
  std::size_t lines_ = 0;       // complete lines so far
  std::size_t line1_end_ = 0;   // one past the request line
  std::size_t head_end_ = 0;    // one past the blank line; 0 until it is read
  std::size_t body_ = 0;        // body bytes the request carries
  bool takes_body_ = false;     // POST, PUT or PATCH
  std::string method_, target_;  // of the request line
  bool expect_continue_ = false;
};

// What happens to a connection after a worker has answered one request on it.
enum class After { KeepAlive, Close, Linger };

// One accepted socket. Owned by the loop while it is in the loop, by one worker while a
// request on it is served; never by both.
struct Conn {
  enum class State { Idle, Reading, Busy, Lingering };
  // What the worker's reads do once `in` is used up: read the socket (the request is
  // complete, or in a form httplib judges from its head), fail (the request timed out
  // or its head is too large), or see the end of the stream (the client closed).
  enum class Feed { Socket, Starved, Eof };

  explicit Conn(int f) : fd(f) {}
  int fd;
  std::string in;            // bytes read and not yet used by a served request
  std::size_t consumed = 0;  // of `in`, by the request being served
  State state = State::Idle;
  Feed feed = Feed::Socket;
  RequestScanner scan;
  Clock::time_point since;      // Idle: idle since; Reading: the request's first byte; Lingering: its end
  Clock::time_point last_byte;  // Reading: the last byte read
  std::size_t linger_left = 0;  // Lingering: bytes still to drop
  std::size_t requests_left = 0;
  std::size_t reserved = 0;     // bytes of the loop's body budget this request holds
  bool continue_sent = false;   // the loop sent "100 Continue" for this request
  std::list<Conn*>::iterator pos;  // in the loop's list of its state
};

// Counts for tests and measurements (a consistent snapshot is not promised).
struct ConnectionCounts {
  std::size_t idle = 0, reading = 0, busy = 0, lingering = 0;
  std::size_t limit = 0;        // the connection limit in force
  std::uint64_t evicted = 0;    // connections closed to make room for a new one
  std::uint64_t refused = 0;    // new connections closed at once (every one was busy)
};

class ConnectionLoop {
public:
  struct Settings {
    int workers = 48;
    std::size_t max_connections = 2048;
    std::size_t head_limit = 64u << 10;
    std::size_t body_limit = 1u << 20;
    std::size_t buffer_budget = 64u << 20;  // body bytes the loop buffers over all connections
    std::chrono::milliseconds keep_alive{2000};
    std::chrono::milliseconds read_timeout{2000};
    std::chrono::milliseconds deadline{5000};
    std::size_t linger_bytes = 16u << 20;
    std::chrono::milliseconds linger_time{2000};
    std::size_t requests_per_connection = 100;
    RequestScanner::BodyCheck refuses_body;
  };
  ConnectionLoop(HardenedServer& server, const Settings& settings);
  ~ConnectionLoop();
  ConnectionLoop(const ConnectionLoop&) = delete;
  ConnectionLoop& operator=(const ConnectionLoop&) = delete;

  void adopt(int fd);   // a newly accepted socket (any thread)
  void wake();          // look at the server's stop flag now (any thread)
  // Closes every connection, waits for the workers' requests to end; idempotent.
  void stop();
  ConnectionCounts counts() const;
  std::size_t limit() const { return limit_; }

private:
  void run();
  void on_event(Conn* c, std::uint32_t events);
  void on_readable(Conn* c);
  void advance(Conn* c);  // after new bytes: hand over, answer 100, or wait
  void dispatch(Conn* c, Conn::Feed feed);
  void serve(Conn* c);    // on a worker
  void give_back(Conn* c, After after);  // from a worker
  void resume(Conn* c, After after);     // on the loop, a connection a worker gave back
  void admit(int fd);
  bool evict_one();
  void sweep(Clock::time_point now);
  void expire(Conn* c);   // a request past its deadline or read timeout
  void close_conn(Conn* c);
  void set_state(Conn* c, Conn::State s);
  void close_all();
  std::list<Conn*>* list_of(Conn::State s);

  HardenedServer& server_;
  const Settings settings_;
  std::size_t limit_ = 0;
  int ep_ = -1;
  int wake_fd_ = -1;
  std::unique_ptr<httplib::ThreadPool> pool_;
  std::thread thread_;

  std::mutex mu_;  // guards incoming_, returned_, closing_
  std::vector<int> incoming_;
  std::vector<std::pair<Conn*, After>> returned_;
  bool closing_ = false;  // stop() has begun: workers close their connections themselves
  std::atomic<bool> quit_{false};

  // Loop thread only.
  std::list<Conn*> idle_, reading_, lingering_;  // each oldest first
  std::size_t open_ = 0;                         // live connections, busy ones included
  std::size_t buffered_ = 0;                     // body bytes reserved by loop-held requests
  std::vector<char> scratch_;

  std::atomic<std::size_t> n_idle_{0}, n_reading_{0}, n_busy_{0}, n_lingering_{0};
  std::atomic<std::uint64_t> evicted_{0}, refused_{0};
};

}  // namespace hexplan::http
