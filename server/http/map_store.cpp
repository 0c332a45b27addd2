#include "http/map_store.h"

#include "io/files.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>

namespace hexplan::http {

namespace fs = std::filesystem;

void throw_write_error(const fs::path& path, int err) {
  const std::string why = std::strerror(err);
  if (err == ENOSPC || err == EDQUOT)
    throw ApiError(507, "disk_full",
                   "the disk is full: " + path.string() + " cannot be written (" + why +
                       "); free some space (or delete saved maps) and try again");
  throw std::runtime_error("cannot write " + path.string() + ": " + why);
}

// Writes `content` to `path` so that a reader sees the old file or the whole new one,
// never a part, and the new one survives a crash once this returns.
void write_file_durably(const fs::path& path, const std::string& content) {
  static std::atomic<unsigned> counter{0};
  const fs::path tmp = path.parent_path() /
                       ("." + path.filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
                        std::to_string(counter++));
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw_write_error(path, errno);
  int err = 0;  // the first failure's errno
  for (std::size_t off = 0; err == 0 && off < content.size();) {
    const ssize_t n = ::write(fd, content.data() + off, content.size() - off);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) err = errno;
    else if (n == 0) err = EIO;
    else off += static_cast<std::size_t>(n);
  }
  // A full disk may show only here (delayed allocation, NFS): fsync and close are checked.
  if (err == 0 && ::fsync(fd) != 0) err = errno;
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err == 0 && ::rename(tmp.c_str(), path.c_str()) != 0) err = errno;
  if (err != 0) {
    ::unlink(tmp.c_str());
    throw_write_error(path, err);
  }
  const int dir = ::open(path.parent_path().c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

namespace {

// The pid of a temporary file write_file_durably names ".<file>.tmp.<pid>.<n>"; 0 for
// any other name.
long temporary_pid(const std::string& name) {
  if (name.empty() || name[0] != '.') return 0;
  const auto dot_n = name.rfind('.');
  if (dot_n == std::string::npos || dot_n + 1 == name.size()) return 0;
  const auto dot_pid = name.rfind('.', dot_n - 1);
  if (dot_pid == std::string::npos || dot_pid < 4 || name.compare(dot_pid - 4, 4, ".tmp") != 0) return 0;
  const std::string n = name.substr(dot_n + 1), pid = name.substr(dot_pid + 1, dot_n - dot_pid - 1);
  const auto digits = [](const std::string& t) {
    return !t.empty() && t.size() <= 18 && t.find_first_not_of("0123456789") == std::string::npos;
  };
  if (!digits(n) || !digits(pid)) return 0;
  return std::stol(pid);
}

}  // namespace

std::size_t remove_stale_temporaries(const fs::path& dir) {
  std::size_t removed = 0;
  std::error_code ec;
  const auto now = fs::file_time_type::clock::now();
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const long pid = temporary_pid(e.path().filename().string());
    if (pid <= 0 || !e.is_regular_file(ec) || e.is_symlink(ec)) continue;
    // Another live process may be writing it (a second server on the same folder); a
    // write takes milliseconds, so a temporary file an hour old is left over all the same
    // (its pid reused since). This process has written nothing yet.
    const bool writer_alive = pid != ::getpid() && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH);
    const auto mtime = e.last_write_time(ec);
    const bool recent = !ec && now - mtime < std::chrono::hours(1);
    if (writer_alive && recent) continue;
    if (fs::remove(e.path(), ec)) ++removed;
  }
  if (removed > 0) std::fprintf(stderr, "hexplan serve: removed %zu temporary files a crash left in %s\n", removed, dir.c_str());
  return removed;
}

namespace {

void write_durably(const fs::path& path, const std::string& content) { write_file_durably(path, content); }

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

// Size and modification time (ns) of a regular file; false when it is not one.
bool file_stamp(const fs::path& path, std::uintmax_t& size, std::int64_t& mtime_ns) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return false;
  size = static_cast<std::uintmax_t>(st.st_size);
  mtime_ns = static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
  return true;
}

const std::vector<std::pair<std::string, std::string>>& builtin_descriptions() {
  // Built-in maps never change while the server runs: read once.
  static const std::vector<std::pair<std::string, std::string>> list = [] {
    std::vector<std::pair<std::string, std::string>> out;
    for (const std::string& n : io::builtin_map_names())
      out.emplace_back(n, description_of(io::builtin_maps_dir() / (n + ".json")));
    return out;
  }();
  return list;
}

}  // namespace

void check_map_name(const std::string& name, const std::string& field) {
  if (!io::valid_map_name(name))
    throw invalid_field(field, "a map name is 1-64 characters of A-Z a-z 0-9 _ - (not starting with -)");
}

MapStore::MapStore(fs::path user_dir, const Limits& limits) : user_dir_(std::move(user_dir)), limits_(limits) {
  remove_stale_temporaries(user_dir_);
}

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

