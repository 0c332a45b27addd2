#include "plan/planner.h"

#include "gait/hex_domain.h"
#include "search/fast_mcts.h"
#include "search/parallel_sliding_mcts.h"
#include "search/sliding_mcts.h"
#include "search/standard_mcts.h"

#include <deque>
#include <numeric>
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
constexpr std::array<int, kLegs> kWaveOrder = {2, 1, 0, 3, 4, 5};  // L3 L2 L1 L4 L5 L6
}  // namespace

struct PlanRun::Impl {
  Impl(const PlanRequest& rq, EventSink* sink_)
      : robot(rq.robot),
        terrain(rq.map, start_pad(robot, rq.map)),
        model(robot, terrain, rq.params, rq.schedule()),
        domain(model, rq.method == Method::FastMctsExpert ? RolloutPolicy::Expert : RolloutPolicy::Random),
        method(rq.method),
        sink(sink_) {
    std::vector<HexState> earlier;  // a continued plan's states before the start
    for (std::size_t k = 0; k + 1 < rq.prefix.size(); ++k)
      earlier.push_back(restore_state(model, rq.prefix[k], static_cast<int>(k)));
    const HexState start = rq.prefix.empty() ? model.start_state()
                                             : restore_state(model, rq.prefix.back(), static_cast<int>(earlier.size()));
    gait_states = earlier;
    std::vector<SupportOption> options;
    model.feasible_supports(start, options, false);
    if (options.empty()) {
      gait_states.push_back(start);
      stop(PlanStatus::Stuck, "the robot cannot stand: " + model.infeasibility_reason(start));
      return;
    }
    switch (method) {
      case Method::Mcts:
        search = std::make_unique<StandardMcts<HexDomain>>(domain, rq.params, rq.seed, start, sink);
        break;
      case Method::FastMctsRandom:
      case Method::FastMctsExpert:
        search = std::make_unique<FastMcts<HexDomain>>(domain, rq.params, rq.seed, start, sink);
        break;
      case Method::SlidingMcts:
        if (rq.params.threads > 1) {
          // Root parallel: one transition model (scratch buffers) and domain per thread.
          std::vector<const HexDomain*> domains{&domain};
          for (int t = 1; t < rq.params.threads; ++t) {
            worker_models.push_back(std::make_unique<TransitionModel>(robot, terrain, rq.params, rq.schedule()));
            worker_domains.push_back(std::make_unique<HexDomain>(*worker_models.back(), RolloutPolicy::Random));
            domains.push_back(worker_domains.back().get());
          }
          search = std::make_unique<ParallelSlidingMcts<HexDomain>>(domains, rq.params, rq.seed, start, sink);
        } else {
          search = std::make_unique<SlidingMcts<HexDomain>>(domain, rq.params, rq.seed, start, sink);
        }
        break;
      default:
        gait_states.push_back(start);
        if (method == Method::Tripod) {
          // Start with the tripod whose step is longer (tie: L1 L3 L5 swing first).
          double ms_a = -1, ms_b = -1;  // MS with tripod A / B as the support legs
          for (const SupportOption& o : options) {
            if (o.support == kTripodA) ms_a = o.max_step;
            if (o.support == kTripodB) ms_b = o.max_step;
          }
          next_tripod = ms_a > ms_b ? kTripodA : kTripodB;
        }
        if (model.at_goal(start)) stop(PlanStatus::Goal, "the start is at the goal");
    }
    if (search) search->prepend_committed(earlier);
    sync_search_status();
  }

  const std::vector<HexState>& committed() const { return search ? search->committed() : gait_states; }

  void stop(PlanStatus s, std::string why) {
    if (status != PlanStatus::Running) return;
    status = s;
    reason = std::move(why);
    if (sink && !search) {
      SearchEvent e;
      e.kind = EventKind::Finished;
      sink->on_event(std::move(e));
    }
  }

  void sync_search_status() {
    if (!search || !search->finished()) return;
    switch (search->status()) {
      case SearchStatus::Goal: status = PlanStatus::Goal; break;
      case SearchStatus::Stuck: status = PlanStatus::Stuck; break;
      case SearchStatus::Budget: status = PlanStatus::Budget; break;
      case SearchStatus::Running: return;
    }
    reason = search->reason();
  }

