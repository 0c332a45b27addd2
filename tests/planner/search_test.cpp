// The MCTS core on a toy domain with a known answer: a combination lock. At each depth
// two actions; the key's bit advances 1 m and keeps the state alive, the other makes no
// progress and leads to a dead end (no actions). The only path to the goal is the key.
#include "search/fast_mcts.h"
#include "search/parallel_sliding_mcts.h"
#include "search/sliding_mcts.h"
#include "search/standard_mcts.h"
#include "gait/transition.h"

#include <gtest/gtest.h>

using namespace hexplan;

namespace {

struct LockState {
  int depth = 0;  // actions taken
  int pos = 0;    // m, progress (live actions only)
  bool alive = true;
  std::uint32_t bits = 0;  // the actions taken, bit d = action at depth d
  bool operator==(const LockState& o) const { return depth == o.depth && alive == o.alive && bits == o.bits; }
};

// The random rollout policy of a toy domain: a uniform draw among its successors.
template <class Domain, class State>
bool random_successor(const Domain& domain, const State& s, Rng& rng, State& next) {
  std::vector<State> succ;
  domain.successors(s, succ);
  if (succ.empty()) return false;
  next = succ[rng.below(static_cast<std::uint32_t>(succ.size()))];
  return true;
}

class LockDomain {
public:
  using State = LockState;
  LockDomain(int length, std::uint32_t key) : length_(length), key_(key) {}

  void successors(const State& s, std::vector<State>& out) const {
    out.clear();
    if (!s.alive || s.depth >= length_) return;
    for (std::uint32_t bit = 0; bit < 2; ++bit) {
      State c;
      c.depth = s.depth + 1;
      c.bits = s.bits | (bit << s.depth);
      c.alive = bit == ((key_ >> s.depth) & 1u);
      c.pos = s.pos + (c.alive ? 1 : 0);
      out.push_back(c);
    }
  }
  bool rollout_step(const State& s, Rng& rng, State& next) const { return random_successor(*this, s, rng, next); }
  bool realize(const State&, State&) const { return true; }  // successors are listed complete
  double advance(const State& s) const { return s.pos; }
  double step(const State& s) const { return s.depth > 0 && s.alive ? 1.0 : 0.0; }
  double margin(const State& s) const { return s.alive ? 0.1 : 0.0; }
  bool at_goal(const State& s) const { return s.alive && s.depth >= length_; }
  Vec2 position(const State& s) const { return {static_cast<double>(s.depth), 0.0}; }
  int action_code(const State& s) const { return s.depth > 0 ? static_cast<int>((s.bits >> (s.depth - 1)) & 1u) : -1; }

private:
  int length_;
  std::uint32_t key_;
};

class CountingSink : public EventSink {
public:
  void on_event(SearchEvent&& e) override { ++count[static_cast<int>(e.kind)]; }
  int of(EventKind k) const { return count[static_cast<int>(k)]; }
  int count[16] = {};
};

constexpr int kLength = 8;
constexpr std::uint32_t kKey = 0b10110010;

std::uint32_t plan_bits(const std::vector<LockState>& committed) { return committed.back().bits; }

template <class Search>
void run_to_end(Search& s, int max_iterations = 100000) {
  for (int i = 0; i < max_iterations && !s.finished(); ++i) s.iterate();
  ASSERT_TRUE(s.finished());
}

}  // namespace

TEST(FastMcts, FindsTheOnlyPathThroughTheLock) {
  const LockDomain lock(kLength, kKey);
  CountingSink sink;
  FastMcts<LockDomain> s(lock, Params{}, 7, LockState{}, &sink);
  run_to_end(s);
  EXPECT_EQ(s.status(), SearchStatus::Goal);
  ASSERT_EQ(s.committed().size(), static_cast<std::size_t>(kLength + 1));
  EXPECT_EQ(plan_bits(s.committed()), kKey);
  // Each node is expanded at most once: at most one expansion per depth plus the root's.
  EXPECT_LE(s.iterations(), static_cast<std::uint64_t>(kLength));
  EXPECT_EQ(sink.of(EventKind::StepCommitted), kLength);
  EXPECT_EQ(sink.of(EventKind::Finished), 1);
  EXPECT_EQ(sink.of(EventKind::NodeAdded), static_cast<int>(s.tree().size()));
}