void MapStore::load_index_locked() const {
  if (index_loaded_) return;
  index_loaded_ = true;
  std::error_code ec;
  const fs::path path = user_dir_ / ".index.json";
  if (!fs::is_regular_file(path, ec)) return;
  try {
    const json j = io::parse_json(io::read_file(path), ".index.json");
    if (!j.is_object()) return;
    for (auto it = j.begin(); it != j.end(); ++it) {
      const json& e = it.value();
      if (!io::valid_map_name(it.key()) || !e.is_object()) continue;
      IndexEntry entry;
      entry.size = e.value("size", std::uintmax_t{0});
      entry.mtime_ns = e.value("mtime_ns", std::int64_t{0});
      entry.description = e.value("description", std::string());
      index_[it.key()] = std::move(entry);
    }
  } catch (const std::exception&) {
    index_.clear();  // a broken index is rebuilt from the maps
  }
}

void MapStore::write_index_locked() const {
  json j = json::object();
  for (const auto& [name, e] : index_) j[name] = {{"size", e.size}, {"mtime_ns", e.mtime_ns}, {"description", e.description}};
  try {
    write_durably(user_dir_ / ".index.json", dump_json(j) + "\n");
  } catch (const std::exception&) {
    // The index only saves work: without it the next listing parses the maps again.
  }
}

std::string MapStore::indexed_description(const std::string& name, bool& index_changed) const {
  std::uintmax_t size = 0;
  std::int64_t mtime = 0;
  if (!file_stamp(user_path(name), size, mtime)) return {};
  auto it = index_.find(name);
  if (it != index_.end() && it->second.size == size && it->second.mtime_ns == mtime) return it->second.description;
  IndexEntry e{size, mtime, description_of(user_path(name))};
  index_[name] = e;
  index_changed = true;
  return e.description;
}

json MapStore::list() const {
  json out = json::array();
  std::vector<std::string> builtin;  // sorted, as builtin_map_names()
  for (const auto& [n, d] : builtin_descriptions()) {
    out.push_back({{"name", n}, {"builtin", true}, {"description", d}});
    builtin.push_back(n);
  }
  const auto names = user_names();
  std::lock_guard<std::mutex> lock(index_mu_);
  load_index_locked();
  bool changed = false;
  for (const std::string& n : names)
    if (!std::binary_search(builtin.begin(), builtin.end(), n)) out.push_back({{"name", n}, {"builtin", false}, {"description", indexed_description(n, changed)}});
  // Entries of maps that are gone.
  for (auto it = index_.begin(); it != index_.end();) {
    if (!std::binary_search(names.begin(), names.end(), it->first)) {
      it = index_.erase(it);
      changed = true;
    } else {
      ++it;
    }
  }
  if (changed) {
    std::error_code ec;
    if (fs::is_directory(user_dir_, ec)) write_index_locked();
  }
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
  MapSpec m;
  try {
    m = io::map_from_json(io::parse_json(io::read_file(path), name), field);
  } catch (const io::InputError& e) {
    // The request was fine; the file the server holds is not (edited by hand, a disk
    // fault): a server-side error, naming the map and what to do, never the client's 400.
    std::fprintf(stderr, "hexplan serve: saved map %s is corrupt: %s\n", path.c_str(), e.what());
    throw ApiError(500, "corrupt_map",
                   "the " + std::string(is_builtin(name) ? "built-in" : "saved") + " map \"" + name +
                       "\" cannot be read (its file is corrupt); replace it with PUT /api/maps/" + name +
                       " or delete it with DELETE /api/maps/" + name);
  }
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
                                    " maps (the limit); replace or delete one (DELETE /api/maps/{name})");
  map.name = name;
  write_durably(path, dump_json(io::map_to_json(map)) + "\n");  // compact: about the size of the body
  std::lock_guard<std::mutex> il(index_mu_);
  load_index_locked();
  IndexEntry e;
  e.description = map.description;
  if (file_stamp(path, e.size, e.mtime_ns)) {
    index_[name] = e;
    write_index_locked();
  }
  return !exists;
}

void MapStore::remove(const std::string& name) {
  check_map_name(name, "name");
  if (is_builtin(name)) throw conflict("\"" + name + "\" is a built-in map; built-in maps cannot be deleted");
  std::lock_guard<std::mutex> lock(write_mu_);
  const fs::path path = user_path(name);
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(path, ec))) throw not_found("no saved map \"" + name + "\" (see GET /api/maps)");
  if (::unlink(path.c_str()) != 0) throw std::runtime_error("cannot delete " + path.string());
  const int dir = ::open(user_dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
  std::lock_guard<std::mutex> il(index_mu_);
  load_index_locked();
  if (index_.erase(name)) write_index_locked();
}

}  // namespace hexplan::http
