#pragma once
// Ended runs kept on disk, next to the user's maps (maps_dir/.runs/<id>.json), so a link
// to a run still opens after the server restarts: the run's summary with its plan (as
// GET /api/runs/{id} answers it; the search tree is not kept). Written atomically when a
// run ends; at most Limits::max_saved_runs files, the oldest deleted first.
#include "http/errors.h"
#include "http/limits.h"

#include <filesystem>
#include <mutex>
#include <optional>

namespace hexplan::http {

class RunStore {
public:
  RunStore(std::filesystem::path dir, const Limits& limits) : dir_(std::move(dir)), limits_(limits) {}

  // Saves an ended run's summary (with "id" and "plan"). Failures are logged, not thrown:
  // the run itself is unaffected.
  void save(const json& summary);
  // The saved summary of run `id`, if any (ids that are not run ids are never looked up).
  std::optional<json> load(const std::string& id) const;
  bool exists(const std::string& id) const;

private:
  std::filesystem::path path_of(const std::string& id) const { return dir_ / (id + ".json"); }
  std::filesystem::path dir_;
  const Limits& limits_;
  std::mutex mu_;
};

// "r" and 16 lower-case hex digits.
bool valid_run_id(const std::string& id);

}  // namespace hexplan::http
