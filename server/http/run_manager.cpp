#include "http/run_manager.h"

#include "http/memory.h"

#include <sys/random.h>

#include <cerrno>
#include <cstdio>
#include <vector>

namespace hexplan::http {

namespace {
// A run id: "r" and 16 hex digits of the operating system's randomness (getrandom), so
// ids cannot be guessed from one another and do not repeat after a restart. Ids are not
// part of planning: the plan of a run depends only on its request and seed.
std::string random_run_id() {
  std::uint64_t bits = 0;
  std::size_t got = 0;
  while (got < sizeof bits) {
    const ssize_t n = ::getrandom(reinterpret_cast<char*>(&bits) + got, sizeof bits - got, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error("getrandom failed: no source of run ids");
    got += static_cast<std::size_t>(n);
  }
  char buf[20];
  std::snprintf(buf, sizeof buf, "r%016llx", static_cast<unsigned long long>(bits));
  return buf;
}
}  // namespace

std::shared_ptr<Run> RunManager::create(RunSpec spec) {
  std::uint64_t number = 0;
  std::string id;
  std::vector<std::shared_ptr<Run>> dropped;  // freed (and the memory returned) outside the lock
  const std::uint64_t reservation =
      method_info(spec.request.method).search
          ? live_tree_bytes(limits_, static_cast<std::uint64_t>(spec.request.params.max_nodes))
          : 0;
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (shut_down_) throw ApiError(503, "unavailable", "the server is stopping");
    housekeeping_locked(dropped);
    int active = creating_;
    std::uint64_t reserved = creating_bytes_;
    for (const auto& [n, run] : runs_) {
      active += run->ended() ? 0 : 1;
      reserved += run->reserved_tree_bytes();
    }
    if (active >= limits_.max_active_runs)
      throw ApiError(429, "too_many_runs",
                     "already " + std::to_string(active) + " active runs (the limit is " +
                         std::to_string(limits_.max_active_runs) + "); cancel one or wait for one to finish");
    // The search trees of active runs, at what a node of a live tree costs (measured,
    // Limits::live_tree_node_bytes), stay within Limits::live_tree_bytes.
    if (reserved + reservation > limits_.live_tree_bytes)
      throw ApiError(429, "too_many_runs",
                     "params.max_nodes: the active runs' search trees may already take " + std::to_string(reserved >> 20) +
                         " MiB and this one " + std::to_string(reservation >> 20) + " MiB more (" +
                         std::to_string(limits_.live_tree_node_bytes) + " bytes a node); the server holds at most " +
                         std::to_string(limits_.live_tree_bytes >> 20) +
                         " MiB of live search trees: lower max_nodes, or cancel a run or wait for one to finish",
                     "params.max_nodes");
    number = next_++;
    ++creating_;
    creating_bytes_ += reservation;
    do {
      id = random_run_id();
    } while (find_locked(id) || (store_ && store_->exists(id)));
  }
  std::shared_ptr<Run> run;
  try {
    std::function<void(const json&)> keep;
    if (store_) keep = [store = store_](const json& summary) { store->save(summary); };
    run = std::make_shared<Run>(id, std::move(spec), limits_, std::move(keep));
  } catch (const std::invalid_argument& e) {
    std::lock_guard<std::mutex> lock(mu_);
    --creating_;
    creating_bytes_ -= reservation;
    throw unprocessable("map", e.what());
  } catch (...) {
    std::lock_guard<std::mutex> lock(mu_);
    --creating_;
    creating_bytes_ -= reservation;
    throw;
  }
  {
    std::lock_guard<std::mutex> lock(mu_);
    --creating_;
    creating_bytes_ -= reservation;
    runs_[number] = run;
  }
  release(dropped);
  return run;
}

void RunManager::release(std::vector<std::shared_ptr<Run>>& dropped) {
  const bool any = !dropped.empty() || trees_released_.exchange(false);
  dropped.clear();  // the last reference, unless a request still holds the run
  if (any) return_free_memory();
}

std::shared_ptr<Run> RunManager::get(const std::string& id) {
  std::vector<std::shared_ptr<Run>> dropped;
  std::shared_ptr<Run> run;
  {
    std::lock_guard<std::mutex> lock(mu_);
    housekeeping_locked(dropped);
    run = find_locked(id);
  }
  release(dropped);
  if (run) return run;
  throw not_found("no run \"" + id + "\" (runs are kept " + std::to_string(limits_.finished_ttl.count() / 60) +
                  " minutes after they end)");
}

bool RunManager::has(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mu_);
  return find_locked(id) != nullptr;
}

std::optional<json> RunManager::saved(const std::string& id) const {
  if (!store_) return std::nullopt;
  return store_->load(id);
}

std::shared_ptr<Run> RunManager::find_locked(const std::string& id) const {
  for (const auto& [n, run] : runs_)
    if (run->id() == id) return run;
  return nullptr;
}

json RunManager::list() {
  std::vector<std::shared_ptr<Run>> runs, dropped;
  {
    std::lock_guard<std::mutex> lock(mu_);
    housekeeping_locked(dropped);
    for (auto it = runs_.rbegin(); it != runs_.rend(); ++it) runs.push_back(it->second);
  }
  release(dropped);
  json out = json::array();
  for (const auto& r : runs) {
    const json s = r->summary();
    out.push_back({{"id", s["id"]}, {"method", s["method"]}, {"map", s["map"]}, {"status", s["status"]},
                   {"mode", s["mode"]}, {"progress", s["progress"]}});
  }
  return out;
}

int RunManager::active() const {
  std::lock_guard<std::mutex> lock(mu_);
  int n = 0;
  for (const auto& [k, run] : runs_) n += run->ended() ? 0 : 1;
  return n;
}

void RunManager::housekeeping_locked(std::vector<std::shared_ptr<Run>>& dropped) {
  const auto now = Run::Clock::now();
  // Abandoned paused runs end: no request about them for idle_ttl and no stream watching.
  // A paused run's worker is parked, so its cancel is immediate (it never waits out
  // control_wait: no iteration is in progress).
  for (const auto& [n, run] : runs_)
    if (run->status() == RunStatus::Paused && run->streams() == 0 && now - run->last_touched() > limits_.idle_ttl)
      run->cancel();
  // Ended runs: newest first, keep max_finished_runs within finished_ttl, and trees up to
  // retained_tree_nodes.
  int kept = 0;
  std::uint64_t nodes = 0;
  for (auto it = runs_.rbegin(); it != runs_.rend();) {
    Run& run = *it->second;
    if (!run.ended()) {
      ++it;
      continue;
    }
    if (kept >= limits_.max_finished_runs || now - run.ended_at() > limits_.finished_ttl) {
      dropped.push_back(it->second);
      it = decltype(it)(runs_.erase(std::next(it).base()));
      continue;
    }
    ++kept;
    nodes += run.retained_nodes();
    if (nodes > limits_.retained_tree_nodes) {
      nodes -= run.retained_nodes();
      if (run.retained_nodes() > 0) trees_released_ = true;
      run.release_tree();
    }
    ++it;
  }
}

void RunManager::shutdown() {
  std::vector<std::shared_ptr<Run>> runs;
  {
    std::lock_guard<std::mutex> lock(mu_);
    shut_down_ = true;
    for (const auto& [n, run] : runs_) runs.push_back(run);
  }
  for (const auto& r : runs) r->request_cancel();  // every run stops at once, not one after another
  for (const auto& r : runs) {
    r->shutdown();
    r->log().wake_all();
  }
}

}  // namespace hexplan::http
