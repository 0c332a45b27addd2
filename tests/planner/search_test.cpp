// The MCTS core on a toy domain with a known answer: a combination lock. At each depth
// two actions; the key's bit advances 1 m and keeps the state alive, the other makes no
// progress and leads to a dead end (no actions). The only path to the goal is the key.
#include "search/fast_mcts.h"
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
