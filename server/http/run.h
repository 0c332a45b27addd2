#pragma once
// One planning run hosted by the server: a PlanRun, its event log, and the controls of
// docs/api.md (run in the background, pause, resume, step, cancel). Every iteration goes
// through PlanRun::iterate(), so a stepped, paused or cancelled run takes exactly the path
// of `hexplan plan` and, with the same seed, gives the same plan.
//
// Threads: a run in `run` mode has a worker thread that iterates in slices of ~5 ms under
// the plan lock; step requests iterate on the HTTP handler's thread, one iteration per
// lock. Controls may come from any thread. Cancel takes effect at the next iteration
// boundary (one iteration, a few ms) and returns once the run has ended.
#include "http/event_log.h"
#include "http/limits.h"
#include "http/run_events.h"
#include "http/validation.h"

#include <atomic>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

namespace hexplan::http {

enum class RunStatus { Running, Paused, Finished, Cancelled, Error };
const char* run_status_name(RunStatus s);  // "running", "paused", "finished", "cancelled", "error"

class Run {
public:
  using Clock = std::chrono::steady_clock;

  // Builds the PlanRun (std::invalid_argument on an impossible request, e.g. a map that
  // resolves to too many footholds). A `run` mode run starts iterating at once.
  // `on_end` (optional) gets the run's summary with its plan once it has ended (to keep it
  // on disk), on the thread that ended it.
  Run(std::string id, RunSpec spec, const Limits& limits, std::function<void(const json&)> on_end = {});
  ~Run();
  Run(const Run&) = delete;
  Run& operator=(const Run&) = delete;

  const std::string& id() const { return id_; }
  RunStatus status() const;
  bool ended() const;
  // {id, method, map, mode, seed, status, params, broken_legs, progress, result} plus, on
  // request, the plan (finished runs) and the tree (while the run holds it).
  json summary(bool with_plan = false, bool with_tree = false) const;

  // Any state; a no-op on an ended run. Returns once the run has ended, or after
  // Limits::control_wait when the current iteration is still going. Once a cancel is
  // accepted (the run had not ended) the run ends `cancelled`, whatever that iteration does.
  void cancel();
  // 409 on an ended run; a no-op on a paused one. True once the run is paused; false when
  // the current iteration outlasted Limits::control_wait (the run pauses at its end).
  bool pause();
  // 409 on an ended run or during a step request; a no-op on a running run (it also
  // withdraws a pause still waiting for its iteration to end).
  void resume();
  // Advances a paused run by n iterations on the calling thread (409 when running, ended
  // or already stepping). Returns {id, status, iterations_done, progress}.
  json step(int n);
  // Asks the run to end cancelled at its next iteration boundary, without waiting.
  void request_cancel();
  // Ends the run for a server stop (cancelled) and joins its worker.
  void shutdown();

  EventLog& log() { return log_; }
  // The snapshot event's members and the seq it describes (docs/api.md "snapshot"), in
  // three parts so that the tree is written piece by piece (big_reads.h): `head` up to and
  // including `"nodes":[`, the tree's records, and `tail` from the `]` that closes them.
  struct SnapshotParts {
    std::uint64_t seq = 0;
    std::string head;
    std::shared_ptr<const std::vector<TreeNodeRecord>> nodes;
    std::string tail;
  };
  SnapshotParts snapshot() const;
  // The tree's records (nullptr once released), and its size as last published.
  std::shared_ptr<const std::vector<TreeNodeRecord>> tree_copy() const;
  std::uint64_t tree_size() const;

  // For the run manager's bookkeeping.
  Clock::time_point ended_at() const;
  Clock::time_point last_touched() const;
  std::uint64_t retained_nodes() const;  // tree nodes held (0 once released)
  // While the run searches: the bytes its tree may grow to (params.max_nodes x
  // Limits::live_tree_node_bytes; 0 for a gait and once ended), counted against
  // Limits::live_tree_bytes by the run manager.
  std::uint64_t reserved_tree_bytes() const;
  void release_tree();                   // an ended run drops its PlanRun, keeping the plan
  void touch();                          // a client looked at or drove the run
  // Open event streams on this run (a watched run is never "abandoned").
  void stream_opened() { ++streams_; }
  void stream_closed() { --streams_; }
  int streams() const { return streams_.load(); }
  // The finished plan and tree (tree empty once released); false while running.
  bool final_plan(Plan& plan, std::vector<TreeNodeRecord>* tree) const;
  // One tree node's state for GET /api/runs/{id}/nodes/{n} (routes_nodes.cpp): 404 for
  // no such node, 409 for a gait or a released tree.
  json node(std::uint32_t n) const;

private:
  void worker_loop();                    // worker_body(), then worker_running_ = false
  void worker_body();
  bool iterate_locked(bool verbose);     // one PlanRun::iterate(); false once finished
  void end_locked();                     // logs progress + finished, caches the plan
  void fail_locked(const char* what);    // an exception from the planner (a bug)
  void publish_progress_locked();        // refreshes the cached progress, logs `progress`
  void cancel_locked();                  // ends the run as cancelled (plan lock held)
  void hook(const char* point) const;    // Limits::test_hook, when set

  const std::string id_;
  const Limits& limits_;
  const std::string map_name_;
  const bool step_mode_;

  // Plan lock: the PlanRun, the sink, the log's appends, the final plan.
  mutable std::mutex plan_mu_;
  // Threads other than the worker waiting for plan_mu_: the worker lets them in between
  // slices (a mutex is not fair; without this a snapshot could wait behind many slices).
  mutable std::atomic<int> plan_waiters_{0};
  std::unique_lock<std::mutex> lock_plan() const;
  EventLog log_;
  RunEvents events_;
  std::unique_ptr<PlanRun> run_;
  // What the run was made from (for summaries, after the PlanRun is released).
  const Method method_;
  const std::uint64_t seed_;
  const Params params_;
  const LegMask broken_;
  std::uint64_t iterations_ = 0;
  Clock::duration planning_{};           // time spent in iterate()
  bool ended_ = false;
  Plan final_plan_;                      // valid once ended_
  json final_root_ = nullptr;            // the search root at the end (snapshots after release)

  // State lock (taken after the plan lock, never before it): status, flags, cached views.
  // The state machine: status_ Running <-> Paused, then one of the ended states, for good.
  //  - only the worker turns Running into Paused, and only while pause_ is set: it re-checks
  //    pause_ every time it wakes, so a pause that arrives before it has woken from the last
  //    one is never lost (a parked worker always shows Paused);
  //  - resume clears pause_ and turns Paused into Running; pause sets pause_; both under
  //    state_mu_, both wake the worker;
  //  - cancel_ is set under state_mu_ and only while the run has not begun to end
  //    (ending_), so an accepted cancel always ends the run `cancelled`.
  mutable std::mutex state_mu_;
  std::condition_variable state_cv_;
  RunStatus status_ = RunStatus::Paused;
  bool stepping_ = false;
  bool ending_ = false;                  // end_locked() has decided how the run ends
  bool worker_running_ = false;          // the worker thread is alive (iterating or paused)
  json progress_;                        // the latest progress object
  json result_ = nullptr;                // the result once ended
  std::shared_ptr<const json> plan_json_;  // the plan JSON once ended
  Clock::time_point ended_at_{}, touched_;
  std::uint64_t retained_ = 0;

  std::function<void(const json&)> on_end_;
  std::atomic<int> streams_{0};
  std::atomic<bool> cancel_{false};
  std::atomic<bool> pause_{false};
  std::thread worker_;
};

}  // namespace hexplan::http
