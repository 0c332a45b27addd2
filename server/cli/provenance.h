#pragma once
// Where a result came from (docs/sweep.md "Provenance"): the hexplan version and commit, the
// command line, the host, its CPU model and cores, the compiler and the date (UTC).
#include "io/json_codec.h"

#include <string>
#include <vector>

namespace hexplan::cli {

std::string hexplan_version();  // CMake's project(VERSION)
std::string hexplan_commit();   // the build's git commit ("+dirty" when it had local changes), or "unknown"
std::string cpu_model();        // /proc/cpuinfo's "model name", or "unknown"
std::string utc_now_iso();      // 2026-12-22T14:05:00Z

// {"hexplan_version", "commit", "command", "host", "cpu_model", "cores", "compiler", "date"}.
io::json provenance(const std::vector<std::string>& command_line);

}  // namespace hexplan::cli