  // One transition of a gait.
  void gait_iterate() {
    const HexState cur = gait_states.back();
    HexState next;
    ++iterations;
    if (method == Method::FreeGait) {
      if (!model.free_gait_step(cur, next)) return stop(PlanStatus::Stuck, "no non-null feasible action");
    } else {
      LegMask support;
      if (method == Method::Tripod) {
        support = next_tripod;
        next_tripod = next_tripod == kTripodA ? kTripodB : kTripodA;
      } else {
        support = static_cast<LegMask>(kAllLegs & ~leg_bit(kWaveOrder[wave_index]));
        wave_index = (wave_index + 1) % kLegs;
      }
      const std::string why = model.scheduled_step(cur, support, next);
      if (!why.empty()) return stop(PlanStatus::Stuck, std::string(method_info(method).name) + ": " + why);
    }
    gait_states.push_back(next);
    if (sink) {
      SearchEvent e;
      e.kind = EventKind::StepCommitted;
      e.step_index = static_cast<int>(gait_states.size() - 1);
      sink->on_event(std::move(e));
    }
    const Params& prm = model.params();
    const double progress = next.advance - cur.advance;
    if (model.at_goal(next)) return stop(PlanStatus::Goal, "reached the goal");
    if (method == Method::Wave) {  // a whole cycle without progress
      window.push_back(progress);
      if (window.size() > static_cast<std::size_t>(kLegs)) window.pop_front();
      if (window.size() == static_cast<std::size_t>(kLegs) &&
          std::accumulate(window.begin(), window.end(), 0.0) < prm.progress_eps)
        return stop(PlanStatus::Stuck, "a whole wave cycle (6 transitions) advanced less than the progress threshold");
    } else {
      stall = progress < prm.progress_eps ? stall + 1 : 0;
      if (stall >= prm.n_stop)
        return stop(PlanStatus::Stuck, std::to_string(prm.n_stop) +
                                           " consecutive transitions advanced less than the progress threshold");
    }
    if (static_cast<int>(gait_states.size()) - 1 >= prm.step_cap)
      stop(PlanStatus::Budget, "reached the step cap of " + std::to_string(prm.step_cap) + " transitions");
  }

  Robot robot;
  Terrain terrain;
  TransitionModel model;
  HexDomain domain;
  Method method;
  EventSink* sink;
  std::vector<std::unique_ptr<TransitionModel>> worker_models;  // threads > 1
  std::vector<std::unique_ptr<HexDomain>> worker_domains;
  std::unique_ptr<SearchRun<HexDomain>> search;
  std::vector<HexState> gait_states;
  LegMask next_tripod = kTripodB;
  int wave_index = 0;
  int stall = 0;
  std::deque<double> window;
  std::uint64_t iterations = 0;
  PlanStatus status = PlanStatus::Running;
  std::string reason;
  std::chrono::steady_clock::duration elapsed{};
};

PlanRun::PlanRun(PlanRequest request, EventSink* sink) : request_(std::move(request)) {
  impl_ = std::make_unique<Impl>(request_, sink);
}

PlanRun::~PlanRun() = default;

bool PlanRun::finished() const { return impl_->status != PlanStatus::Running; }

bool PlanRun::iterate() {
  Impl& m = *impl_;
  if (m.status != PlanStatus::Running) return false;
  if (cancel_requested_) {
    m.stop(PlanStatus::Cancelled, "cancelled");
    return false;
  }
  const auto t0 = std::chrono::steady_clock::now();
  if (m.search) {
    m.search->iterate();
    m.sync_search_status();
  } else {
    m.gait_iterate();
  }
  m.elapsed += std::chrono::steady_clock::now() - t0;
  const double limit = request_.params.time_limit_s;
  if (m.status == PlanStatus::Running && limit > 0 &&
      std::chrono::duration<double>(m.elapsed).count() >= limit) {
    if (m.search) {
      m.search->stop_with_budget("reached the time limit");
      m.sync_search_status();
    } else {
      m.stop(PlanStatus::Budget, "reached the time limit");
    }
  }
  return m.status == PlanStatus::Running;
}