TEST(FastMcts, FirstIterationExpandsBothChildrenAndRollsOutEach) {
  const LockDomain lock(kLength, kKey);
  CountingSink sink;
  FastMcts<LockDomain> s(lock, Params{}, 7, LockState{}, &sink);
  s.iterate();
  // The root and its two children; a rollout from each; the wrong child is a dead end
  // (its rollout makes no step), so the master branch continues from the right child.
  const auto& tree = s.tree();
  EXPECT_EQ(tree[0].children, 2);
  EXPECT_EQ(sink.of(EventKind::Rollout), 2);
  EXPECT_EQ(s.rollouts(), 2u);
  const auto& first = tree[tree[0].first_child];
  const auto& second = tree[first.next_sibling];
  EXPECT_TRUE(first.state.alive);  // key bit 0 is 0: action 0 is the live one
  EXPECT_FALSE(second.state.alive);
  EXPECT_DOUBLE_EQ(second.reach, 0.0);
  EXPECT_EQ(sink.of(EventKind::MasterBranch), 1);
  // The master branch is the live child's rollout: its far end is as deep as it got.
  EXPECT_EQ(tree[s.master_end()].state.pos, static_cast<int>(first.reach));
}

TEST(SlidingMcts, SlidesAlongTheKey) {
  const LockDomain lock(kLength, kKey);
  Params p;
  p.n_samp = 20;
  p.n_sim_steps = 4;
  CountingSink sink;
  SlidingMcts<LockDomain> s(lock, p, 3, LockState{}, &sink);
  run_to_end(s);
  EXPECT_EQ(s.status(), SearchStatus::Goal);
  EXPECT_EQ(plan_bits(s.committed()), kKey);
  EXPECT_EQ(sink.of(EventKind::NodeAdded), static_cast<int>(s.tree().size()));
  // One node per sample until the goal node is expanded; dead ends end samples early.
  EXPECT_EQ(static_cast<std::uint64_t>(sink.of(EventKind::Expanded)), s.tree().size() - 1);
}

TEST(SlidingMcts, OneIterationAddsExactlyOneNodeAndOneRollout) {
  const LockDomain lock(kLength, kKey);
  Params p;
  p.n_samp = 100;
  CountingSink sink;
  SlidingMcts<LockDomain> s(lock, p, 3, LockState{}, &sink);
  for (int i = 1; i <= 2; ++i) {
    s.iterate();
    EXPECT_EQ(s.tree().size(), static_cast<std::size_t>(1 + i));
    EXPECT_EQ(sink.of(EventKind::Rollout), i);
    EXPECT_EQ(sink.of(EventKind::BackedUp), i);
  }
  // The live child's score beats the dead end's: J_SimStepL rewards its rollout.
  const auto& tree = s.tree();
  const auto a = tree[0].first_child, b = tree[a].next_sibling;
  const auto live = tree[a].state.alive ? a : b, dead = live == a ? b : a;
  EXPECT_GT(tree[live].value, tree[dead].value);
  EXPECT_EQ(tree[0].visits, 2u);
  EXPECT_DOUBLE_EQ(tree[0].value, tree[live].value);  // max backup
}

TEST(StandardMcts, CommitsThePassingPathThroughTheLock) {
  const LockDomain lock(kLength, kKey);
  Params p;
  p.sh = 2.0;
  p.n_iter = 200;
  StandardMcts<LockDomain> s(lock, p, 5, LockState{}, nullptr);
  run_to_end(s);
  EXPECT_EQ(s.status(), SearchStatus::Goal);
  EXPECT_EQ(plan_bits(s.committed()), kKey);
}

TEST(StandardMcts, OneNodePerIteration) {
  const LockDomain lock(kLength, kKey);
  Params p;
  p.sh = 5.0;
  CountingSink sink;
  StandardMcts<LockDomain> s(lock, p, 5, LockState{}, &sink);
  for (int i = 0; i < 3; ++i) s.iterate();
  // The root plus one expanded node per iteration.
  EXPECT_EQ(sink.of(EventKind::NodeAdded), 4);
  EXPECT_EQ(sink.of(EventKind::SearchReset), 1);
  EXPECT_EQ(sink.of(EventKind::BackedUp), 3);
}

TEST(SearchCore, SameSeedSameTreeDifferentSeedDifferentTree) {
  const LockDomain lock(16, 0xBEEF);
  Params p;
  p.n_samp = 30;
  auto run = [&](std::uint64_t seed) {
    SlidingMcts<LockDomain> s(lock, p, seed, LockState{}, nullptr);
    for (int i = 0; i < 25 && !s.finished(); ++i) s.iterate();
    std::vector<std::uint32_t> shape;
    for (std::uint32_t i = 0; i < s.tree().size(); ++i) shape.push_back(s.tree()[i].state.bits);
    return shape;
  };
  EXPECT_EQ(run(11), run(11));
  EXPECT_NE(run(11), run(12));
}

