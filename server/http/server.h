#pragma once
// The hexplan HTTP server: the API of docs/api.md and the front end in web/, on one port.
// Used by `hexplan serve` and, in-process on an ephemeral port, by tests/http.
//
//   http::Server server(config);
//   const int port = server.bind();      // throws std::runtime_error when it cannot bind
//   std::thread t([&] { server.run(); });
//   ...
//   server.stop();                       // any thread (e.g. a signal thread)
//   t.join();                            // run() returns once every handler is done (< 2 s)
#include "http/big_reads.h"
#include "http/connection.h"
#include "http/event_stream.h"
#include "http/limits.h"
#include "http/map_store.h"
#include "http/run_manager.h"

#include <filesystem>
#include <optional>
#include <string>

namespace hexplan::http {

struct ServerConfig {
  std::string host = "127.0.0.1";       // loopback unless told otherwise
  int port = 8080;                      // 0: any free port (see bind())
  std::filesystem::path maps_dir;       // the user maps folder (created on first save)
  std::filesystem::path web_dir;        // static files; empty: data_root()/web
  Limits limits;
};

// What the route files share.
struct Context {
  const ServerConfig& config;
  const Limits& limits;
  HardenedServer& http;
  MapStore& maps;
  RunManager& runs;
  StreamSlots& streams;
  ReadBudget& reads;          // tree-sized reads in progress (big_reads.h)
  std::atomic<int>& renders;  // pictures being rendered
};

void add_meta_routes(Context& ctx);    // health, methods, params, maps   (routes_meta.cpp)
void add_run_routes(Context& ctx);     // runs, steps, events, images     (routes_runs.cpp)
void add_node_routes(Context& ctx);    // one tree node's state           (routes_nodes.cpp)
void add_static_routes(Context& ctx);  // GET / and web/ files            (static_files.cpp)
// The static route's answer (a web/ file, one byte range of it, 404, 416), for a request
// httplib refused before routing (a Range it could not parse, which we ignore).
void serve_static(Context& ctx, const httplib::Request& req, httplib::Response& res);
// The file below web_dir a GET of `request_path` serves ("/" is index.html), if any.
std::optional<std::filesystem::path> static_file(const std::filesystem::path& web_dir, const std::string& request_path);
// 405 with Allow when the path is an API route under another method, else 404.
void answer_no_route(const httplib::Request& req, httplib::Response& res);

class Server {
public:
  explicit Server(ServerConfig config);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  int bind();
  void run();   // serves until stop()
  void stop();  // ends streams and runs, then the listener; idempotent
  int port() const { return port_; }
  // One connection on a connected socket, served on the calling thread, then closed
  // (tests/fuzz; needs bind(), not run()).
  void serve_connection(int fd) { http_.serve_socket(fd); }
  // The connection loop's counts while run() serves (tests, measurements).
  ConnectionCounts connection_counts() const { return http_.connection_counts(); }
  std::string url() const;

private:
  ServerConfig config_;
  HardenedServer http_;
  MapStore maps_;
  RunStore saved_runs_;  // ended runs on disk (before runs_: runs save into it as they end)
  RunManager runs_;
  StreamSlots streams_;
  ReadBudget reads_;
  std::atomic<int> renders_{0};
  Context ctx_;
  int port_ = -1;
  std::atomic<bool> stopped_{false};
};

}  // namespace hexplan::http
