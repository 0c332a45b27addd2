#pragma once
// One search-tree type for every MCTS variant: nodes in a contiguous arena, linked by
// indices (parent, first child, next sibling), never by pointers. Untried successors of a
// partly expanded node live in a side pool that is released once the node is fully
// expanded, so a node costs sizeof(TreeNode<State>) bytes.
#include "search/events.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace hexplan {

enum NodeFlag : std::uint8_t {
  kFullyExpanded = 1,  // every successor is a child (or the node has none)
  kTerminal = 2,       // not expanded further: goal, horizon, or stuck
  kExhausted = 4,      // nothing left to explore below (Sliding-MCTS skips it)
  kDeadEnd = 8,        // the node has no non-null action
};

template <class State>
struct TreeNode {
  State state;
  std::uint32_t parent = kNoNode;
  std::uint32_t first_child = kNoNode;
  std::uint32_t last_child = kNoNode;
  std::uint32_t next_sibling = kNoNode;
  std::uint32_t depth = 0;     // transitions from the tree root
  std::uint32_t visits = 0;
  std::int32_t pending = -1;   // index of the untried successors in the pool, -1 for none
  std::uint16_t children = 0;
  std::uint8_t stall = 0;      // consecutive no-progress transitions ending here
  std::uint8_t flags = 0;
  double value = 0;            // passes (standard), best score (Sliding)
  double reach = 0;            // m, farthest rollout advance seen in the subtree

  bool has(NodeFlag f) const { return flags & f; }
};

template <class State>
class Tree {
public:
  using Node = TreeNode<State>;

  void clear() {
    nodes_.clear();
    pool_.clear();
    free_.clear();
  }
  std::size_t size() const { return nodes_.size(); }
  Node& operator[](std::uint32_t i) { return nodes_[i]; }
  const Node& operator[](std::uint32_t i) const { return nodes_[i]; }

  std::uint32_t add_root(const State& s) {
    clear();
    nodes_.push_back(Node{});
    nodes_.back().state = s;
    return 0;
  }
  std::uint32_t add_child(std::uint32_t parent, const State& s, std::uint8_t stall) {
    const auto id = static_cast<std::uint32_t>(nodes_.size());
    Node n;
    n.state = s;
    n.parent = parent;
    n.depth = nodes_[parent].depth + 1;
    n.stall = stall;
    nodes_.push_back(std::move(n));
    Node& p = nodes_[parent];
    if (p.last_child == kNoNode) p.first_child = id;
    else nodes_[p.last_child].next_sibling = id;
    p.last_child = id;
    ++p.children;
    return id;
  }

  // Untried successors of a node.
  std::vector<State>& pending(std::uint32_t node) {
    Node& n = nodes_[node];
    if (n.pending < 0) {
      if (!free_.empty()) {
        n.pending = free_.back();
        free_.pop_back();
      } else {
        n.pending = static_cast<std::int32_t>(pool_.size());
        pool_.emplace_back();
      }
    }
    return pool_[static_cast<std::size_t>(n.pending)];
  }
  bool has_pending(std::uint32_t node) const { return nodes_[node].pending >= 0; }
  void release_pending(std::uint32_t node) {
    Node& n = nodes_[node];
    if (n.pending < 0) return;
    std::vector<State>().swap(pool_[static_cast<std::size_t>(n.pending)]);
    free_.push_back(n.pending);
    n.pending = -1;
  }

  // Node ids from `from` (excluded when exclusive) up to and including `to`'s ancestor
  // `root`, returned root first.
  std::vector<std::uint32_t> path(std::uint32_t root, std::uint32_t leaf) const {
    std::vector<std::uint32_t> p;
    for (std::uint32_t n = leaf; n != kNoNode; n = nodes_[n].parent) {
      p.push_back(n);
      if (n == root) break;
    }
    return {p.rbegin(), p.rend()};
  }

  // Drops every node's untried successors and the arena's spare capacity, for a tree that
  // will not be searched again (an ended run keeps its tree for reading only): a node then
  // costs sizeof(Node) bytes, where a growing tree's untried successors cost ~5x that
  // (docs/api.md "Large reads and memory"). Node fields are unchanged, except `pending`.
  void release_untried() {
    for (Node& n : nodes_) n.pending = -1;
    std::vector<std::vector<State>>().swap(pool_);
    std::vector<std::int32_t>().swap(free_);
    nodes_.shrink_to_fit();
  }

  // Bytes of memory held (arena capacity and pending pool).
  std::size_t bytes() const {
    std::size_t b = nodes_.capacity() * sizeof(Node) + pool_.capacity() * sizeof(std::vector<State>);
    for (const auto& v : pool_) b += v.capacity() * sizeof(State);
    return b;
  }

private:
  std::vector<Node> nodes_;
  std::vector<std::vector<State>> pool_;
  std::vector<std::int32_t> free_;
};

// UCB1 (paper eq. 7): X_j + C sqrt(2 ln n / n_j); an unvisited child is tried first.
inline double ucb1(double mean_value, std::uint32_t visits, std::uint32_t parent_visits, double c) {
  if (visits == 0) return std::numeric_limits<double>::infinity();
  return mean_value + c * std::sqrt(2.0 * std::log(static_cast<double>(std::max<std::uint32_t>(parent_visits, 1))) /
                                    static_cast<double>(visits));
}

}  // namespace hexplan