TEST(SearchCore, AllDeadEndsMakeTheRunStuck) {
  // Key longer than the lock allows: at depth 3 every action is a dead end.
  class Wall : public LockDomain {
  public:
    Wall() : LockDomain(8, 0) {}
    void successors(const State& s, std::vector<State>& out) const {
      LockDomain::successors(s, out);
      if (s.depth >= 3) out.clear();
    }
    bool rollout_step(const State& s, Rng& rng, State& next) const { return random_successor(*this, s, rng, next); }
  };
  const Wall wall;
  FastMcts<Wall> fast(wall, Params{}, 1, LockState{}, nullptr);
  run_to_end(fast);
  EXPECT_EQ(fast.status(), SearchStatus::Stuck);
  EXPECT_EQ(fast.committed().back().pos, 3);  // the master branch ends at the wall
  Params p;
  p.n_samp = 10;
  SlidingMcts<Wall> sliding(wall, p, 1, LockState{}, nullptr);
  run_to_end(sliding);
  EXPECT_EQ(sliding.status(), SearchStatus::Stuck);
  EXPECT_EQ(sliding.committed().back().pos, 2);  // the wall's children are dead ends
  EXPECT_EQ(sliding.reason(), "every child of the sliding root is a dead end");
  EXPECT_EQ(sliding.stop().reason, StopReason::SlidingRootDeadEnds);
  EXPECT_EQ(fast.stop().reason, StopReason::MasterBranchExhausted);
}

// Actions that the listing holds but the domain refuses once completed (realize false, as
// the hexapod's §7.5 refuses a landing): they are not in the action space, so the search
// must behave as if they were never listed.
namespace {

// The lock of kLength with a decoy beside each pair of actions: bit 31 set, alive, and 5 m
// of progress, so a decoy that entered the tree would outscore the key. realize refuses
// every decoy; the rollout policy draws among the admitted successors only (the hexapod's
// random_step applies §7.5 itself).
class DecoyLock : public LockDomain {
public:
  DecoyLock() : LockDomain(kLength, kKey) {}
  static bool decoy(const State& s) { return (s.bits >> 31) != 0; }
  void successors(const State& s, std::vector<State>& out) const {
    LockDomain::successors(s, out);
    if (out.empty()) return;
    State d = out.front();
    d.bits |= 1u << 31;
    d.alive = true;
    d.pos = s.pos + 5;
    out.insert(out.begin() + 1, d);
  }
  bool realize(const State&, State& s) const { return !decoy(s); }
  bool rollout_step(const State& s, Rng& rng, State& next) const {
    std::vector<State> succ, admitted;
    successors(s, succ);
    for (State& c : succ)
      if (realize(s, c)) admitted.push_back(c);
    if (admitted.empty()) return false;
    next = admitted[rng.below(static_cast<std::uint32_t>(admitted.size()))];
    return true;
  }
};

template <class Search>
void expect_no_decoy(const Search& s) {
  for (std::uint32_t i = 0; i < s.tree().size(); ++i) EXPECT_FALSE(DecoyLock::decoy(s.tree()[i].state)) << "node " << i;
  for (const LockState& c : s.committed()) EXPECT_FALSE(DecoyLock::decoy(c));
}

// Runs s to its end: it opens the lock, and no decoy entered its tree or its plan.
template <class Search>
void expect_opens_the_lock_without_decoys(Search& s) {
  run_to_end(s);
  EXPECT_EQ(s.status(), SearchStatus::Goal);
  EXPECT_EQ(plan_bits(s.committed()), kKey);
  expect_no_decoy(s);
}

}  // namespace

TEST(SearchCore, RefusedActionsNeverEnterTheTree) {
  const DecoyLock lock;
  FastMcts<DecoyLock> fast(lock, Params{}, 7, LockState{}, nullptr);
  expect_opens_the_lock_without_decoys(fast);
  // Fast-MCTS expands every admitted child at once: the root has its two, not three.
  EXPECT_EQ(fast.tree()[0].children, 2);
  Params p;
  p.n_samp = 20;
  p.n_sim_steps = 4;
  SlidingMcts<DecoyLock> sliding(lock, p, 3, LockState{}, nullptr);
  expect_opens_the_lock_without_decoys(sliding);
  Params q;
  q.sh = 2.0;
  q.n_iter = 200;
  StandardMcts<DecoyLock> standard(lock, q, 5, LockState{}, nullptr);
  expect_opens_the_lock_without_decoys(standard);
}

