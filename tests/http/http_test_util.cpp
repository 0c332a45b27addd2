#include "http_test_util.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <fstream>

namespace hexplan::test {

namespace fs = std::filesystem;

json small_map() {
  return {{"format", "hexplan.map/1"},
          {"name", "small"},
          {"bounds", {{"xmin", -1.5}, {"xmax", 3}, {"ymin", -1.5}, {"ymax", 1.5}}},
          {"start", {{"x", 0}, {"y", 0}, {"yaw", 0}}},
          {"goal", {{"x", 1.2}, {"y", 0}}},
          {"resolution", 0.1},
          {"regions", json::array({{{"shape", "rect"}, {"min", {-1.5, -1.5}}, {"max", {3, 1.5}}}})}};
}

// ---- server ----

TestServer::TestServer(http::Limits limits) {
  static std::atomic<int> counter{0};
  temp_ = fs::temp_directory_path() / ("hexplan-http-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  fs::remove_all(temp_);
  maps_dir_ = temp_ / "user-maps";
  web_dir_ = temp_ / "web";
  fs::create_directories(web_dir_ / "sub");
  std::ofstream(web_dir_ / "index.html") << "<!doctype html><title>hexplan</title><script type=module src=app.js></script>\n";
  std::ofstream(web_dir_ / "app.js") << "export const answer = 42;\n";
  std::ofstream(web_dir_ / "style.css") << "body { margin: 0 }\n";
  std::ofstream(web_dir_ / "sub" / "icon.svg") << "<svg xmlns='http://www.w3.org/2000/svg'/>\n";
  std::ofstream(web_dir_ / ".secret") << "hidden\n";
  std::ofstream(temp_ / "outside.txt") << "outside the web folder\n";
  fs::create_symlink(temp_ / "outside.txt", web_dir_ / "link.txt");

  http::ServerConfig cfg;
  cfg.host = "127.0.0.1";
  cfg.port = 0;
  cfg.maps_dir = maps_dir_;
  cfg.web_dir = web_dir_;
  cfg.limits = limits;
  server_ = std::make_unique<http::Server>(cfg);
  port_ = server_->bind();
  thread_ = std::thread([this] { server_->run(); });
  // The listener accepts as soon as it is bound; wait until the loop answers.
  const bool up = wait_until([&] { return get(port_, "/api/health").status == 200; }, 5s);
  if (!up) ADD_FAILURE() << "the test server did not answer /api/health";
}

TestServer::~TestServer() {
  stop();
  std::error_code ec;
  fs::remove_all(temp_, ec);
}

void TestServer::stop() {
  if (stopped_) return;
  stopped_ = true;
  const auto t0 = std::chrono::steady_clock::now();
  server_->stop();
  thread_.join();
  stop_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// ---- requests ----

std::string Reply::header(const std::string& name) const {
  auto it = headers.find(name);
  return it == headers.end() ? std::string() : it->second;
}
std::string Reply::code() const {
  if (!json_body.is_object() || !json_body.contains("error")) return {};
  return json_body["error"].value("code", "");
}
std::string Reply::field() const {
  if (!json_body.is_object() || !json_body.contains("error")) return {};
  return json_body["error"].value("field", "");
}

namespace {

Reply to_reply(const httplib::Result& r) {
  Reply out;
  if (!r) return out;
  out.status = r->status;
  out.body = r->body;
  out.headers = r->headers;
  if (r->get_header_value("Content-Type").rfind("application/json", 0) == 0)
    out.json_body = json::parse(r->body, nullptr, false);
  return out;
}

httplib::Client client(int port) {
  httplib::Client c("127.0.0.1", port);
  c.set_connection_timeout(5, 0);
  c.set_read_timeout(30, 0);
  c.set_write_timeout(5, 0);
  return c;
}

int connect_to(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

bool send_all(int fd, const std::string& bytes) {
  for (std::size_t off = 0; off < bytes.size();) {
    const ssize_t n = ::send(fd, bytes.data() + off, bytes.size() - off, MSG_NOSIGNAL);
    if (n <= 0) return false;
    off += static_cast<std::size_t>(n);
  }
  return true;
}

// Reads what is there within `ms`: >0 bytes appended, 0 closed, -1 nothing (timeout).
int read_some(int fd, std::string& out, int ms) {
  pollfd p{fd, POLLIN, 0};
  if (::poll(&p, 1, ms) <= 0) return -1;
  char buf[65536];
  const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
  if (n <= 0) return 0;
  out.append(buf, static_cast<std::size_t>(n));
  return 1;
}

}  // namespace

Reply get(int port, const std::string& path, const httplib::Headers& headers) {
  return to_reply(client(port).Get(path.c_str(), headers));
}
Reply post(int port, const std::string& path, const json& body) {
  return to_reply(client(port).Post(path.c_str(), body.dump(), "application/json"));
}
Reply put(int port, const std::string& path, const json& body) {
  return to_reply(client(port).Put(path.c_str(), body.dump(), "application/json"));
}
Reply del(int port, const std::string& path) { return to_reply(client(port).Delete(path.c_str())); }
Reply send_text(int port, const std::string& method, const std::string& path, const std::string& body,
                const std::string& content_type) {
  auto c = client(port);
  if (method == "PUT") return to_reply(c.Put(path.c_str(), body, content_type.c_str()));
  return to_reply(c.Post(path.c_str(), body, content_type.c_str()));
}

int RawReply::status() const {
  if (bytes.rfind("HTTP/1.1 ", 0) != 0 || bytes.size() < 12) return 0;
  return std::stoi(bytes.substr(9, 3));
}

int RawReply::responses() const {
  int n = 0;
  for (std::size_t p = bytes.find("HTTP/1.1 "); p != std::string::npos; p = bytes.find("HTTP/1.1 ", p + 1)) ++n;
  return n;
}

RawReply raw_request(int port, const std::string& bytes, std::chrono::milliseconds wait) {
  RawReply out;
  const int fd = connect_to(port);
  if (fd < 0) return out;
  send_all(fd, bytes);  // the server may close early (a refused body); read what it said
  // Each read waits at most `wait`, and all of them together at most 60 s: a server that
  // trickles bytes cannot keep the test reading forever.
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (std::chrono::steady_clock::now() < deadline) {
    const int r = read_some(fd, out.bytes, static_cast<int>(wait.count()));
    if (r == 0) {
      out.closed = true;
      break;
    }
    if (r < 0) break;
  }
  ::close(fd);
  return out;
}

std::vector<Reply> pipelined(int port, const std::string& bytes, std::size_t count, std::chrono::milliseconds timeout) {
  std::vector<Reply> out;
  const int fd = connect_to(port);
  if (fd < 0) return out;
  send_all(fd, bytes);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::string buf;
  while (out.size() < count) {
    const std::size_t head_end = buf.find("\r\n\r\n");
    if (head_end != std::string::npos) {
      const std::string head = buf.substr(0, head_end + 2);
      std::size_t length = 0;
      const auto p = head.find("Content-Length: ");
      if (p != std::string::npos) length = std::stoul(head.substr(p + 16));
      if (buf.size() >= head_end + 4 + length) {
        Reply r;
        if (head.rfind("HTTP/1.1 ", 0) == 0) r.status = std::stoi(head.substr(9, 3));
        r.body = buf.substr(head_end + 4, length);
        r.json_body = json::parse(r.body, nullptr, false);
        out.push_back(std::move(r));
        buf.erase(0, head_end + 4 + length);
        continue;
      }
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0 || read_some(fd, buf, static_cast<int>(left.count())) <= 0) break;
  }
  ::close(fd);
  return out;
}

pid_t start_serve(const std::filesystem::path& maps, int& port) {
  port = 0;
  int out[2];
  if (::pipe(out) != 0) return -1;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(out[1], 1);
    ::close(out[0]);
    ::execl(HEXPLAN_BINARY, HEXPLAN_BINARY, "serve", "--port", "0", "--maps-dir", maps.c_str(), nullptr);
    ::_exit(127);
  }
  ::close(out[1]);
  // The ready line, waited for at most 20 s in all (a server that hangs before printing it
  // must not hang the test); without it the child is stopped and reaped, so no server
  // outlives a failed start.
  std::string line;
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (line.find('\n') == std::string::npos) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    pollfd p{out[0], POLLIN, 0};
    if (left.count() <= 0 || ::poll(&p, 1, static_cast<int>(left.count())) <= 0) break;
    char c;
    if (::read(out[0], &c, 1) != 1) break;
    line += c;
  }
  ::close(out[0]);
  const auto at = line.find("http://127.0.0.1:");
  if (at != std::string::npos) port = std::stoi(line.substr(at + 17));
  if (port == 0) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    return -1;
  }
  return pid;
}

int connect_raw(int port) { return connect_to(port); }
bool send_raw(int fd, const std::string& bytes) { return send_all(fd, bytes); }

bool wait_until(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    if (pred()) return true;
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(10ms);
  }
}

