#include "http/run_store.h"

#include "http/map_store.h"
#include "io/files.h"

#include <algorithm>
#include <cstdio>
#include <vector>

namespace hexplan::http {

namespace fs = std::filesystem;

bool valid_run_id(const std::string& id) {
  return id.size() == 17 && id[0] == 'r' && id.find_first_not_of("0123456789abcdef", 1) == std::string::npos;
}

void RunStore::save(const json& summary) {
  try {
    const std::string id = summary.at("id").get<std::string>();
    if (!valid_run_id(id)) return;
    std::lock_guard<std::mutex> lock(mu_);
    std::error_code ec;
    fs::create_directories(dir_, ec);
    write_file_durably(path_of(id), dump_json(summary) + "\n");
    // Keep the newest max_saved_runs.
    std::vector<std::pair<fs::file_time_type, fs::path>> files;
    for (const auto& e : fs::directory_iterator(dir_, ec)) {
      const std::string stem = e.path().stem().string();
      if (e.path().extension() == ".json" && valid_run_id(stem)) files.emplace_back(e.last_write_time(ec), e.path());
    }
    if (files.size() > limits_.max_saved_runs) {
      std::sort(files.begin(), files.end());
      for (std::size_t i = 0; i + limits_.max_saved_runs < files.size(); ++i) fs::remove(files[i].second, ec);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hexplan serve: cannot keep the ended run on disk: %s\n", e.what());
  }
}

std::optional<json> RunStore::load(const std::string& id) const {
  if (!valid_run_id(id)) return std::nullopt;
  std::error_code ec;
  const fs::path path = path_of(id);
  if (!fs::is_regular_file(fs::symlink_status(path, ec))) return std::nullopt;
  try {
    json j = io::parse_json(io::read_file(path), id);
    if (j.is_object() && j.value("id", "") == id) return j;
  } catch (const std::exception&) {
  }
  std::fprintf(stderr, "hexplan serve: the saved run %s is corrupt\n", path.c_str());
  throw ApiError(500, "corrupt_run", "the saved run \"" + id + "\" cannot be read (its file is corrupt)");
}

bool RunStore::exists(const std::string& id) const {
  std::error_code ec;
  return fs::exists(fs::symlink_status(path_of(id), ec));
}

}  // namespace hexplan::http