TEST(SearchCore, AnIterationIsNeverSpentOnARefusedAction) {
  // The root lists three actions: the live one, the decoy, the dead end. Iterations 1 and 2
  // add the live and the dead child (a drawn decoy is dropped and another drawn). Iteration
  // 3 finds at most the decoy left at the root: the root is then fully expanded and the
  // iteration selects again, down to the live child (equal visits, higher value), whose
  // first admitted action it adds. So one node per iteration: 2, 3, 4 nodes.
  // The decoy is left for iteration 3 when it is the last of the root's three in the order
  // drawn (1 in 3): over 12 seeds some are, and every seed gives one node per iteration.
  const DecoyLock lock;
  Params p;
  p.n_samp = 100;
  int decoy_left = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    SlidingMcts<DecoyLock> s(lock, p, seed, LockState{}, nullptr);
    for (int i = 1; i <= 3; ++i) {
      if (i == 3 && s.tree().has_pending(0)) ++decoy_left;
      s.iterate();
      EXPECT_EQ(s.tree().size(), static_cast<std::size_t>(1 + i)) << "after iteration " << i;
    }
    const auto& tree = s.tree();
    EXPECT_EQ(tree[0].children, 2);
    const std::uint32_t third = static_cast<std::uint32_t>(tree.size() - 1);
    EXPECT_TRUE(tree[tree[third].parent].state.alive);
    EXPECT_EQ(tree[tree[third].parent].state.depth, 1);
    expect_no_decoy(s);
  }
  EXPECT_GT(decoy_left, 0);
}

TEST(SearchCore, ANodeWhoseActionsAreAllRefusedIsADeadEnd) {
  // The wall of AllDeadEndsMakeTheRunStuck, built of refused actions: at depth 3 and deeper
  // both actions are listed and both refused, so the domain is that wall and the runs stop
  // where they stop there (the master branch at pos 3; the sliding root at pos 2, its
  // children dead ends).
  class RefusedWall : public LockDomain {
  public:
    RefusedWall() : LockDomain(8, 0) {}
    bool realize(const State&, State& s) const { return s.depth <= 3; }
    bool rollout_step(const State& s, Rng& rng, State& next) const {
      if (s.depth >= 3) return false;
      return random_successor(*this, s, rng, next);
    }
  };
  const RefusedWall wall;
  FastMcts<RefusedWall> fast(wall, Params{}, 1, LockState{}, nullptr);
  run_to_end(fast);
  EXPECT_EQ(fast.status(), SearchStatus::Stuck);
  EXPECT_EQ(fast.committed().back().pos, 3);
  EXPECT_EQ(fast.stop().reason, StopReason::MasterBranchExhausted);
  Params p;
  p.n_samp = 10;
  SlidingMcts<RefusedWall> sliding(wall, p, 1, LockState{}, nullptr);
  run_to_end(sliding);
  EXPECT_EQ(sliding.status(), SearchStatus::Stuck);
  EXPECT_EQ(sliding.committed().back().pos, 2);
  EXPECT_EQ(sliding.stop().reason, StopReason::SlidingRootDeadEnds);
  for (std::uint32_t i = 0; i < sliding.tree().size(); ++i) EXPECT_LE(sliding.tree()[i].state.depth, 3) << "node " << i;
}

// ---- A fork: the rules of the core, with answers derived by hand.
//
// From the start (pos 0, depth 0) two actions: "live" advances 1 m, "dead" stays at pos 0
// and has no action after it. From any live state below the start one action only: the
// next live state, 1 m farther (0 m on a treadmill), up to a wall (no action there). The
// goal is pos >= goal. step = 1 m for a live transition (0 for the dead one and the start);
// margin = 0.1 m + 0.01 per m of pos (0.1 m for the dead state). So every rollout below
// the start is deterministic: the only random draws are the start's two children.
namespace {

struct ForkState {
  int pos = 0;
  int depth = 0;
  bool dead = false;
  bool operator==(const ForkState& o) const { return pos == o.pos && depth == o.depth && dead == o.dead; }
};

class ForkDomain {
public:
  using State = ForkState;
  explicit ForkDomain(int goal, int wall = 1 << 20, bool treadmill = false)
      : goal_(goal), wall_(wall), treadmill_(treadmill) {}

