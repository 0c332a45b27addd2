#pragma once
// The socket layer under the routes: cpp-httplib's Server with our own per-connection
// keep-alive loop (httplib 0.11 lets a subclass replace process_and_close_socket). It buys
// three guarantees httplib alone does not give:
//  - a request whose body is refused unread (chunked, compressed, wrong type, too large)
//    gets `Connection: close` and its connection is closed, so the unread bytes can never
//    be read as a second, smuggled request;
//  - an idle keep-alive connection notices a stop within 50 ms (httplib waits out the
//    whole keep-alive timeout), so the server stops within its 2 s budget;
//  - a long response (an SSE stream) can ask whether its client has gone away.
#include <Eigen/Core>  // before httplib.h (its <resolv.h> defines _res)

#include <httplib.h>

#include <atomic>
#include <chrono>
#include <functional>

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
  // Tells idle connections and stream loops to end; call before stop().
  void begin_stop() { stopping_ = true; }
  bool stopping() const { return stopping_; }
  // Bytes one request (head and body) may take from its connection; past it the request
  // fails and the connection closes. httplib bounds each header line and the body, not
  // the number of header lines: this bounds the memory a request can hold.
  void set_request_byte_limit(std::size_t bytes) { request_byte_limit_ = bytes; }

  // The time from a request's first byte to its last (line, headers and body); past it
  // the request fails and the connection closes (slowloris guard).
  void set_request_deadline(std::chrono::milliseconds d) { request_deadline_ = d; }
  // Lingering close after a refused body: at most this many bytes, this long.
  void set_linger(std::size_t bytes, std::chrono::milliseconds time) {
    linger_bytes_ = bytes;
    linger_time_ = time;
  }
  // Raises the listen backlog (after bind).
  void widen_backlog(int backlog);
  // Serves one already-connected socket as an accepted connection, then closes it (the
  // fuzz target feeds requests this way; the server must be bound).
  void serve_socket(int sock) { process_and_close_socket(sock); }

private:
  bool process_and_close_socket(socket_t sock) override;
  void linger_close(int sock) const;
  std::chrono::milliseconds request_deadline_{5000};
  std::size_t linger_bytes_ = 16u << 20;
  std::chrono::milliseconds linger_time_{2000};
  std::size_t request_byte_limit_ = static_cast<std::size_t>(-1);
  std::atomic<bool> stopping_{false};
};

}  // namespace hexplan::http