const Robot& PlanRun::robot() const { return impl_->robot; }
const Terrain& PlanRun::terrain() const { return impl_->terrain; }
const TransitionModel& PlanRun::model() const { return impl_->model; }
const std::vector<HexState>& PlanRun::committed() const { return impl_->committed(); }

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
  const Impl& m = *impl_;
  RunProgress p;
  const auto& states = m.committed();
  p.steps = static_cast<int>(states.size()) - 1;
  p.advance = states.back().advance;
  p.frontier = p.advance;
  if (m.search) {
    p.iterations = m.search->iterations();
    p.nodes = m.search->nodes_created();
    p.tree_size = m.search->tree().size();
    for (std::size_t i = 0; i < m.search->tree().size(); ++i)
      p.frontier = std::max(p.frontier, m.search->tree()[static_cast<std::uint32_t>(i)].reach);
  } else {
    p.iterations = m.iterations;
  }
  return p;
}

Plan PlanRun::plan() const {
  const Impl& m = *impl_;
  Plan plan;
  plan.method = request_.method;
  plan.seed = request_.seed;
  plan.params = request_.params;
  plan.robot = request_.robot;
  plan.map = m.terrain.spec();
  plan.faults = request_.schedule();
  plan.broken = plan.faults.at(0);
  const auto& states = m.committed();
  for (const HexState& s : states) plan.states.push_back(record(s));
  PlanResult& r = plan.result;
  r.status = m.status;
  r.reason = m.reason;
  r.steps = static_cast<int>(states.size()) - 1;
  r.advance = states.back().advance;
  r.reached_goal = m.model.at_goal(states.back());
  r.avg_step_length = r.steps > 0 ? r.advance / r.steps : 0.0;
  double sum = 0;
  for (std::size_t k = 1; k < states.size(); ++k) sum += states[k].margin;
  r.mean_margin = r.steps > 0 ? sum / r.steps : states.front().margin;
  r.planning_time_s = std::chrono::duration<double>(m.elapsed).count();
  r.time_per_step_ms = r.steps > 0 ? 1000.0 * r.planning_time_s / r.steps : 0.0;
  if (m.search) {
    r.nodes = m.search->nodes_created();
    r.rollouts = m.search->rollouts();
    r.iterations = m.search->iterations();
  } else {
    r.iterations = m.iterations;
  }
  return plan;
}

std::vector<TreeNodeRecord> PlanRun::tree_records() const {
  std::vector<TreeNodeRecord> out;
  const Impl& m = *impl_;
  if (!m.search) return out;
  const auto& tree = m.search->tree();
  out.reserve(tree.size());
  for (std::uint32_t i = 0; i < tree.size(); ++i) {
    const auto& n = tree[i];
    TreeNodeRecord r;
    r.id = i;
    r.parent = n.parent;
    r.depth = n.depth;
    r.visits = n.visits;
    // Standard MCTS keeps pass counts; its value is X = N_pass / N_visit, as the events say.
    r.value = m.method == Method::Mcts ? (n.visits ? n.value / n.visits : 0.0) : n.value;
    r.step = n.state.step;
    r.advance = n.state.advance;
    r.support = n.state.support;
    r.x = n.state.body.x();
    r.y = n.state.body.y();
    out.push_back(r);
  }
  // The committed path: up from the last committed node (it may lie below the sliding
  // root when the goal was committed with its path), else from the search root.
  std::uint32_t end = m.search->last_committed_node();
  if (end == kNoNode || end >= tree.size()) end = m.search->root();
  if (auto* fast = dynamic_cast<const FastMcts<HexDomain>*>(m.search.get()); fast && !m.search->finished())
    end = fast->master_end();
  for (std::uint32_t n = end; n != kNoNode && n < out.size(); n = tree[n].parent) out[n].on_plan = true;
  return out;
}

std::uint32_t PlanRun::search_root() const {
  return impl_->search ? impl_->search->root() : kNoNode;
}

std::vector<std::uint32_t> PlanRun::master_branch() const {
  const Impl& m = *impl_;
  auto* fast = m.search ? dynamic_cast<const FastMcts<HexDomain>*>(m.search.get()) : nullptr;
  if (!fast) return {};
  return m.search->tree().path(m.search->root(), fast->master_end());
}

std::optional<HexState> PlanRun::node_state(std::uint32_t node) const {
  const Impl& m = *impl_;
  if (!m.search || node >= m.search->tree().size()) return std::nullopt;
  return m.search->tree()[node].state;
}

Plan make_plan(const PlanRequest& request) {
  PlanRun run(request);
  run.run_to_end();
  return run.plan();
}

}  // namespace hexplan