  void successors(const State& s, std::vector<State>& out) const {
    out.clear();
    if (s.dead || s.pos >= wall_ || at_goal(s)) return;
    out.push_back({s.pos + (treadmill_ ? 0 : 1), s.depth + 1, false});
    if (s.depth == 0 && !treadmill_) out.push_back({s.pos, 1, true});
  }
  bool rollout_step(const State& s, Rng& rng, State& next) const { return random_successor(*this, s, rng, next); }
  bool realize(const State&, State&) const { return true; }  // successors are listed complete
  double advance(const State& s) const { return s.pos; }
  double step(const State& s) const { return s.depth > 0 && !s.dead ? 1.0 : 0.0; }
  double margin(const State& s) const { return s.dead ? 0.1 : 0.1 + 0.01 * s.pos; }
  bool at_goal(const State& s) const { return !s.dead && s.pos >= goal_; }
  Vec2 position(const State& s) const { return {static_cast<double>(s.depth), 0.0}; }
  int action_code(const State& s) const { return s.dead ? 1 : 0; }

private:
  int goal_, wall_;
  bool treadmill_;
};

template <class Tree>
std::uint32_t child_where(const Tree& tree, std::uint32_t parent, bool dead) {
  for (std::uint32_t c = tree[parent].first_child; c != kNoNode; c = tree[c].next_sibling)
    if (tree[c].state.dead == dead) return c;
  return kNoNode;
}

}  // namespace

TEST(StandardMcts, HorizonPassRuleAndItsPathIsCommittedAtOnce) {
  const ForkDomain fork(8);
  Params p;
  p.sh = 2.0;
  p.n_iter = 1000;
  StandardMcts<ForkDomain> s(fork, p, 5, ForkState{}, nullptr);
  // Iterations 1 and 2 expand the start's two children (in a random order). The live child
  // (pos 1, 1 m < SH ahead) is not a horizon node; its rollout steps to pos 2, SH = 2 m
  // ahead of the search root: a pass. The dead child's rollout has no action: no pass.
  s.iterate();
  s.iterate();
  const auto& tree = s.tree();
  const std::uint32_t live = child_where(tree, 0, false), dead = child_where(tree, 0, true);
  ASSERT_NE(live, kNoNode);
  ASSERT_NE(dead, kNoNode);
  EXPECT_EQ(tree[live].visits, 1u);
  EXPECT_DOUBLE_EQ(s.node_value(live), 1.0);  // X = N_pass / N_visit = 1 / 1
  EXPECT_DOUBLE_EQ(s.node_value(dead), 0.0);  // 0 / 1
  EXPECT_DOUBLE_EQ(s.node_value(0), 0.5);     // the root: 1 pass in 2 visits
  EXPECT_EQ(s.committed().size(), 1u);
  // Iteration 3: UCB at the root, both children once visited: 1 + C sqrt(2 ln 2) beats
  // 0 + C sqrt(2 ln 2), so the live child; its only untried action reaches pos 2, SH ahead:
  // a terminal horizon node that passes, and its path (2 transitions) is committed now.
  s.iterate();
  ASSERT_EQ(s.committed().size(), 3u);
  EXPECT_EQ(s.committed()[1].pos, 1);
  EXPECT_EQ(s.committed()[2].pos, 2);
  EXPECT_FALSE(s.finished());
}

TEST(StandardMcts, CommitsTheMostVisitedRootChildAfterNIterIterations) {
  const ForkDomain fork(8);
  Params p;
  p.sh = 20.0;  // beyond the goal: no horizon node, only the goal passes
  p.n_iter = 3;
  StandardMcts<ForkDomain> s(fork, p, 5, ForkState{}, nullptr);
  // Iterations 1, 2: both start children, once each (the live one's rollout reaches the
  // goal at pos 8: a pass; the dead one's: none). Iteration 3: UCB picks the live child
  // (X 1 against 0, equal visits), expands pos 2, whose rollout reaches the goal: a pass.
  // After N_iter = 3 iterations: live 2 visits, dead 1: the live child is committed.
  for (int i = 0; i < 3; ++i) s.iterate();
  const auto& tree = s.tree();
  const std::uint32_t live = child_where(tree, 0, false), dead = child_where(tree, 0, true);
  EXPECT_EQ(tree[live].visits, 2u);
  EXPECT_EQ(tree[dead].visits, 1u);
  EXPECT_DOUBLE_EQ(s.node_value(0), 2.0 / 3.0);  // 2 passes in 3 visits
  ASSERT_EQ(s.committed().size(), 2u);           // one transition: the most-visited child
  EXPECT_EQ(s.committed().back().pos, 1);
  EXPECT_FALSE(s.committed().back().dead);
}

