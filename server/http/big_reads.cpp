#include "http/big_reads.h"

#include "gait/support_state.h"
#include "http/run_events.h"


namespace hexplan::http {

namespace {


constexpr const char* kColumns[] = {"id", "parent", "depth", "visits", "value", "step",
                                    "advance", "x", "y", "support", "on_plan"};
constexpr int kColumnCount = 11;

void put_cell(std::string& s, const TreeNodeRecord& n, int column) {
  switch (column) {
    case 0: append_number(s, std::uint64_t{n.id}); break;
    case 1:
      if (n.parent == 0xFFFFFFFFu) s += "null";
      else append_number(s, std::uint64_t{n.parent});
      break;
    case 2: append_number(s, std::uint64_t{n.depth}); break;
    case 3: append_number(s, std::uint64_t{n.visits}); break;
    case 4: append_number(s, n.value); break;
    case 5: append_number(s, n.step); break;
    case 6: append_number(s, n.advance); break;
    case 7: append_number(s, n.x); break;
    case 8: append_number(s, n.y); break;
    case 9:
      s += '"';
      s += support_state_string(n.support);
      s += '"';
      break;
    default: s += n.on_plan ? "true" : "false";
  }
}

}  // namespace

std::shared_ptr<ReadBudget::Ticket> ReadBudget::try_acquire(std::size_t bytes) {
  std::size_t used = used_.load();
  while (true) {
    if (used + bytes > capacity_ && used > 0) return nullptr;  // one read alone is always allowed
    if (used_.compare_exchange_weak(used, used + bytes)) return std::make_shared<Ticket>(*this, bytes);
  }
}

std::size_t tree_read_bytes(std::uint64_t nodes) {
  return static_cast<std::size_t>(nodes) * sizeof(TreeNodeRecord) + 2 * kPieceBytes;
}

ApiError busy_error(httplib::Response& res, const std::string& what, const Limits& limits) {
  res.set_header("Retry-After", "2");
  return ApiError(503, "busy",
                  what + ": the server is already serving as many large reads as it allows (" +
                      std::to_string(limits.big_read_bytes >> 20) + " MiB of trees and pictures at once); retry shortly");
}

bool TreeColumnsWriter::next(std::string& out) {
  if (column_ >= kColumnCount) return false;
  const std::vector<TreeNodeRecord>& nodes = *nodes_;
  const std::size_t start = out.size();
  if (column_ < 0) {
    out += '{';
    column_ = 0;
    at_ = 0;
  }
  while (column_ < kColumnCount && out.size() - start < kPieceBytes) {
    if (at_ == 0) {
      if (column_ > 0) out += ',';
      out += '"';
      out += kColumns[column_];
      out += "\":[";
    }
    for (; at_ < nodes.size() && out.size() - start < kPieceBytes; ++at_) {
      if (at_) out += ',';
      put_cell(out, nodes[at_], column_);
    }
    if (at_ >= nodes.size()) {
      out += ']';
      ++column_;
      at_ = 0;
      if (column_ == kColumnCount) out += '}';
    }
  }
  return true;
}

bool SnapshotNodesWriter::next(std::string& out) {
  const std::vector<TreeNodeRecord>& nodes = *nodes_;
  if (at_ >= nodes.size()) return false;
  const std::size_t start = out.size();
  for (; at_ < nodes.size() && out.size() - start < kPieceBytes; ++at_) {
    const TreeNodeRecord& r = nodes[at_];
    if (at_) out += ',';
    out += '{';
    out += node_members(r.id, r.parent, r.depth, r.support, r.step, r.advance, r.x, r.y, r.visits, r.value);
    out += '}';
  }
  return true;
}

}  // namespace hexplan::http
