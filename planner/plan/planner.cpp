#include "plan/planner.h"

#include "gait/hex_domain.h"
#include "gait/periodic_gait.h"
#include "search/fast_mcts.h"
#include "search/parallel_sliding_mcts.h"
#include "search/sliding_mcts.h"
#include "search/standard_mcts.h"

#include <stdexcept>

namespace hexplan {

const std::vector<MethodInfo>& method_registry() {
  static const std::vector<MethodInfo> methods = {
      {Method::Tripod, "tripod", "Tripod gait", false,
       "Periodic: the two tripods alternate, step = MS, the expert's foothold rule, no fault tolerance."},
      {Method::Wave, "wave", "Wave gait", false,
       "Periodic: one leg swings at a time (L3 L2 L1 L4 L5 L6), step = MS, no fault tolerance."},
      {Method::FreeGait, "free-gait", "Free fault-tolerant gait", false,
       "The expert: best support state by 0.7 MS + 0.3 SM, legs without a foothold held up."},
      {Method::Mcts, "mcts", "Standard MCTS", true,
       "UCB1 with pass/not-pass random rollouts to a horizon SH; a fresh tree per committed step. Slow by design."},
      {Method::FastMctsRandom, "fast-mcts-random", "Fast-MCTS (Random)", true,
       "Expand all children, roll out each randomly to the end, keep the farthest as the master branch, backtrack."},
      {Method::FastMctsExpert, "fast-mcts-expert", "Fast-MCTS (Expert)", true,
       "Fast-MCTS with the free fault-tolerant gait as its rollout policy."},
      {Method::SlidingMcts, "sliding-mcts", "Sliding-MCTS", true,
       "N_Samp UCB samples per decision scored by J, max backup, then the root slides to its best child."},
  };
  return methods;
}

const MethodInfo& method_info(Method m) {
  for (const MethodInfo& info : method_registry())
    if (info.method == m) return info;
  throw std::logic_error("unknown method");
}

std::optional<Method> method_from_name(const std::string& name) {
  for (const MethodInfo& info : method_registry())
    if (name == info.name) return info.method;
  return std::nullopt;
}

const char* status_name(PlanStatus s) {
  switch (s) {
    case PlanStatus::Running: return "running";
    case PlanStatus::Goal: return "goal";
    case PlanStatus::Stuck: return "stuck";
    case PlanStatus::Budget: return "budget";
    case PlanStatus::Cancelled: return "cancelled";
  }
  return "unknown";
}

namespace {
std::vector<Vec2> start_pad(const Robot& robot, const MapSpec& map) {
  std::vector<Vec2> pad;
  for (int i = 0; i < kLegs; ++i) pad.push_back(robot.nominal_foothold(i, map.start, map.start_yaw));
  return pad;
}
// The state a plan's record k stands for: each foot on the ground on the foothold at its
// position (the record was written from it, so the match is exact up to rounding).
HexState restore_state(const TransitionModel& model, const StateRecord& r, int k) {
  HexState x;
  x.body = r.body;
  x.step = r.step;
  x.margin = r.margin;
  x.advance = model.advance_of(r.body);
  x.support = r.support.value_or(0);
  x.index = static_cast<std::uint16_t>(std::min(k, 65535));
  x.broken = model.faults().at(k);
  x.replaced = k > 0 && r.step < model.params().progress_eps;
  for (int i = 0; i < kLegs; ++i) {
    x.foot[i] = kNoFoothold;
    if (!has_leg(r.contact, i)) continue;
    x.foot[i] = model.terrain().find(r.feet[i], 1e-6);
    if (x.foot[i] == kNoFoothold)
      throw std::invalid_argument("continue: state " + std::to_string(k) + ": the foot of L" + std::to_string(i + 1) +
                                  " is on no foothold of the map");
  }
  return x;
}
}  // namespace

struct PlanRun::Impl {
  Impl(const PlanRequest& rq, EventSink* sink)
      : robot(rq.robot),
        terrain(rq.map, start_pad(robot, rq.map)),
        model(robot, terrain, rq.params, rq.schedule()),
        domain(model, rq.method == Method::FastMctsExpert ? RolloutPolicy::Expert : RolloutPolicy::Random) {
    std::vector<HexState> earlier;  // a continued plan's states before the start
    for (std::size_t k = 0; k + 1 < rq.prefix.size(); ++k)
      earlier.push_back(restore_state(model, rq.prefix[k], static_cast<int>(k)));
    const HexState start = rq.prefix.empty() ? model.start_state()
                                             : restore_state(model, rq.prefix.back(), static_cast<int>(earlier.size()));
    std::vector<SupportOption> options;
    model.feasible_supports(start, options, false);
    if (options.empty()) {
      // A run that ends before its first iteration: the plan is the start.
      run = std::make_unique<GaitRun>(domain, model, GaitKind::Free, rq.params, start, sink,
                                      Stop(StopReason::CannotStand, {0, 0, model.infeasibility_reason(start)}));
    } else {
      run = make_run(rq, start, sink);
    }
    run->prepend_committed(earlier);
  }

