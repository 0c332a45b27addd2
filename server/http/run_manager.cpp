#include "http/run_manager.h"

#include <vector>

namespace hexplan::http {

namespace {
// "r12" -> 12; 0 when malformed.
std::uint64_t number_of(const std::string& id) {
  if (id.size() < 2 || id.size() > 20 || id[0] != 'r') return 0;
  std::uint64_t n = 0;
  for (std::size_t i = 1; i < id.size(); ++i) {
    if (id[i] < '0' || id[i] > '9') return 0;
    n = n * 10 + static_cast<std::uint64_t>(id[i] - '0');
  }
  return n;
}
}  // namespace

std::shared_ptr<Run> RunManager::create(RunSpec spec) {
  std::uint64_t number = 0;
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (shut_down_) throw ApiError(503, "unavailable", "the server is stopping");
    housekeeping_locked();
    int active = creating_;
    for (const auto& [n, run] : runs_) active += run->ended() ? 0 : 1;
    if (active >= limits_.max_active_runs)
      throw ApiError(429, "too_many_runs",
                     "already " + std::to_string(active) + " active runs (the limit is " +
                         std::to_string(limits_.max_active_runs) + "); cancel one or wait for one to finish");
    number = next_++;
    ++creating_;
  }
  std::shared_ptr<Run> run;
  try {
    run = std::make_shared<Run>("r" + std::to_string(number), std::move(spec), limits_);
  } catch (const std::invalid_argument& e) {
    std::lock_guard<std::mutex> lock(mu_);
    --creating_;
    throw unprocessable("map", e.what());
  } catch (...) {
    std::lock_guard<std::mutex> lock(mu_);
    --creating_;
    throw;
  }
  std::lock_guard<std::mutex> lock(mu_);
  --creating_;
  runs_[number] = run;
  return run;
}

std::shared_ptr<Run> RunManager::get(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  housekeeping_locked();
  auto it = runs_.find(number_of(id));
  if (it == runs_.end()) throw not_found("no run \"" + id + "\" (runs are kept " +
                                         std::to_string(limits_.finished_ttl.count() / 60) + " minutes after they end)");
  return it->second;
}

json RunManager::list() {
  std::vector<std::shared_ptr<Run>> runs;
  {
    std::lock_guard<std::mutex> lock(mu_);
    housekeeping_locked();
    for (auto it = runs_.rbegin(); it != runs_.rend(); ++it) runs.push_back(it->second);
  }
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

void RunManager::housekeeping_locked() {
  const auto now = Run::Clock::now();
  // Abandoned paused runs end: no request about them for idle_ttl and no stream watching
  // (cancel is immediate: nothing iterates a paused run).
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
      it = decltype(it)(runs_.erase(std::next(it).base()));
      continue;
    }
    ++kept;
    nodes += run.retained_nodes();
    if (nodes > limits_.retained_tree_nodes) {
      nodes -= run.retained_nodes();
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
  for (const auto& r : runs) {
    r->shutdown();
    r->log().wake_all();
  }
}

}  // namespace hexplan::http
