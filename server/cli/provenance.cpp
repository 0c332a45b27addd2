#include "cli/provenance.h"

#include "hexplan_commit.h"  // generated: HEXPLAN_COMMIT (cmake/commit.cmake)

#include <ctime>
#include <fstream>
#include <thread>
#include <unistd.h>

namespace hexplan::cli {

std::string hexplan_version() { return HEXPLAN_VERSION; }
std::string hexplan_commit() { return HEXPLAN_COMMIT; }

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(" \t", colon + 1));
    }
  return "unknown";
}

std::string utc_now_iso() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

namespace {
std::string compiler() {
#if defined(__clang__)
  return std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
  return std::string("gcc ") + __VERSION__;
#else
  return "unknown";
#endif
}
}  // namespace

io::json provenance(const std::vector<std::string>& command_line) {
  char host[256] = {0};
  if (::gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  std::string command;
  for (const std::string& a : command_line) command += (command.empty() ? "" : " ") + a;
  return {{"hexplan_version", hexplan_version()},
          {"commit", hexplan_commit()},
          {"command", command},
          {"host", host},
          {"cpu_model", cpu_model()},
          {"cores", std::thread::hardware_concurrency()},
          {"compiler", compiler()},
          {"date", utc_now_iso()}};
}

}  // namespace hexplan::cli