std::string create_run(int port, const json& body) {
  const Reply r = post(port, "/api/runs", body);
  EXPECT_EQ(r.status, 201) << r.body;
  return r.json_body.is_object() ? r.json_body.value("id", "") : "";
}

json wait_run_end(int port, const std::string& id, std::chrono::milliseconds timeout) {
  json last;
  const bool ended = wait_until(
      [&] {
        last = get(port, "/api/runs/" + id).json_body;
        const std::string s = last.is_object() ? last.value("status", "") : "";
        return s == "finished" || s == "cancelled" || s == "error";
      },
      timeout);
  EXPECT_TRUE(ended) << "run " << id << " did not end: " << last.dump();
  return last;
}

json without_timing(json plan) {
  if (plan.contains("result")) {
    plan["result"].erase("planning_time_s");
    plan["result"].erase("time_per_step_ms");
  }
  return plan;
}

// ---- SSE ----

SseReader::SseReader(int port, const std::string& path, std::optional<std::string> last_event_id) {
  fd_ = connect_to(port);
  if (fd_ < 0) {
    ADD_FAILURE() << "cannot connect for " << path;
    return;
  }
  std::string req = "GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\nAccept: text/event-stream\r\n";
  if (last_event_id) req += "Last-Event-ID: " + *last_event_id + "\r\n";
  req += "\r\n";
  send_all(fd_, req);
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (raw_.find("\r\n\r\n") == std::string::npos)
    if (!fill(deadline)) {
      ADD_FAILURE() << "no response head for " << path;
      return;
    }
  const std::size_t end = raw_.find("\r\n\r\n");
  head_ = raw_.substr(0, end + 2);
  raw_.erase(0, end + 4);
  if (head_.rfind("HTTP/1.1 ", 0) == 0) status_ = std::stoi(head_.substr(9, 3));
  chunked_ = head_.find("Transfer-Encoding: chunked") != std::string::npos;
  if (!chunked_) {  // a plain answer (503, 404, 204): read its Content-Length
    std::size_t length = 0;
    const auto p = head_.find("Content-Length: ");
    if (p != std::string::npos) length = std::stoul(head_.substr(p + 16));
    while (raw_.size() < length && fill(deadline)) {
    }
    body_ = raw_.substr(0, length);
    ended_ = true;
  }
}

