// GET / and the front end's files from web/: explicit handlers (no directory listing, no
// path outside web/, symlinks resolved and checked), content types by extension.
#include "http/server.h"

#include "io/files.h"

#include <filesystem>

namespace hexplan::http {

namespace fs = std::filesystem;

namespace {

const char* content_type(const fs::path& p) {
  const std::string ext = p.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json" || ext == ".map") return "application/json";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".jpg" || ext == ".jpeg") return "image/jpeg";
  if (ext == ".ico") return "image/x-icon";
  if (ext == ".woff2") return "font/woff2";
  if (ext == ".woff") return "font/woff";
  if (ext == ".ttf") return "font/ttf";
  if (ext == ".wasm") return "application/wasm";
  if (ext == ".txt" || ext == ".md") return "text/plain; charset=utf-8";
  return "application/octet-stream";
}

// A request path names a file below web/ when every segment is a plain name: no empty,
// "." or ".." segment, no leading dot (hidden files), only [A-Za-z0-9._@+~-].
bool plain_relative_path(const std::string& rel) {
  if (rel.empty() || rel.size() > 512) return false;
  std::size_t start = 0;
  while (start <= rel.size()) {
    const std::size_t end = std::min(rel.find('/', start), rel.size());
    const std::string seg = rel.substr(start, end - start);
    if (seg.empty() || seg[0] == '.') return false;
    for (char c : seg) {
      const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                      c == '_' || c == '-' || c == '@' || c == '+' || c == '~';
      if (!ok) return false;
    }
    start = end + 1;
  }
  return true;
}

constexpr std::uintmax_t kMaxStaticBytes = 32u << 20;

// One Range of a file of `size` bytes. Returns false when the header is not a byte range
// the server understands (it is then ignored: the whole file, 200, as RFC 9110 allows);
// `satisfiable` false for several ranges or a range that starts past the end (416).
bool parse_range(const std::string& header, std::size_t size, std::size_t& first, std::size_t& last, bool& satisfiable) {
  satisfiable = true;
  const std::string prefix = "bytes=";
  if (header.compare(0, prefix.size(), prefix) != 0) return false;
  const std::string spec = header.substr(prefix.size());
  if (spec.find(',') != std::string::npos) {  // several ranges: not served
    satisfiable = false;
    return true;
  }
  const auto dash = spec.find('-');
  if (dash == std::string::npos) return false;
  const std::string a = spec.substr(0, dash), b = spec.substr(dash + 1);
  const auto digits = [](const std::string& t) {
    return !t.empty() && t.size() <= 15 && t.find_first_not_of("0123456789") == std::string::npos;
  };
  if ((!a.empty() && !digits(a)) || (!b.empty() && !digits(b)) || (a.empty() && b.empty())) return false;
  if (a.empty()) {  // the last n bytes
    const std::size_t n = std::stoull(b);
    if (n == 0 || size == 0) {
      satisfiable = false;
      return true;
    }
    first = n >= size ? 0 : size - n;
    last = size - 1;
    return true;
  }
  first = std::stoull(a);
  last = b.empty() ? size - 1 : std::stoull(b);
  if (!b.empty() && last < first) return false;  // invalid: ignored
  if (first >= size) {
    satisfiable = false;
    return true;
  }
  last = std::min(last, size - 1);
  return true;
}

}  // namespace

std::optional<fs::path> static_file(const fs::path& web_dir, const std::string& request_path) {
  if (request_path.rfind("/api/", 0) == 0 || request_path == "/api") return std::nullopt;
  const std::string rel = request_path == "/" ? "index.html" : request_path.substr(1);
  if (!plain_relative_path(rel)) return std::nullopt;
  std::error_code ec;
  const fs::path root = fs::canonical(web_dir, ec);
  if (ec) return std::nullopt;
  const fs::path file = fs::canonical(root / rel, ec);
  // Inside web/ after resolving symlinks, and a regular file (a folder is never listed).
  const std::string r = root.string() + "/";
  if (ec || file.string().compare(0, r.size(), r) != 0 || !fs::is_regular_file(file, ec)) return std::nullopt;
  if (fs::file_size(file, ec) > kMaxStaticBytes || ec) return std::nullopt;
  return file;
}

void serve_static(Context& ctx, const httplib::Request& req, httplib::Response& res) {
  if (req.path.rfind("/api/", 0) == 0 || req.path == "/api") return answer_no_route(req, res);
  const auto file = static_file(ctx.config.web_dir, req.path);
  if (!file) {
    std::error_code ec;
    if (req.path == "/" && !fs::exists(ctx.config.web_dir / "index.html", ec))
      throw not_found("the front end is not installed (no web/index.html)");
    throw not_found("no such file: " + req.path);
  }
  std::string content;
  try {
    content = io::read_file(*file);
  } catch (const std::exception&) {
    throw not_found("no such file: " + req.path);  // vanished or unreadable
  }
  res.set_header("Cache-Control", "no-cache");
  res.set_header("Accept-Ranges", "bytes");
  // One Range is served (206); several, or one past the end, is 416 with the whole JSON
  // error and `Content-Range: bytes */<size>`. A Range header given twice is several.
  if (req.has_header("Range")) {
    std::size_t first = 0, last = 0;
    bool satisfiable = true;
    const bool understood = parse_range(req.get_header_value("Range"), content.size(), first, last, satisfiable);
    if (req.get_header_value_count("Range") > 1 || (understood && !satisfiable)) {
      res.set_header("Content-Range", "bytes */" + std::to_string(content.size()));
      throw ApiError(416, "range_not_satisfiable",
                     "Range: \"" + req.get_header_value("Range") + "\" is not one range within the " +
                         std::to_string(content.size()) + " bytes of " + req.path);
    }
    if (understood) {
      res.status = 206;
      res.set_header("Content-Range", "bytes " + std::to_string(first) + "-" + std::to_string(last) + "/" +
                                          std::to_string(content.size()));
      res.set_content(content.substr(first, last - first + 1), content_type(*file));
      return;
    }
  }
  res.set_content(content, content_type(*file));
}

void add_static_routes(Context& ctx) {
  ctx.http.Get(R"(/(.*))", guarded([&ctx](const httplib::Request& req, httplib::Response& res) { serve_static(ctx, req, res); }));
}

}  // namespace hexplan::http
