#pragma once
// Reads whose size grows with a search tree (a stream's snapshot, GET /api/runs/{id}?tree=1,
// a picture of the tree) are bounded by design:
//  - each copies the tree's compact records (sizeof(TreeNodeRecord) = 64 bytes a node)
//    under the plan lock and then writes its JSON in pieces of at most kPieceBytes, never
//    as one document (the old way took ~4x the JSON size per read);
//  - the bytes held by all such reads together are counted against
//    Limits::big_read_bytes: a read that would pass it is refused at once with 503
//    `busy` and `Retry-After: 2` (docs/api.md "Limits" has the resulting RSS bound). A
//    tree read counts tree_read_bytes(); a picture counts picture_bytes() (memory.h: its
//    tree's shapes and its frame buffers, measured), and one that alone would pass
//    Limits::max_picture_bytes is refused with 422;
//  - once a read of at least kTrimBytes ends, the freed memory goes back to the operating
//    system (return_free_memory), so the RSS falls back when the reads are over;
//  - pictures also take one of Limits::max_renders slots (the renderer has one GL
//    context): past them, 503 at once, so no worker thread queues on the renderer and
//    /api/health never waits behind it.
#include "http/errors.h"
#include "http/limits.h"
#include "http/memory.h"
#include "plan/plan.h"

#include <atomic>
#include <memory>
#include <vector>

namespace hexplan::http {

constexpr std::size_t kPieceBytes = 256u << 10;  // one write of a streamed tree, bytes
constexpr std::size_t kTrimBytes = 1u << 20;     // reads this large trim the heap as they end, bytes

class ReadBudget {
public:
  explicit ReadBudget(std::size_t capacity) : capacity_(capacity) {}
  // Holds `bytes` of the budget until destroyed.
  class Ticket {
  public:
    Ticket(ReadBudget& b, std::size_t bytes) : budget_(b), bytes_(bytes) {}
    // Gives the bytes back; a large read then returns the memory it freed to the system.
    ~Ticket() {
      budget_.used_ -= bytes_;
      if (bytes_ >= kTrimBytes) return_free_memory();
    }
    Ticket(const Ticket&) = delete;
    Ticket& operator=(const Ticket&) = delete;
    // The read turned out bigger than estimated: count the real size (may pass the cap).
    void grow_to(std::size_t bytes) {
      if (bytes > bytes_) {
        budget_.used_ += bytes - bytes_;
        bytes_ = bytes;
      }
    }

  private:
    ReadBudget& budget_;
    std::size_t bytes_;
  };
  // nullptr when `bytes` more would pass the capacity.
  std::shared_ptr<Ticket> try_acquire(std::size_t bytes);
  std::size_t in_use() const { return used_.load(); }
  std::size_t capacity() const { return capacity_; }

private:
  const std::size_t capacity_;
  std::atomic<std::size_t> used_{0};
};

// The bytes a read of a tree of `nodes` nodes holds (its records, plus a piece).
std::size_t tree_read_bytes(std::uint64_t nodes);

// 503 busy with Retry-After: 2, naming the limit.
ApiError busy_error(httplib::Response& res, const std::string& what, const Limits& limits);

// Writes a tree as the column object of io::tree_to_json ({"id": [...], "parent": [...],
// ...}), piece by piece: each next() appends at most about kPieceBytes; false once done.
class TreeColumnsWriter {
public:
  explicit TreeColumnsWriter(std::shared_ptr<const std::vector<TreeNodeRecord>> nodes) : nodes_(std::move(nodes)) {}
  bool next(std::string& out);
  // Lets go of the records once next() has returned false (before the read's ticket goes,
  // so that the memory it returns includes them).
  void release() { nodes_.reset(); }

private:
  std::shared_ptr<const std::vector<TreeNodeRecord>> nodes_;
  int column_ = -1;  // -1: not started; 11: closed
  std::size_t at_ = 0;
};

// Writes `nodes` as the members of a snapshot's "nodes" array ({node_added fields}, ...),
// piece by piece as TreeColumnsWriter.
class SnapshotNodesWriter {
public:
  explicit SnapshotNodesWriter(std::shared_ptr<const std::vector<TreeNodeRecord>> nodes) : nodes_(std::move(nodes)) {}
  bool next(std::string& out);

private:
  std::shared_ptr<const std::vector<TreeNodeRecord>> nodes_;
  std::size_t at_ = 0;
};

}  // namespace hexplan::http
