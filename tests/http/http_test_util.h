#pragma once
// Test harness for tests/http: a server on an ephemeral loopback port with temporary user
// maps and web/ folders, JSON requests, raw requests, and a Server-Sent Events reader over
// a plain socket (so a test sees exactly the bytes, and can hang up whenever it likes).
// Every wait is bounded and fails loudly; no assertion depends on timing.
#include "http/server.h"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>

namespace hexplan::test {

using io::json;
using namespace std::chrono_literals;

// A small flat inline map (start 0, goal 1.2 m): every method reaches the goal in well
// under a second with small parameters.
json small_map();

class TestServer {
public:
  explicit TestServer(http::Limits limits = {});
  ~TestServer();
  void stop();  // stops and joins (idempotent); returns the seconds it took
  double stop_seconds() const { return stop_seconds_; }
  int port() const { return port_; }
  const std::filesystem::path& maps_dir() const { return maps_dir_; }
  const std::filesystem::path& web_dir() const { return web_dir_; }
  const std::filesystem::path& temp_dir() const { return temp_; }

private:
  std::filesystem::path temp_, maps_dir_, web_dir_;
  std::unique_ptr<http::Server> server_;
  std::thread thread_;
  int port_ = 0;
  double stop_seconds_ = 0;
  bool stopped_ = false;
};

struct Reply {
  int status = 0;  // 0: no answer
  std::string body;
  json json_body;  // parsed when the body is JSON, else null
  httplib::Headers headers;
  std::string header(const std::string& name) const;
  // error.code / error.field of an error body ("" when absent).
  std::string code() const;
  std::string field() const;
};

Reply get(int port, const std::string& path, const httplib::Headers& headers = {});
Reply post(int port, const std::string& path, const json& body);
Reply put(int port, const std::string& path, const json& body);
Reply del(int port, const std::string& path);
Reply send_text(int port, const std::string& method, const std::string& path, const std::string& body,
                const std::string& content_type);

// Sends raw bytes and returns everything the server sends back until it closes the
// connection (closed = true) or `wait` passes with nothing more arriving.
struct RawReply {
  std::string bytes;
  bool closed = false;
  int status() const;  // of the first response
  int responses() const;  // how many "HTTP/1.1 " status lines
};
RawReply raw_request(int port, const std::string& bytes, std::chrono::milliseconds wait = 1500ms);

// Sends `bytes` (several requests, pipelined) on one connection and reads `count` whole
// responses (each framed by its Content-Length), or fewer when `timeout` passes or the
// server closes.
std::vector<Reply> pipelined(int port, const std::string& bytes, std::size_t count, std::chrono::milliseconds timeout);

// A plain loopback TCP connection to the server (-1 on failure), and a blocking send of
// all bytes (false once the peer has closed or reset).
int connect_raw(int port);
bool send_raw(int fd, const std::string& bytes);

// Starts the real `hexplan serve --port 0 --maps-dir maps` (HEXPLAN_BINARY) and reads the
// port it prints; returns its pid (port 0 when it printed no URL).
pid_t start_serve(const std::filesystem::path& maps, int& port);

// Polls `pred` every 10 ms until it holds or `timeout` passes.
bool wait_until(const std::function<bool()>& pred, std::chrono::milliseconds timeout);

// Creates a run (201 expected) and returns its id.
std::string create_run(int port, const json& body);
// Waits (bounded) for a run to end and returns GET /api/runs/{id}.
json wait_run_end(int port, const std::string& id, std::chrono::milliseconds timeout = 60s);

// A plan JSON without the fields that measure time.
json without_timing(json plan);

// One SSE stream over a plain socket.
class SseReader {
public:
  struct Message {
    std::string id;
    std::string event;
    json data;  // the batch array
  };
  SseReader(int port, const std::string& path, std::optional<std::string> last_event_id = std::nullopt);
  ~SseReader();
  SseReader(const SseReader&) = delete;
  SseReader& operator=(const SseReader&) = delete;

  int status() const { return status_; }
  const std::string& head() const { return head_; }  // status line and headers
  const std::string& body() const { return body_; }  // a non-stream body (e.g. a 503's JSON)
  // The next message within `timeout`; nullopt on timeout or when the stream ended.
  std::optional<Message> next(std::chrono::milliseconds timeout = 10s);
  // Reads messages until an event satisfies `pred`; returns every event after the ones
  // already read, in order (the last one matches), or fails the test on timeout.
  std::vector<json> events_until(const std::function<bool(const json&)>& pred, std::chrono::milliseconds timeout = 30s);
  // True once the server has ended the stream (terminating chunk or connection closed).
  bool ended(std::chrono::milliseconds timeout = 5s);
  void hang_up();

private:
  bool fill(std::chrono::steady_clock::time_point deadline);  // reads more bytes
  bool decode_chunks();                                       // moves chunk payloads to sse_

  int fd_ = -1;
  int status_ = 0;
  std::string head_, body_;
  std::string raw_;  // bytes not yet decoded
  std::string sse_;  // decoded stream text not yet parsed
  bool chunked_ = false;
  bool ended_ = false;
  std::vector<json> pending_;  // events of read messages not yet returned by events_until
};

}  // namespace hexplan::test
