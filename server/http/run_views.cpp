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

std::string Run::snapshot(std::uint64_t& seq) const {
  std::vector<TreeNodeRecord> tree;
  std::vector<StateRecord> states;
  json root = nullptr, master = json::array();
  bool released = false;
  {
    const auto pl = lock_plan();
    seq = log_.last_seq();
    if (run_) {
      tree = run_->tree_records();
      if (run_->search_root() != kNoNode) root = run_->search_root();
      for (std::uint32_t n : run_->master_branch()) master.push_back(n);
      for (const HexState& s : run_->committed()) states.push_back(run_->record(s));
    } else {
      released = true;
      root = final_root_;
      states = final_plan_.states;
    }
  }
  std::string out = "\"run\":";
  out += dump_json(summary(false, false));
  out += ",\"nodes\":[";
  for (std::size_t i = 0; i < tree.size(); ++i) {
    const TreeNodeRecord& r = tree[i];
    if (i) out += ',';
    out += '{';
    out += node_members(r.id, r.parent, r.depth, r.support, r.step, r.advance, r.x, r.y, r.visits, r.value);
    out += '}';
  }
  out += "],\"root\":" + dump_json(root);
  out += ",\"master_branch\":" + dump_json(master);
  out += ",\"states\":[";
  for (std::size_t k = 0; k < states.size(); ++k) {
    if (k) out += ',';
    out += dump_json(io::state_to_json(states[k]));
  }
  out += "],\"gait\":[";
  for (std::size_t k = 1; k < states.size(); ++k) {
    if (k > 1) out += ',';
    out += dump_json(gait_row_json(static_cast<int>(k), states[k]));
  }
  out += "],\"tree_released\":";
  out += released ? "true" : "false";
  return out;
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
