#include "io/files.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <unistd.h>

#ifndef HEXPLAN_SOURCE_ROOT
#define HEXPLAN_SOURCE_ROOT "."
#endif

namespace hexplan::io {

namespace fs = std::filesystem;

fs::path data_root() {
  if (const char* env = std::getenv("HEXPLAN_ROOT"); env && *env) return env;
  return HEXPLAN_SOURCE_ROOT;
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
