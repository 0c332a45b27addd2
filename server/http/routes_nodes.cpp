// GET /api/runs/{id}/nodes/{n}: one search-tree node's full state, for the UI's node
// inspector (docs/api.md). Run::node() is defined here so that run.cpp stays about the
// run's life cycle.
#include "http/run.h"
#include "http/server.h"

#include "gait/support_state.h"

namespace hexplan::http {

json Run::node(std::uint32_t n) const {
  const auto pl = lock_plan();
  if (!run_) throw conflict("run " + id_ + " no longer holds its search tree (it was released after the run ended)");
  if (run_->search_root() == kNoNode)
    throw conflict("run " + id_ + " is a gait (" + std::string(method_info(method_).name) + "): it has no search tree");
  const std::optional<HexState> state = run_->node_state(n);
  if (!state) {
    const std::uint64_t size = run_->progress().tree_size;
    throw not_found("run " + id_ + " has no node " + std::to_string(n) + " (its tree holds nodes 0-" +
                    std::to_string(size == 0 ? 0 : size - 1) + ")");
  }
  // O(tree) but only on a click: the record gives the value as the events report it
  // (standard MCTS: X = N_pass / N_visit) and the children.
  const std::vector<TreeNodeRecord> tree = run_->tree_records();
  const TreeNodeRecord& rec = tree[n];
  json children = json::array();
  for (const TreeNodeRecord& r : tree)
    if (r.parent == n) children.push_back(r.id);
  const StateRecord s = run_->record(*state);
  json j = io::state_to_json(s);
  // Which legs are broken in this state (a fault strikes at its step; under the extended
  // preset a broken leg may still stand and carry load, docs/model.md §7.3), and why each
  // leg that is up is up: broken, or no foothold within its reach.
  json broken = json::array(), why = json::array();
  for (int i = 0; i < kLegs; ++i) {
    broken.push_back(has_leg(state->broken, i));
    if (has_leg(s.contact, i)) why.push_back(nullptr);
    else if (has_leg(state->broken, i)) why.push_back("broken");
    else why.push_back("no foothold");
  }
  j["broken"] = broken;
  j["fault_reason"] = why;
  j["id"] = n;
  j["parent"] = rec.parent == kNoNode ? json(nullptr) : json(rec.parent);
  j["depth"] = rec.depth;
  j["visits"] = rec.visits;
  j["value"] = rec.value;
  j["advance"] = rec.advance;
  j["support_state"] = state->support == 0 ? json(nullptr) : json(support_state_string(state->support));
  j["children"] = children;
  j["search_root"] = n == run_->search_root();
  j["on_plan"] = rec.on_plan;
  return j;
}

void add_node_routes(Context& ctx) {
  ctx.http.Get(R"(/api/runs/([^/]+)/nodes/([^/]+))", guarded([&ctx](const httplib::Request& req, httplib::Response& res) {
    const auto run = ctx.runs.get(req.matches[1]);
    const std::string text = req.matches[2];
    if (text.empty() || text.size() > 9 || text.find_first_not_of("0123456789") != std::string::npos)
      throw bad_request("the node must be a whole number (a node id of the run's tree), got \"" + text.substr(0, 20) + "\"", "node");
    run->touch();
    send_json(res, 200, run->node(static_cast<std::uint32_t>(std::stoul(text))));
  }));
}

}  // namespace hexplan::http
