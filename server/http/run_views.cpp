// What clients see of a run: its summary, the snapshot that starts a stream, the final
// plan and tree, and the release of an ended run's tree (run.h).
#include "http/run.h"

namespace hexplan::http {

json Run::summary(bool with_plan, bool with_tree) const {
  json j = {{"id", id_},
            {"method", method_info(method_).name},
            {"map", map_name_},
            {"mode", step_mode_ ? "step" : "run"},
            {"seed", seed_},
            {"params", io::params_to_json(params_)},
            {"broken_legs", io::broken_to_json(broken_)}};
  std::shared_ptr<const json> plan;
  {
    std::lock_guard<std::mutex> sl(state_mu_);
    j["status"] = run_status_name(status_);
    j["progress"] = progress_;
    j["result"] = result_;
    plan = plan_json_;
  }
  if (with_plan) j["plan"] = plan ? *plan : json(nullptr);
  if (with_tree) {
    std::vector<TreeNodeRecord> tree;
    bool held = false;
    {
      const auto pl = lock_plan();
      if (run_) {
        tree = run_->tree_records();
        held = true;
      }
    }
    j["tree"] = held ? io::tree_to_json(tree) : json(nullptr);
  }
  return j;
}

Run::SnapshotParts Run::snapshot() const {
  SnapshotParts out;
  auto tree = std::make_shared<std::vector<TreeNodeRecord>>();
  std::vector<StateRecord> states;
  FaultSchedule faults;
  double swing_clearance = 0;
  json root = nullptr, master = json::array();
  bool released = false;
  {
    const auto pl = lock_plan();
    out.seq = log_.last_seq();
    if (run_) {
      *tree = run_->tree_records();
      if (run_->search_root() != kNoNode) root = run_->search_root();
      for (std::uint32_t n : run_->master_branch()) master.push_back(n);
      for (const HexState& s : run_->committed()) states.push_back(run_->record(s));
      faults = run_->request().schedule();
      swing_clearance = run_->request().robot.swing_clearance;
    } else {
      released = true;
      root = final_root_;
      states = final_plan_.states;
      faults = final_plan_.faults;
      swing_clearance = final_plan_.robot.swing_clearance;
    }
  }
  out.nodes = std::move(tree);
  out.head = "\"run\":";
  out.head += dump_json(summary(false, false));
  out.head += ",\"nodes\":[";
  std::string& t = out.tail;
  t = "],\"root\":" + dump_json(root);
  t += ",\"master_branch\":" + dump_json(master);
  t += ",\"states\":[";
  for (std::size_t k = 0; k < states.size(); ++k) {
    if (k) t += ',';
    t += dump_json(io::state_to_json(states[k]));
  }
  t += "],\"gait\":[";
  for (std::size_t k = 1; k < states.size(); ++k) {
    if (k > 1) t += ',';
    t += dump_json(gait_row_json(static_cast<int>(k), states[k], broken_during(faults, static_cast<int>(k))));
  }
  t += "],\"swing_profile\":" + dump_json(io::swing_profile_to_json(swing_profile(swing_clearance)));
  t += ",\"tree_released\":";
  t += released ? "true" : "false";
  return out;
}

std::shared_ptr<const std::vector<TreeNodeRecord>> Run::tree_copy() const {
  const auto pl = lock_plan();
  if (!run_) return nullptr;
  return std::make_shared<const std::vector<TreeNodeRecord>>(run_->tree_records());
}

std::uint64_t Run::tree_size() const {
  std::lock_guard<std::mutex> sl(state_mu_);
  if (progress_.is_object() && progress_.contains("tree_size") && progress_["tree_size"].is_number_integer())
    return progress_["tree_size"].get<std::uint64_t>();
  return retained_;
}

void Run::release_tree() {
  const auto pl = lock_plan();
  if (!ended_ || !run_) return;
  run_.reset();
  events_.attach(nullptr);
  std::lock_guard<std::mutex> sl(state_mu_);
  retained_ = 0;
}

bool Run::final_plan(Plan& plan, std::vector<TreeNodeRecord>* tree) const {
  const auto pl = lock_plan();
  if (!ended_ || final_plan_.states.empty()) return false;  // running, or failed
  plan = final_plan_;
  if (tree) *tree = run_ ? run_->tree_records() : std::vector<TreeNodeRecord>{};
  return true;
}

}  // namespace hexplan::http
