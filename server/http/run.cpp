#include "http/run.h"

#include "http/memory.h"

#include <cstdio>

namespace hexplan::http {

namespace {
double seconds(std::chrono::steady_clock::duration d) { return std::chrono::duration<double>(d).count(); }
constexpr auto kSlice = std::chrono::milliseconds(5);   // iterations per plan-lock hold
}  // namespace

const char* run_status_name(RunStatus s) {
  switch (s) {
    case RunStatus::Running: return "running";
    case RunStatus::Paused: return "paused";
    case RunStatus::Finished: return "finished";
    case RunStatus::Cancelled: return "cancelled";
    case RunStatus::Error: return "error";
  }
  return "error";
}

Run::Run(std::string id, RunSpec spec, const Limits& limits, std::function<void(const json&)> on_end)
    : id_(std::move(id)),
      limits_(limits),
      map_name_(spec.map_name),
      step_mode_(spec.step_mode),
      log_(limits.log_events, limits.log_bytes),
      events_(log_),
      method_(spec.request.method),
      seed_(spec.request.seed),
      params_(spec.request.params),
      broken_(spec.request.broken),
      touched_(Clock::now()),
      on_end_(std::move(on_end)) {
  bool ended = false;
  {
    std::lock_guard<std::mutex> pl(plan_mu_);
    run_ = std::make_unique<PlanRun>(std::move(spec.request), &events_);
    events_.attach(run_.get());
    progress_ = progress_json(run_->progress(), 0);
    if (run_->finished()) end_locked();  // e.g. the robot cannot stand
    ended = ended_;
  }
  if (!ended && !step_mode_) {
    status_ = RunStatus::Running;
    worker_running_ = true;
    worker_ = std::thread(&Run::worker_loop, this);
  }
}

Run::~Run() {
  cancel_ = true;
  {
    std::lock_guard<std::mutex> sl(state_mu_);
  }
  state_cv_.notify_all();
  if (worker_.joinable()) worker_.join();
}

RunStatus Run::status() const {
  std::lock_guard<std::mutex> sl(state_mu_);
  return status_;
}

bool Run::ended() const {
  const RunStatus s = status();
  return s == RunStatus::Finished || s == RunStatus::Cancelled || s == RunStatus::Error;
}

void Run::touch() {
  std::lock_guard<std::mutex> sl(state_mu_);
  touched_ = Clock::now();
}

Run::Clock::time_point Run::ended_at() const {
  std::lock_guard<std::mutex> sl(state_mu_);
  return ended_at_;
}

Run::Clock::time_point Run::last_touched() const {
  std::lock_guard<std::mutex> sl(state_mu_);
  return touched_;
}

std::uint64_t Run::retained_nodes() const {
  std::lock_guard<std::mutex> sl(state_mu_);
  return retained_;
}

std::uint64_t Run::reserved_tree_bytes() const {
  if (!method_info(method_).search || ended()) return 0;
  return live_tree_bytes(limits_, static_cast<std::uint64_t>(params_.max_nodes));
}

// ---- iterating (plan lock held) ----

bool Run::iterate_locked(bool verbose) {
  events_.set_verbose(verbose);
  const auto t0 = Clock::now();
  const bool more = run_->iterate();
  planning_ += Clock::now() - t0;
  ++iterations_;
  if (verbose) events_.iteration(iterations_);
  return more;
}

void Run::publish_progress_locked() {
  json p = progress_json(run_->progress(), seconds(planning_));
  events_.progress(p);
  std::lock_guard<std::mutex> sl(state_mu_);
  progress_ = std::move(p);
}

void Run::end_locked() {
  if (ended_) return;
  ended_ = true;
  bool cancel_accepted = false;
  {
    // From here on a cancel is no longer accepted (cancel() waits for the end instead).
    std::lock_guard<std::mutex> sl(state_mu_);
    ending_ = true;
    cancel_accepted = cancel_;
  }
  events_.flush_updates();
  final_plan_ = run_->plan();
  if (cancel_accepted && final_plan_.result.status != PlanStatus::Cancelled) {
    // The cancel came during the iteration that ended the run: it still ends cancelled
    // (the client was told its cancel was accepted); the plan is what that iteration left.
    PlanResult& r = final_plan_.result;
    r.stop = StopReason::CancelledAtEnd;
    r.status = stop_status(r.stop);
    r.reason = stop_message(r.stop, {0, 0, r.reason});
  }
  final_root_ = run_->search_root() == kNoNode ? json(nullptr) : json(run_->search_root());
  // The tree is only read from now on: drop what further search would need (its untried
  // successors, ~85% of a live tree's bytes). The thread that ended the run returns the
  // freed memory to the system once it holds no lock (worker_loop, step).
  run_->release_search_memory();
  auto plan_json = std::make_shared<const json>(io::plan_to_json(final_plan_));
  const json result = io::result_to_json(final_plan_.result);
  const RunStatus status = final_plan_.result.status == PlanStatus::Cancelled ? RunStatus::Cancelled : RunStatus::Finished;
  publish_progress_locked();
  {
    // The summary holds the final status and plan before any stream sees `finished`, so
    // a client that asks for the plan on that event always gets it.
    std::lock_guard<std::mutex> sl(state_mu_);
    status_ = status;
    result_ = result;
    plan_json_ = std::move(plan_json);
    ended_at_ = Clock::now();
    retained_ = run_->progress().tree_size;
  }
  const std::uint64_t seq = events_.finished(run_status_name(status), result);
  log_.close(seq);
  log_.shrink(limits_.finished_log_events, limits_.finished_log_bytes);
  state_cv_.notify_all();
  if (on_end_) on_end_(summary(true, false));
}

void Run::cancel_locked() {
  if (ended_) return;
  run_->cancel();
  run_->iterate();  // sees the flag: the run ends with status cancelled
  end_locked();
}

void Run::fail_locked(const char* what) {
  std::fprintf(stderr, "hexplan serve: run %s failed: %s\n", id_.c_str(), what);
  ended_ = true;
  {
    std::lock_guard<std::mutex> sl(state_mu_);
    ending_ = true;
  }
  json result = nullptr;
  try {
    if (run_) result = io::result_to_json(run_->plan().result);
  } catch (...) {
  }
  {
    std::lock_guard<std::mutex> sl(state_mu_);
    if (status_ == RunStatus::Running || status_ == RunStatus::Paused) {
      status_ = RunStatus::Error;
      result_ = result;
      ended_at_ = Clock::now();
    }
  }
  if (!log_.closed()) {  // after the status, as in end_locked
    events_.error("internal", "the planner failed on this run (see the server log)");
    log_.close(events_.finished("error", result));
  }
  state_cv_.notify_all();
}

void Run::worker_loop() {
  worker_body();
  {
    std::lock_guard<std::mutex> sl(state_mu_);
    worker_running_ = false;
  }
  state_cv_.notify_all();
  // The worker ends with its run (ended, or stopped for a server stop): what the search
  // freed goes back to the system (no lock held here).
  return_free_memory();
}

void Run::worker_body() {
  auto last_flush = Clock::now();
  auto last_progress = last_flush;
  std::unique_lock<std::mutex> pl(plan_mu_, std::defer_lock);
  try {
    while (true) {
      pl.lock();
      if (ended_) return;
      if (cancel_) return cancel_locked();
      if (pause_) {
        events_.flush_updates();
        publish_progress_locked();
        log_.flush_now();
        pl.unlock();
        // Parked: whenever pause_ holds, the status says Paused, re-checked on every
        // wake-up (a resume followed at once by a pause may come before this thread runs).
        std::unique_lock<std::mutex> sl(state_mu_);
        while (pause_ && !cancel_) {
          if (status_ == RunStatus::Running) {
            status_ = RunStatus::Paused;
            state_cv_.notify_all();
          }
          state_cv_.wait(sl);
        }
        continue;
      }
      const auto slice_end = Clock::now() + kSlice;
      bool more = true;
      do {
        more = iterate_locked(false);
      } while (more && !cancel_ && !pause_ && Clock::now() < slice_end);
      if (!more) {
        hook("last_iteration");
        return end_locked();
      }
      const auto now = Clock::now();
      if (now - last_flush >= limits_.batch_interval) {
        events_.flush_updates();
        last_flush = now;
      }
      if (now - last_progress >= limits_.progress_interval) {
        publish_progress_locked();
        last_progress = now;
      }
      pl.unlock();
      if (plan_waiters_ > 0) std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
  } catch (const std::exception& e) {
    if (!pl.owns_lock()) pl.lock();
    fail_locked(e.what());
  } catch (...) {
    if (!pl.owns_lock()) pl.lock();
    fail_locked("unknown exception");
  }
}

std::unique_lock<std::mutex> Run::lock_plan() const {
  ++plan_waiters_;
  std::unique_lock<std::mutex> pl(plan_mu_);
  --plan_waiters_;
  return pl;
}

// ---- controls ----

void Run::hook(const char* point) const {
  if (limits_.test_hook) limits_.test_hook(id_, point);
}

void Run::cancel() {
  {
    std::unique_lock<std::mutex> sl(state_mu_);
    touched_ = Clock::now();
    const auto ended_now = [&] { return status_ != RunStatus::Running && status_ != RunStatus::Paused; };
    if (ended_now()) return;
    if (!ending_) cancel_ = true;  // accepted: the run ends cancelled (end_locked reads it)
    // Whoever iterates the run (its worker, paused or not, or a step request) sees cancel_
    // at the next iteration boundary and ends the run there; wait for that, bounded.
    if (worker_running_ || stepping_ || ending_) {
      state_cv_.notify_all();  // wakes a paused worker
      state_cv_.wait_for(sl, limits_.control_wait, ended_now);
      return;
    }
  }
  // Nothing iterates it: end it here (a step request starting meanwhile sees ended_).
  const auto pl = lock_plan();
  if (!ended_) cancel_locked();
}

bool Run::pause() {
  std::unique_lock<std::mutex> sl(state_mu_);
  touched_ = Clock::now();
  if (status_ != RunStatus::Running && status_ != RunStatus::Paused)
    throw conflict("run " + id_ + " has ended (" + run_status_name(status_) + ")");
  if (status_ == RunStatus::Paused) return true;
  pause_ = true;
  state_cv_.notify_all();  // a worker parked by an earlier pause re-checks and shows Paused
  state_cv_.wait_for(sl, limits_.control_wait, [&] { return status_ != RunStatus::Running; });
  if (status_ != RunStatus::Running && status_ != RunStatus::Paused)
    throw conflict("run " + id_ + " has ended (" + run_status_name(status_) + ")");
  return status_ == RunStatus::Paused;
}

void Run::resume() {
  std::unique_lock<std::mutex> sl(state_mu_);
  touched_ = Clock::now();
  if (status_ != RunStatus::Running && status_ != RunStatus::Paused)
    throw conflict("run " + id_ + " has ended (" + run_status_name(status_) + ")");
  if (stepping_) throw conflict("run " + id_ + " is in a step request; resume when it returns");
  pause_ = false;  // also withdraws a pause still waiting for a long iteration
  if (status_ == RunStatus::Running) return;
  status_ = RunStatus::Running;
  if (!worker_.joinable()) {
    worker_running_ = true;
    worker_ = std::thread(&Run::worker_loop, this);
  }
  sl.unlock();
  hook("resumed");
  state_cv_.notify_all();
}

json Run::step(int n) {
  {
    std::lock_guard<std::mutex> sl(state_mu_);
    touched_ = Clock::now();
    if (status_ != RunStatus::Running && status_ != RunStatus::Paused)
      throw conflict("run " + id_ + " has ended (" + run_status_name(status_) + ")");
    if (status_ == RunStatus::Running) throw conflict("run " + id_ + " is running; pause it before stepping");
    if (stepping_) throw conflict("run " + id_ + " is already in a step request");
    stepping_ = true;
  }
  std::uint64_t done = 0;
  {
    std::unique_lock<std::mutex> pl(plan_mu_, std::defer_lock);
    try {
      for (int i = 0; i < n; ++i) {
        pl.lock();
        if (ended_) break;
        if (cancel_) {
          cancel_locked();
          break;
        }
        const bool more = iterate_locked(true);
        if (!more) {
          end_locked();
          break;
        }
        pl.unlock();
      }
      if (!pl.owns_lock()) pl.lock();
      if (!ended_) publish_progress_locked();
      log_.flush_now();
      done = iterations_;
    } catch (const std::exception& e) {
      if (!pl.owns_lock()) pl.lock();
      fail_locked(e.what());
    }
  }
  json out;
  bool ended_now = false;
  {
    std::lock_guard<std::mutex> sl(state_mu_);
    stepping_ = false;
    ended_now = status_ != RunStatus::Running && status_ != RunStatus::Paused;
    out = {{"id", id_}, {"status", run_status_name(status_)}, {"iterations_done", done}, {"progress", progress_}};
  }
  state_cv_.notify_all();
  if (ended_now) return_free_memory();  // as worker_loop: the step that ended the run
  return out;
}

void Run::request_cancel() {
  {
    std::lock_guard<std::mutex> sl(state_mu_);
    if ((status_ != RunStatus::Running && status_ != RunStatus::Paused) || ending_) return;
    cancel_ = true;
  }
  state_cv_.notify_all();
}

void Run::shutdown() {
  cancel();
  if (worker_.joinable()) worker_.join();
}

}  // namespace hexplan::http
