#pragma once
// The socket layer under the routes: cpp-httplib's Server with our own connection handling
// (httplib 0.11 lets a subclass replace process_and_close_socket and the task queue). It
// buys these guarantees httplib alone does not give:
//  - no client holds a worker thread while it is idle or its request is still arriving:
//    one event loop (connection_loop.h) reads request heads and bodies of every
//    connection and hands a worker only complete requests, so a thousand idle or
//    trickling connections cost the API nothing but their memory; the connections are
//    bounded (set_connection_limit), the oldest idle ones closed first;
//  - a request whose body is refused unread (chunked, compressed, wrong type, too large)
//    gets `Connection: close` and its connection is closed, so the unread bytes can never
//    be read as a second, smuggled request;
//  - idle connections close within 50 ms of a stop (httplib waits out the whole
//    keep-alive timeout), so the server stops within its 2 s budget;
//  - a long response (an SSE stream) can ask whether its client has gone away.
#include <Eigen/Core>  // before httplib.h (its <resolv.h> defines _res)

#include <httplib.h>

#include "http/connection_loop.h"

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>

namespace hexplan::http {

// The connection the calling handler runs on; valid while a request is processed.
struct Connection {
  int fd = -1;
  bool close_after = false;  // close the connection once the current response is written
  // The client closed or reset the connection (poll POLLRDHUP, no waiting).
  bool peer_gone() const;
};

// nullptr outside a request handler.
Connection* current_connection();
// Marks the current connection to close after this response (and says so in the header).
void close_after_response(httplib::Response& res);

// Socket options for the listener: SO_REUSEADDR only (no SO_REUSEPORT).
void exclusive_socket_options(socket_t sock);

class HardenedServer : public httplib::Server {
public:
  HardenedServer();
  ~HardenedServer() override;
  // Tells idle connections and stream loops to end; call before stop().
  void begin_stop();
  bool stopping() const { return stopping_; }
  // Bytes one request (head and body) may take from its connection; past it the request
  // fails and the connection closes. httplib bounds each header line and the body, not
  // the number of header lines: this bounds the memory a request can hold.
  void set_request_byte_limit(std::size_t bytes) { request_byte_limit_ = bytes; }
  // Bytes of a request line and headers together; a head that has not ended by then is
  // answered 400 and its connection closed.
  void set_head_byte_limit(std::size_t bytes) { head_byte_limit_ = bytes; }

  // The time from a request's first byte to its last (line, headers and body); past it
  // the request fails and the connection closes (slowloris guard).
  void set_request_deadline(std::chrono::milliseconds d) { request_deadline_ = d; }
  // An idle keep-alive connection is closed after `keep_alive` without a byte; a request
  // that is arriving, after `read` without a byte.
  void set_idle_timeouts(std::chrono::milliseconds keep_alive, std::chrono::milliseconds read) {
    keep_alive_ = keep_alive;
    read_idle_ = read;
  }
  // Lingering close after a refused body: at most this many bytes, this long.
  void set_linger(std::size_t bytes, std::chrono::milliseconds time) {
    linger_bytes_ = bytes;
    linger_time_ = time;
  }
  // Says whether a request will be refused from its head alone (its body never read):
  // then the loop hands it over at its head rather than wait for a body that may never
  // come. Called on the loop's thread.
  void set_body_refusal_check(RequestScanner::BodyCheck check) { refuses_body_ = std::move(check); }
  // Worker threads that serve complete requests (and hold SSE streams).
  void set_worker_threads(int n) { workers_ = n; }
  // Open connections at most (see ConnectionLoop::admit for which are closed past it).
  void set_connection_limit(std::size_t n) { max_connections_ = n; }
  // Raises the listen backlog (after bind).
  void widen_backlog(int backlog);
  // Serves one already-connected socket as an accepted connection on the calling thread,
  // then closes it (the fuzz target feeds requests this way; the server must be bound).
  void serve_socket(int sock) { serve_blocking(sock); }
  // The loop's counts while the server runs (all zero otherwise).
  ConnectionCounts connection_counts() const;

private:
  friend class ConnectionLoop;
  friend class LoopQueue;
  // httplib's accept loop calls this for each accepted socket (through LoopQueue, on the
  // accept thread): the socket goes to the event loop.
  bool process_and_close_socket(socket_t sock) override;
  // One request on `c`, whose bytes the loop has read (or `c.feed` says what to do when
  // they run out), answered on the calling thread.
  After serve_request(Conn& c);
  void serve_blocking(int sock);
  void start_loop();
  void stop_loop();
  void linger_close(int sock) const;
  std::chrono::milliseconds request_deadline_{5000};
  std::chrono::milliseconds keep_alive_{2000};
  std::chrono::milliseconds read_idle_{2000};
  std::size_t linger_bytes_ = 16u << 20;
  std::chrono::milliseconds linger_time_{2000};
  std::size_t request_byte_limit_ = static_cast<std::size_t>(-1);
  std::size_t head_byte_limit_ = 64u << 10;
  int workers_ = 48;
  std::size_t max_connections_ = 2048;
  RequestScanner::BodyCheck refuses_body_;
  std::atomic<bool> stopping_{false};
  mutable std::mutex loop_mu_;  // guards loop_'s lifetime against counts and wakes
  std::unique_ptr<ConnectionLoop> loop_;
};

}  // namespace hexplan::http
