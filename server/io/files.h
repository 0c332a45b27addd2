#pragma once
// Files of the application: where assets/, maps/ and web/ are, reading and writing files
// (atomically), and loading maps and robots by name or path.
#include "io/json_codec.h"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace hexplan::io {

// The data root (holds assets/, maps/, web/), the first of:
//   1. $HEXPLAN_ROOT, when set (it must hold them);
//   2. the installed layout: PREFIX/share/hexplan for PREFIX/bin/hexplan;
//   3. for an executable inside the build tree, the source tree it was built from.
// None holds them: std::runtime_error naming the places looked in.
std::filesystem::path data_root();
// The folder of the running executable (/proc/self/exe).
std::filesystem::path executable_dir();
// True when the running executable lies inside the build tree it was built in.
bool running_from_build_tree();

// Limit on files read: maps, plans and robots larger than this are refused.
constexpr std::uintmax_t kMaxFileBytes = 64u << 20;

std::string read_file(const std::filesystem::path& path);  // InputError when unreadable
// Writes via a temporary file in the same folder and a rename: never half-written. A path
// that names a device or a pipe (e.g. /dev/stdout) is written in place instead.
void write_file_atomic(const std::filesystem::path& path, const std::string& content);

// Map names: 1-64 characters of [A-Za-z0-9_-], not starting with '-'.
bool valid_map_name(const std::string& name);
std::filesystem::path builtin_maps_dir();
std::vector<std::string> builtin_map_names();  // sorted
// A built-in map name, or a path (anything with '/' or ending in .json).
MapSpec load_map(const std::string& name_or_path);

RobotGeometry load_robot(const std::string& name_or_path = "elspider");

}  // namespace hexplan::io