TEST(SlidingMcts, JOfAKnownNodeAndTheMaxBackup) {
  const ForkDomain fork(20);
  Params p;
  p.n_samp = 100;
  p.n_sim_steps = 3;
  p.w_sim_step = 3;
  p.w_step_exp = 2;
  p.w_margin_exp = 5;
  p.w_dis_to_par = 0.5;
  SlidingMcts<ForkDomain> s(fork, p, 3, ForkState{}, nullptr);
  s.iterate();
  s.iterate();
  const auto& tree = s.tree();
  const std::uint32_t live = child_where(tree, 0, false), dead = child_where(tree, 0, true);
  ASSERT_NE(live, kNoNode);
  ASSERT_NE(dead, kNoNode);
  // The live child (pos 1): a rollout of N_SimStepNum = 3 steps ends at pos 4, so
  //   J_SimStepL  = (4 - 1) / 3 = 1
  //   J_StepExp   = (0 (root) + 1) / 2 = 0.5
  //   J_marginExp = (0.10 + 0.11) / 2 = 0.105
  //   J_disToPar  = 1
  //   J = 3 * 1 + 2 * 0.5 + 5 * 0.105 + 0.5 * 1 = 5.025
  const double j_live = 5.025;
  // The dead child: no rollout step, no step: J = 5 * (0.10 + 0.10) / 2 = 0.5.
  const double j_dead = 0.5;
  EXPECT_NEAR(tree[live].value, j_live, 1e-12);
  EXPECT_NEAR(tree[dead].value, j_dead, 1e-12);
  // Max backup: the root keeps the larger score, over its 2 visits.
  EXPECT_NEAR(tree[0].value, std::max(j_live, j_dead), 1e-12);
  EXPECT_EQ(tree[0].visits, 2u);
  // Sample 3: UCB picks the live child (5.025 > 0.5, equal visits) and expands pos 2; its
  // rollout ends at pos 5: J = 3 * (5 - 2) / 3 + 2 * (0 + 1 + 1) / 3 + 5 * (0.10 + 0.11 +
  // 0.12) / 3 + 0.5 * 1 = 3 + 4/3 + 0.55 + 0.5. The live child and the root keep this
  // maximum (a mean would give (5.025 + 5.3833) / 2 for the live child).
  s.iterate();
  const double j_grandchild = 3 + 4.0 / 3.0 + 0.55 + 0.5;
  const std::uint32_t grandchild = tree[live].first_child;
  ASSERT_NE(grandchild, kNoNode);
  EXPECT_NEAR(tree[grandchild].value, j_grandchild, 1e-12);
  EXPECT_NEAR(tree[live].value, j_grandchild, 1e-12);
  EXPECT_EQ(tree[live].visits, 2u);
  EXPECT_NEAR(tree[0].value, j_grandchild, 1e-12);
  EXPECT_EQ(tree[0].visits, 3u);
}

TEST(RootParallelSlidingMcts, MergeKeepsTheMaximumSumsVisitsAndSkipsDeadEnds) {
  using Parallel = ParallelSlidingMcts<ForkDomain>;
  using Child = SlidingMcts<ForkDomain>::RootChild;
  const ForkState a{1, 1, false}, b{0, 1, true}, c{2, 1, false};
  // Tree 1: a (J 0.5, 3 visits), b (0.9, 2). Tree 2: b (0.2, 4), a (1.2, 1), c (2.0, 1,
  // a dead end in tree 2).
  const std::vector<std::vector<Child>> per_tree = {
      {{a, {0.5, false}, 3}, {b, {0.9, false}, 2}},
      {{b, {0.2, false}, 4}, {a, {1.2, false}, 1}, {c, {2.0, true}, 1}},
  };
  const std::vector<Child> merged = Parallel::merge_root_children(per_tree);
  // In order of first appearance: a (max 1.2, 4 visits), b (max 0.9, 6 visits), c (dead).
  ASSERT_EQ(merged.size(), 3u);
  EXPECT_EQ(merged[0].state, a);
  EXPECT_DOUBLE_EQ(merged[0].candidate.value, 1.2);
  EXPECT_EQ(merged[0].visits, 4u);
  EXPECT_EQ(merged[1].state, b);
  EXPECT_DOUBLE_EQ(merged[1].candidate.value, 0.9);
  EXPECT_EQ(merged[1].visits, 6u);
  EXPECT_TRUE(merged[2].candidate.dead_end);
  // The sliding decision: c has the highest value but is a dead end; a (1.2) beats b (0.9).
  std::vector<SlideCandidate> cands;
  for (const Child& m : merged) cands.push_back(m.candidate);
  const SlideChoice choice = slide_choice(1.0, 0.01, [&] { return cands; });
  EXPECT_EQ(choice.index, 0);
  EXPECT_EQ(choice.stop.reason, StopReason::None);
}