SseReader::~SseReader() { hang_up(); }

void SseReader::hang_up() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool SseReader::fill(std::chrono::steady_clock::time_point deadline) {
  if (fd_ < 0) return false;
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
  if (left.count() <= 0) return false;
  const int r = read_some(fd_, raw_, static_cast<int>(left.count()));
  if (r == 0) ended_ = true;
  return r > 0;
}

bool SseReader::decode_chunks() {
  bool progressed = false;
  while (true) {
    const std::size_t eol = raw_.find("\r\n");
    if (eol == std::string::npos) return progressed;
    const std::size_t size = std::stoul(raw_.substr(0, eol), nullptr, 16);
    if (size == 0) {
      ended_ = true;
      raw_.clear();
      return true;
    }
    if (raw_.size() < eol + 2 + size + 2) return progressed;
    sse_.append(raw_, eol + 2, size);
    raw_.erase(0, eol + 2 + size + 2);
    progressed = true;
  }
}

std::optional<SseReader::Message> SseReader::next(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    decode_chunks();
    // One message: lines up to a blank line; comment-only blocks (heartbeats) are skipped.
    std::size_t end;
    while ((end = sse_.find("\n\n")) != std::string::npos) {
      const std::string block = sse_.substr(0, end);
      sse_.erase(0, end + 2);
      Message m;
      std::string data;
      std::size_t start = 0;
      while (start <= block.size()) {
        const std::size_t nl = std::min(block.find('\n', start), block.size());
        const std::string line = block.substr(start, nl - start);
        if (line.rfind("id: ", 0) == 0) m.id = line.substr(4);
        else if (line.rfind("event: ", 0) == 0) m.event = line.substr(7);
        else if (line.rfind("data: ", 0) == 0) data += line.substr(6);
        start = nl + 1;
      }
      if (m.event.empty() && data.empty()) continue;
      m.data = json::parse(data, nullptr, false);
      return m;
    }
    if (ended_ || !fill(deadline)) return std::nullopt;
  }
}

std::vector<json> SseReader::events_until(const std::function<bool(const json&)>& pred, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::vector<json> out;
  while (true) {
    while (!pending_.empty()) {
      json e = std::move(pending_.front());
      pending_.erase(pending_.begin());
      const bool match = pred(e);
      out.push_back(std::move(e));
      if (match) return out;
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    auto m = left.count() > 0 ? next(left) : std::nullopt;
    if (!m) {
      ADD_FAILURE() << "the awaited event did not come (" << out.size() << " events read)";
      return out;
    }
    EXPECT_EQ(m->event, "batch");
    EXPECT_TRUE(m->data.is_array()) << "batch data is not a JSON array";
    if (!m->data.is_array()) return out;
    EXPECT_EQ(m->id, std::to_string(m->data.back().value("seq", 0))) << "id: is the last seq of the batch";
    for (auto& e : m->data) pending_.push_back(e);
  }
}

bool SseReader::ended(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    decode_chunks();
    if (ended_) return true;
    if (!fill(deadline) && !ended_) return ended_;
  }
}

}  // namespace hexplan::test
