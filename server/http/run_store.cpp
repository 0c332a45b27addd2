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

RunStore::RunStore(fs::path dir, const Limits& limits) : dir_(std::move(dir)), limits_(limits) {
  remove_stale_temporaries(dir_);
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

namespace {

// A saved run's summary as the routes read it: "id" (the file's own), "status" (an ended
// run's), "method" and "map" (strings), "plan" (null for a run that failed, else a
// hexplan.plan/1 the plan reader accepts). A plan saved by an older server has no gait
// chart yet: it is written again, which adds the planner's `gait` and `swing_profile`
// (docs/api.md, "Plans"). io::InputError naming the field otherwise.
json checked_summary(json j, const std::string& id) {
  io::field::expect_object(j, "");
  const json& file_id = io::field::require(j, "", "id");
  if (!file_id.is_string() || file_id.get<std::string>() != id) throw io::InputError("id", "is not \"" + id + "\"");
  const std::string status = io::field::string(io::field::require(j, "", "status"), "status");
  if (status != "finished" && status != "cancelled" && status != "error")
    throw io::InputError("status", "must be the status of an ended run (finished, cancelled or error), got \"" + status + "\"");
  io::field::string(io::field::require(j, "", "method"), "method");
  io::field::string(io::field::require(j, "", "map"), "map");
  json& plan = j["plan"];
  if (!plan.is_null()) {
    if (!plan.is_object()) throw io::InputError("plan", "must be a hexplan.plan/1 object or null");
    Plan decoded;
    try {
      decoded = io::plan_from_json(plan);
    } catch (const io::InputError& e) {  // its fields are the plan's: named from "plan"
      if (e.field().empty()) throw io::InputError("plan", e.message());
      throw io::InputError("plan." + e.field(), e.message().substr(e.field().size() + 2));
    }
    if (!plan.contains("gait")) plan = io::plan_to_json(decoded);
  }
  return j;
}

}  // namespace

std::optional<json> RunStore::load(const std::string& id) const {
  if (!valid_run_id(id)) return std::nullopt;
  std::error_code ec;
  const fs::path path = path_of(id);
  if (!fs::is_regular_file(fs::symlink_status(path, ec))) return std::nullopt;
  std::string why;
  try {
    return checked_summary(io::parse_json(io::read_file(path), "the file"), id);
  } catch (const io::InputError& e) {
    why = e.message();
  } catch (const std::exception& e) {
    why = e.what();
  }
  std::fprintf(stderr, "hexplan serve: the saved run %s is corrupt: %s\n", path.c_str(), why.c_str());
  throw ApiError(500, "corrupt_run",
                 "the saved run \"" + id + "\" cannot be read: its file " + path.string() + " is corrupt (" + why +
                     "); delete the file to forget the run");
}

bool RunStore::exists(const std::string& id) const {
  std::error_code ec;
  return fs::exists(fs::symlink_status(path_of(id), ec));
}

}  // namespace hexplan::http
