#pragma once
// The runs of the server: creates them (at most Limits::max_active_runs not yet ended:
// the next gets 429), finds them by id (random, see random_run_id), lists them,
// and keeps ended runs for a bounded time and count (dropping their search trees first
// when the trees held exceed Limits::retained_tree_nodes). A paused run nobody touches (no
// request, no open stream) for Limits::idle_ttl is cancelled, so abandoned step-mode runs
// do not hold a slot forever.
// Bookkeeping runs lazily on create/get/list.
#include "http/run.h"
#include "http/run_store.h"

#include <functional>
#include <map>
#include <memory>
#include <mutex>

namespace hexplan::http {

class RunManager {
public:
  // `store` (optional) keeps ended runs on disk; get() falls back to it.
  explicit RunManager(const Limits& limits, RunStore* store = nullptr) : limits_(limits), store_(store) {}
  ~RunManager() { shutdown(); }

  // 429 too_many_runs at the cap; 422 when the planner refuses the request.
  std::shared_ptr<Run> create(RunSpec spec);
  // 404 not_found for an unknown (or dropped) id.
  std::shared_ptr<Run> get(const std::string& id);
  // A run that is not in memory but kept on disk (an earlier server process, or dropped
  // from memory): its saved summary with plan; nullopt when there is none.
  std::optional<json> saved(const std::string& id) const;
  bool has(const std::string& id) const;  // held in memory
  json list();  // newest first
  int active() const;

  // Cancels every run and joins its worker (server stop).
  void shutdown();

private:
  void housekeeping_locked();
  std::shared_ptr<Run> find_locked(const std::string& id) const;

  const Limits& limits_;
  RunStore* store_;
  mutable std::mutex mu_;
  std::map<std::uint64_t, std::shared_ptr<Run>> runs_;  // by creation number
  std::uint64_t next_ = 1;
  int creating_ = 0;  // runs being built outside the lock (they count against the cap)
  bool shut_down_ = false;
};

}  // namespace hexplan::http
