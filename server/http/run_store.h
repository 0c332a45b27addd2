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
  // Removes the temporary files a crash left in `dir` (remove_stale_temporaries).
  RunStore(std::filesystem::path dir, const Limits& limits);

  // Saves an ended run's summary (with "id" and "plan"). Failures are logged, not thrown:
  // the run itself is unaffected.
  void save(const json& summary);
  // The saved summary of run `id`, if any (ids that are not run ids are never looked up),
  // checked as it is read: its id, an ended status, method and map names, and its plan
  // (null, or one the plan reader accepts; an older plan gains its gait chart). A file
  // that fails a check is the server's data, not the request: 500 corrupt_run naming the
  // file and the field.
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