TEST(SlidingMcts, SlideChoiceStopsForWantOfProgressOrOfALiveChild) {
  bool asked = false;
  const SlideChoice slow = slide_choice(0.004, 0.01, [&] {
    asked = true;
    return std::vector<SlideCandidate>{};
  });
  EXPECT_EQ(slow.stop.reason, StopReason::RolloutNoProgress);
  EXPECT_EQ(slow.stop.message, "the farthest rollout from the sliding root got only 0.004 m ahead");
  EXPECT_FALSE(asked);  // the children are not looked at (their dead-end check expands them)
  const SlideChoice dead = slide_choice(1.0, 0.01, [] { return std::vector<SlideCandidate>{{3.0, true}}; });
  EXPECT_EQ(dead.stop.reason, StopReason::SlidingRootDeadEnds);
  const SlideChoice none = slide_choice(1.0, 0.01, [] { return std::vector<SlideCandidate>{}; });
  EXPECT_EQ(none.stop.reason, StopReason::NoFeasibleAction);
  EXPECT_EQ(none.stop.message, "no non-null feasible action");
}

namespace {
// Every MCTS configuration on one domain (root-parallel Sliding with two trees).
template <class F>
void for_each_configuration(const ForkDomain& fork, const Params& p, F&& check) {
  {
    StandardMcts<ForkDomain> s(fork, p, 1, ForkState{}, nullptr);
    check("standard", s);
  }
  {
    FastMcts<ForkDomain> s(fork, p, 1, ForkState{}, nullptr);
    check("fast", s);
  }
  {
    SlidingMcts<ForkDomain> s(fork, p, 1, ForkState{}, nullptr);
    check("sliding", s);
  }
  {
    ParallelSlidingMcts<ForkDomain> s({&fork, &fork}, p, 1, ForkState{}, nullptr);
    check("parallel-sliding", s);
  }
}
Params fork_params() {
  Params p;
  p.sh = 1.0;      // standard: the live child is a horizon node
  p.n_samp = 6;    // sliding: a decision every 6 samples
  p.n_iter = 6;
  p.progress_eps = 0.01;
  p.n_stop = 3;
  return p;
}
}  // namespace

TEST(StopReasons, EveryConfigurationReachesTheGoal) {
  // Goal at pos 4: each configuration commits the 4 live transitions and stops there.
  const ForkDomain fork(4);
  for_each_configuration(fork, fork_params(), [](const char* name, SearchRun<ForkDomain>& s) {
    run_to_end(s);
    EXPECT_EQ(s.stop().reason, StopReason::ReachedGoal) << name << ": " << s.reason();
    EXPECT_EQ(s.status(), PlanStatus::Goal) << name;
    EXPECT_EQ(s.reason(), "reached the goal") << name;
    EXPECT_EQ(s.committed().size(), 5u) << name;
  });
  const ForkDomain at_start(0);
  for_each_configuration(at_start, fork_params(), [](const char* name, SearchRun<ForkDomain>& s) {
    EXPECT_TRUE(s.finished()) << name;
    EXPECT_EQ(s.stop().reason, StopReason::StartAtGoal) << name;
    EXPECT_EQ(s.reason(), "the start is at the goal") << name;
  });
}

TEST(StopReasons, EveryConfigurationStopsAtTheStepCap) {
  // The goal 50 m away, step_cap 3: every configuration commits live transitions only (the
  // dead child is a dead end), so the plan ends after 3 of them with status budget.
  // (Fast-MCTS: its first rollout is capped at 3 - 1 steps below the live child, so the
  // master branch ends at depth 3; the backtracking then finds every node expanded and
  // commits it, and the third commit meets the cap first.)
  const ForkDomain fork(50);
  Params p = fork_params();
  p.step_cap = 3;
  for_each_configuration(fork, p, [](const char* name, SearchRun<ForkDomain>& s) {
    run_to_end(s);
    EXPECT_EQ(s.stop().reason, StopReason::StepCap) << name << ": " << s.reason();
    EXPECT_EQ(s.status(), PlanStatus::Budget) << name;
    EXPECT_EQ(s.reason(), "reached the step cap of 3 transitions") << name;
    EXPECT_EQ(s.committed().size(), 4u) << name;
    EXPECT_EQ(s.committed().back().pos, 3) << name;
  });
}