  std::unique_ptr<SearchRun<HexDomain>> make_run(const PlanRequest& rq, const HexState& start, EventSink* sink) {
    switch (rq.method) {
      case Method::Tripod: return std::make_unique<GaitRun>(domain, model, GaitKind::Tripod, rq.params, start, sink);
      case Method::Wave: return std::make_unique<GaitRun>(domain, model, GaitKind::Wave, rq.params, start, sink);
      case Method::FreeGait: return std::make_unique<GaitRun>(domain, model, GaitKind::Free, rq.params, start, sink);
      case Method::Mcts: return std::make_unique<StandardMcts<HexDomain>>(domain, rq.params, rq.seed, start, sink);
      case Method::FastMctsRandom:
      case Method::FastMctsExpert:
        return std::make_unique<FastMcts<HexDomain>>(domain, rq.params, rq.seed, start, sink);
      case Method::SlidingMcts:
        if (rq.params.threads > 1) {
          // Root parallel: one transition model (scratch buffers) and domain per thread.
          std::vector<const HexDomain*> domains{&domain};
          for (int t = 1; t < rq.params.threads; ++t) {
            worker_models.push_back(std::make_unique<TransitionModel>(robot, terrain, rq.params, rq.schedule()));
            worker_domains.push_back(std::make_unique<HexDomain>(*worker_models.back(), RolloutPolicy::Random));
            domains.push_back(worker_domains.back().get());
          }
          return std::make_unique<ParallelSlidingMcts<HexDomain>>(domains, rq.params, rq.seed, start, sink);
        }
        return std::make_unique<SlidingMcts<HexDomain>>(domain, rq.params, rq.seed, start, sink);
    }
    throw std::logic_error("unknown method");
  }

