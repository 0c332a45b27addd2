#include "http/map_store.h"

#include "io/files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>

namespace hexplan::http {

namespace fs = std::filesystem;

namespace {

// Writes `content` to `path` so that a reader sees the old file or the whole new one,
// never a part, and the new one survives a crash once this returns.
void write_durably(const fs::path& path, const std::string& content) {
  static std::atomic<unsigned> counter{0};
  const fs::path tmp = path.parent_path() /
                       ("." + path.filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
                        std::to_string(counter++));
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot create " + tmp.string());
  bool ok = true;
  for (std::size_t off = 0; ok && off < content.size();) {
    const ssize_t n = ::write(fd, content.data() + off, content.size() - off);
    if (n < 0 && errno == EINTR) continue;
    ok = n > 0;
    if (ok) off += static_cast<std::size_t>(n);
  }
  ok = ok && ::fsync(fd) == 0;
  ok = ::close(fd) == 0 && ok;
  if (!ok || ::rename(tmp.c_str(), path.c_str()) != 0) {
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write " + path.string());
  }
  const int dir = ::open(path.parent_path().c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

std::string description_of(const fs::path& path) {
  try {
    const json j = io::parse_json(io::read_file(path), path.filename().string());
    if (j.is_object()) {
      auto it = j.find("description");
      if (it != j.end() && it->is_string()) return it->get<std::string>();
    }
  } catch (const std::exception&) {
  }
  return {};
}

}  // namespace

void check_map_name(const std::string& name, const std::string& field) {
  if (!io::valid_map_name(name))
    throw invalid_field(field, "a map name is 1-64 characters of A-Z a-z 0-9 _ - (not starting with -)");
}

MapStore::MapStore(fs::path user_dir, const Limits& limits) : user_dir_(std::move(user_dir)), limits_(limits) {}

bool MapStore::is_builtin(const std::string& name) const {
  const auto names = io::builtin_map_names();
  return std::binary_search(names.begin(), names.end(), name);
}

fs::path MapStore::user_path(const std::string& name) const { return user_dir_ / (name + ".json"); }

std::vector<std::string> MapStore::user_names() const {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(user_dir_, ec)) {
    const fs::path& p = e.path();
    const std::string stem = p.stem().string();
    // Only regular files (not symlinks) named like a map; temporary files start with '.'.
    if (p.extension() != ".json" || !io::valid_map_name(stem) || !e.is_regular_file(ec) || e.is_symlink(ec)) continue;
    names.push_back(stem);
  }
  std::sort(names.begin(), names.end());
  return names;
}

json MapStore::list() const {
  json out = json::array();
  const auto builtin = io::builtin_map_names();
  for (const std::string& n : builtin)
    out.push_back({{"name", n}, {"builtin", true}, {"description", description_of(io::builtin_maps_dir() / (n + ".json"))}});
  for (const std::string& n : user_names())
    if (!std::binary_search(builtin.begin(), builtin.end(), n))
      out.push_back({{"name", n}, {"builtin", false}, {"description", description_of(user_path(n))}});
  return out;
}

std::optional<MapSpec> MapStore::find(const std::string& name, const std::string& field) const {
  check_map_name(name, field);
  std::error_code ec;
  fs::path path = io::builtin_maps_dir() / (name + ".json");
  if (!fs::is_regular_file(path, ec)) {
    path = user_path(name);
    if (!fs::is_regular_file(fs::symlink_status(path, ec))) return std::nullopt;
  }
  MapSpec m = io::map_from_json(io::parse_json(io::read_file(path), name), field);
  if (m.name.empty()) m.name = name;
  return m;
}

bool MapStore::save(const std::string& name, MapSpec map) {
  check_map_name(name, "name");
  if (is_builtin(name)) throw conflict("\"" + name + "\" is a built-in map; save under another name");
  std::lock_guard<std::mutex> lock(write_mu_);
  std::error_code ec;
  fs::create_directories(user_dir_, ec);
  if (!fs::is_directory(user_dir_, ec)) throw std::runtime_error("the user maps folder cannot be created");
  const fs::path path = user_path(name);
  const bool exists = fs::exists(fs::symlink_status(path, ec));
  if (exists && !fs::is_regular_file(fs::symlink_status(path, ec)))
    throw conflict("\"" + name + "\" exists in the user maps folder and is not a map file");
  if (!exists && user_names().size() >= limits_.max_user_maps)
    throw unprocessable("name", "the user maps folder already holds " + std::to_string(limits_.max_user_maps) +
                                    " maps (the limit); replace or delete one");
  map.name = name;
  write_durably(path, io::map_to_json(map).dump(1) + "\n");
  return !exists;
}

}  // namespace hexplan::http