TEST(StopReasons, TheNodeCapStopsFastAndSlidingMcts) {
  // A wall at pos 5 (no action there), the goal beyond it.
  const ForkDomain fork(50, 5);
  Params p = fork_params();
  p.n_samp = 100;
  p.max_nodes = 3;
  // Sliding: the start plus one node per sample: 3 nodes after 2 samples, no decision yet.
  SlidingMcts<ForkDomain> sliding(fork, p, 1, ForkState{}, nullptr);
  run_to_end(sliding);
  EXPECT_EQ(sliding.stop().reason, StopReason::NodeCap);
  EXPECT_EQ(sliding.reason(), "reached the node cap of 3 nodes");
  EXPECT_EQ(sliding.iterations(), 2u);
  EXPECT_EQ(sliding.committed().size(), 1u);
  // Fast: the first iteration adds the 2 start children and the live child's rollout to the
  // wall as the master branch (pos 2..5, 4 nodes): 7 >= 3 nodes. The master branch (5
  // transitions) is committed, then the run stops with the node cap.
  FastMcts<ForkDomain> fast(fork, p, 1, ForkState{}, nullptr);
  fast.iterate();
  EXPECT_EQ(fast.stop().reason, StopReason::NodeCap);
  EXPECT_EQ(fast.status(), PlanStatus::Budget);
  EXPECT_EQ(fast.tree().size(), 7u);
  EXPECT_EQ(fast.committed().size(), 6u);
  EXPECT_EQ(fast.committed().back().pos, 5);
  // Standard MCTS's node cap ends a search (its tree is rebuilt at every commit), not the run.
}

TEST(StopReasons, NStopTransitionsWithoutProgress) {
  // A treadmill: one action everywhere, advancing 0 m. Standard MCTS (nothing ever passes)
  // commits the only child after N_iter = 6 iterations of each search; the stall count of
  // the committed states is 1, 2, 3, and N_stop = 3 stops the run at the third.
  const ForkDomain treadmill(50, 1 << 20, true);
  const Params p = fork_params();
  StandardMcts<ForkDomain> standard(treadmill, p, 1, ForkState{}, nullptr);
  run_to_end(standard);
  EXPECT_EQ(standard.stop().reason, StopReason::NoProgress);
  EXPECT_EQ(standard.status(), PlanStatus::Stuck);
  EXPECT_EQ(standard.reason(), "3 consecutive transitions advanced less than 0.01 m");
  EXPECT_EQ(standard.committed().size(), 4u);
  // Sliding-MCTS never commits there: its rollouts get 0 m ahead of the sliding root.
  SlidingMcts<ForkDomain> sliding(treadmill, p, 1, ForkState{}, nullptr);
  run_to_end(sliding);
  EXPECT_EQ(sliding.stop().reason, StopReason::RolloutNoProgress);
  EXPECT_EQ(sliding.reason(), "the farthest rollout from the sliding root got only 0 m ahead");
  // Fast-MCTS: the one rollout gets no farther than the start, so no master branch; the
  // root is expanded: nothing left to backtrack to.
  FastMcts<ForkDomain> fast(treadmill, p, 1, ForkState{}, nullptr);
  run_to_end(fast);
  EXPECT_EQ(fast.stop().reason, StopReason::MasterBranchExhausted);
  EXPECT_EQ(fast.committed().size(), 1u);
}

TEST(Tree, AMillionHexapodNodesFitIn512MiB) {
  // A node holds its state (body, six foothold ids, support state, step, advance, margin)
  // and its links and statistics: sizeof(TreeNode<HexState>) bytes, untried successors
  // aside (they live in a pool released once a node is fully expanded).
  EXPECT_EQ(sizeof(HexState), 80u);  // 16-byte aligned (Eigen::Vector2d)
  EXPECT_EQ(sizeof(TreeNode<HexState>), 128u);
  Tree<HexState> tree;
  HexState s;
  tree.add_root(s);
  for (std::uint32_t i = 1; i < 1000000; ++i) tree.add_child((i - 1) / 8, s, 0);
  EXPECT_EQ(tree.size(), 1000000u);
  EXPECT_LT(tree.bytes(), 512u << 20);
  EXPECT_EQ(tree[9].parent, 1u);
  EXPECT_EQ(tree[1].children, 8);
}
