#include "io/files.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>
#include <unistd.h>

namespace hexplan::io {

namespace fs = std::filesystem;

namespace {

bool holds_data(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir / "web", ec) && fs::is_directory(dir / "maps", ec) && fs::is_directory(dir / "assets", ec);
}

}  // namespace

fs::path executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the running executable (/proc/self/exe): " + ec.message());
  return exe.parent_path();
}

bool running_from_build_tree() {
  // /proc/self/exe names the file with symbolic links resolved: so must the build root.
  std::error_code ec;
  fs::path root = fs::weakly_canonical(HEXPLAN_BUILD_ROOT, ec);
  if (ec) root = HEXPLAN_BUILD_ROOT;
  const std::string build = root.lexically_normal().string();
  const std::string exe_dir = executable_dir().lexically_normal().string();
  return exe_dir == build || exe_dir.rfind(build + "/", 0) == 0;
}

fs::path data_root() {
  if (const char* env = std::getenv("HEXPLAN_ROOT"); env && *env) {
    if (!holds_data(env)) throw std::runtime_error(std::string("HEXPLAN_ROOT=") + env + " holds no web/, maps/ and assets/ folders");
    return env;
  }
  std::vector<fs::path> places{(executable_dir() / HEXPLAN_DATA_FROM_BIN).lexically_normal()};
  if (running_from_build_tree()) places.push_back(HEXPLAN_SOURCE_ROOT);
  for (const fs::path& p : places)
    if (holds_data(p)) return p;
  std::string looked = "$HEXPLAN_ROOT (not set)";
  for (const fs::path& p : places) looked += ", " + p.string();
  throw std::runtime_error("no hexplan data (web/, maps/ and assets/ folders) found; looked in " + looked);
}

std::string read_file(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path.string(), "is not a readable file");
  if (fs::file_size(path, ec) > kMaxFileBytes)
    throw InputError(path.string(), "is larger than " + std::to_string(kMaxFileBytes >> 20) + " MiB");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "cannot be opened");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_file_atomic(const fs::path& path, const std::string& content) {
  std::error_code status_ec;
  const fs::file_status st = fs::status(path, status_ec);
  if (fs::exists(st) && !fs::is_regular_file(st)) {
    // A device or pipe (/dev/stdout, /dev/null, a FIFO): write to it in place; renaming a
    // temporary file over it would replace the device with a plain file.
    if (fs::is_directory(st)) throw std::runtime_error(path.string() + " is a directory");
    std::ofstream out(path, std::ios::binary);
    out << content;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + path.string());
    return;
  }
  const fs::path tmp = path.string() + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
    out << content;
    out.flush();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw std::runtime_error("cannot write " + tmp.string());
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot replace " + path.string());
  }
}

bool valid_map_name(const std::string& name) {
  if (name.empty() || name.size() > 64 || name[0] == '-') return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
}

fs::path builtin_maps_dir() { return data_root() / "maps"; }

std::vector<std::string> builtin_map_names() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(builtin_maps_dir(), ec))
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

MapSpec load_map(const std::string& name_or_path) {
  const bool is_path = name_or_path.find('/') != std::string::npos ||
                       (name_or_path.size() > 5 && name_or_path.substr(name_or_path.size() - 5) == ".json");
  fs::path path;
  if (is_path) {
    path = name_or_path;
  } else {
    if (!valid_map_name(name_or_path)) throw InputError("--map", "\"" + name_or_path + "\" is not a valid map name");
    path = builtin_maps_dir() / (name_or_path + ".json");
    std::error_code ec;
    if (!fs::exists(path, ec)) {
      std::string list;
      for (const auto& n : builtin_map_names()) list += (list.empty() ? "" : ", ") + n;
      throw InputError("--map", "no built-in map \"" + name_or_path + "\" (built-in: " + list + ")");
    }
  }
  return map_from_json(parse_json(read_file(path), path.string()), "map");
}

RobotGeometry load_robot(const std::string& name_or_path) {
  fs::path path = name_or_path.find('/') != std::string::npos ? fs::path(name_or_path)
                                                               : data_root() / "assets" / "robots" / (name_or_path + ".json");
  return robot_from_json(parse_json(read_file(path), path.string()), "robot");
}

}  // namespace hexplan::io
