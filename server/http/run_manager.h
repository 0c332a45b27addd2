#pragma once
// The runs of the server: creates them (at most Limits::max_active_runs not yet ended:
// the next gets 429), finds them by id (random, see random_run_id), lists them,
// and keeps ended runs for a bounded time and count (dropping their search trees first
// when the trees held exceed Limits::retained_tree_nodes). The search trees of active runs
// are bounded by Limits::live_tree_bytes (each counted at its max_nodes); what dropped runs
// and trees freed goes back to the system (memory.h). A paused run nobody touches (no
// request, no open stream) for Limits::idle_ttl is cancelled, so abandoned step-mode runs
// do not hold a slot forever.
// Bookkeeping runs lazily on create/get/list.
#include "http/run.h"
#include "http/run_store.h"

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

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
  // Drops expired ended runs into `dropped` (freed by release() once mu_ is let go) and
  // releases the oldest kept trees past Limits::retained_tree_nodes.
  void housekeeping_locked(std::vector<std::shared_ptr<Run>>& dropped);
  // Frees `dropped` and, when runs or trees were let go, returns the memory to the system.
  void release(std::vector<std::shared_ptr<Run>>& dropped);
  std::shared_ptr<Run> find_locked(const std::string& id) const;

  const Limits& limits_;
  RunStore* store_;
  mutable std::mutex mu_;
  std::map<std::uint64_t, std::shared_ptr<Run>> runs_;  // by creation number
  std::uint64_t next_ = 1;
  int creating_ = 0;  // runs being built outside the lock (they count against the cap)
  std::uint64_t creating_bytes_ = 0;  // their reserved_tree_bytes, bytes
  std::atomic<bool> trees_released_{false};  // a kept tree was released since the last trim
  bool shut_down_ = false;
};

}  // namespace hexplan::http