  Robot robot;
  Terrain terrain;
  TransitionModel model;
  HexDomain domain;
  std::vector<std::unique_ptr<TransitionModel>> worker_models;  // threads > 1
  std::vector<std::unique_ptr<HexDomain>> worker_domains;
  // The run of the method: an MCTS configuration or a gait, behind the same interface.
  std::unique_ptr<SearchRun<HexDomain>> run;
  std::chrono::steady_clock::duration elapsed{};
};

PlanRun::PlanRun(PlanRequest request, EventSink* sink) : request_(std::move(request)) {
  impl_ = std::make_unique<Impl>(request_, sink);
}

PlanRun::~PlanRun() = default;

bool PlanRun::finished() const { return impl_->run->finished(); }

bool PlanRun::iterate() {
  Impl& m = *impl_;
  SearchRun<HexDomain>& run = *m.run;
  if (run.finished()) return false;
  if (cancel_requested_) {
    run.stop_now(StopReason::Cancelled);
    return false;
  }
  const auto t0 = std::chrono::steady_clock::now();
  run.iterate();
  m.elapsed += std::chrono::steady_clock::now() - t0;
  const double limit = request_.params.time_limit_s;
  if (!run.finished() && limit > 0 && std::chrono::duration<double>(m.elapsed).count() >= limit)
    run.stop_now(StopReason::TimeLimit);
  return !run.finished();
}

const Robot& PlanRun::robot() const { return impl_->robot; }
const Terrain& PlanRun::terrain() const { return impl_->terrain; }
const TransitionModel& PlanRun::model() const { return impl_->model; }
const std::vector<HexState>& PlanRun::committed() const { return impl_->run->committed(); }

StateRecord PlanRun::record(const HexState& s) const {
  const TransitionModel& model = impl_->model;
  StateRecord r;
  r.body = s.body;
  r.yaw = model.yaw();
  for (int i = 0; i < kLegs; ++i) r.feet[i] = model.foot_position(s, i);
  r.contact = s.contact();
  r.fault = static_cast<LegMask>(kAllLegs & ~r.contact);
  if (s.support) r.support = s.support;
  r.step = s.step;
  r.margin = s.margin;
  return r;
}

RunProgress PlanRun::progress() const {
  const SearchRun<HexDomain>& run = *impl_->run;
  RunProgress p;
  const auto& states = run.committed();
  p.steps = static_cast<int>(states.size()) - 1;
  p.advance = states.back().advance;
  p.frontier = p.advance;
  p.iterations = run.iterations();
  p.nodes = run.nodes_created();
  p.tree_size = run.tree().size();
  p.tree_bytes = run.tree().bytes();
  for (std::size_t i = 0; i < run.tree().size(); ++i)
    p.frontier = std::max(p.frontier, run.tree()[static_cast<std::uint32_t>(i)].reach);
  return p;
}

Plan PlanRun::plan() const {
  const Impl& m = *impl_;
  const SearchRun<HexDomain>& run = *m.run;
  Plan plan;
  plan.method = request_.method;
  plan.seed = request_.seed;
  plan.params = request_.params;
  plan.robot = request_.robot;
  plan.map = m.terrain.spec();
  plan.faults = request_.schedule();
  plan.broken = plan.faults.at(0);
  const auto& states = run.committed();
  for (const HexState& s : states) plan.states.push_back(record(s));
  PlanResult& r = plan.result;
  r.stop = run.stop().reason;
  r.status = run.status();
  r.reason = run.reason();
  r.steps = static_cast<int>(states.size()) - 1;
  r.advance = states.back().advance;
  r.reached_goal = m.model.at_goal(states.back());
  r.avg_step_length = r.steps > 0 ? r.advance / r.steps : 0.0;
  double sum = 0;
  for (std::size_t k = 1; k < states.size(); ++k) sum += states[k].margin;
  r.mean_margin = r.steps > 0 ? sum / r.steps : states.front().margin;
  r.planning_time_s = std::chrono::duration<double>(m.elapsed).count();
  r.time_per_step_ms = r.steps > 0 ? 1000.0 * r.planning_time_s / r.steps : 0.0;
  r.nodes = run.nodes_created();
  r.rollouts = run.rollouts();
  r.iterations = run.iterations();
  return plan;
}

void PlanRun::release_search_memory() {
  if (finished()) impl_->run->release_untried();
}

std::vector<TreeNodeRecord> PlanRun::tree_records() const {
  std::vector<TreeNodeRecord> out;
  const SearchRun<HexDomain>& run = *impl_->run;
  const auto& tree = run.tree();
  out.reserve(tree.size());
  for (std::uint32_t i = 0; i < tree.size(); ++i) {
    const auto& n = tree[i];
    TreeNodeRecord r;
    r.id = i;
    r.parent = n.parent;
    r.depth = n.depth;
    r.visits = n.visits;
    r.value = run.node_value(i);  // the configuration's value semantics (search/mcts_core.h)
    r.step = n.state.step;
    r.advance = n.state.advance;
    r.support = n.state.support;
    r.x = n.state.body.x();
    r.y = n.state.body.y();
    out.push_back(r);
  }
  if (out.empty()) return out;
  for (std::uint32_t n = run.plan_end(); n != kNoNode && n < out.size(); n = tree[n].parent) out[n].on_plan = true;
  return out;
}

std::uint32_t PlanRun::search_root() const { return impl_->run->root(); }

std::vector<std::uint32_t> PlanRun::master_branch() const { return impl_->run->master_branch(); }

std::optional<HexState> PlanRun::node_state(std::uint32_t node) const {
  const SearchRun<HexDomain>& run = *impl_->run;
  if (node >= run.tree().size()) return std::nullopt;
  return run.tree()[node].state;
}

Plan make_plan(const PlanRequest& request) {
  PlanRun run(request);
  run.run_to_end();
  return run.plan();
}

}  // namespace hexplan
