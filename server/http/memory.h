#pragma once
// What the server's memory costs and how it goes back to the operating system
// (issue 21 item 3; docs/api.md "Large reads and memory" has the measurements).
//
// glibc keeps freed memory in its arenas: with one arena per thread (up to 8 per core) and
// a dynamic mmap threshold that grows with every large buffer freed, the buffers of a big
// read or picture end up inside the arenas and stay in the RSS after they are freed
// (measured: 17 tree pictures left 5.2 GB). So `hexplan serve` caps the arenas and fixes
// the mmap threshold at start (configure_allocator), and the server hands free memory back
// (return_free_memory) after each large read or picture, when a run ends and when ended
// runs or their trees are dropped.
#include "http/limits.h"

#include <cstddef>
#include <cstdint>

namespace hexplan::http {

// At most kArenas malloc arenas, and blocks of kMmapThreshold bytes or more always mapped
// on their own (so freeing them unmaps them at once). Call before any thread starts
// (serve_command); a no-op on a C library other than glibc.
constexpr int kArenas = 4;
constexpr std::size_t kMmapThreshold = 1u << 20;  // bytes
void configure_allocator();

// Gives free memory of every arena back to the operating system (glibc malloc_trim(0));
// takes a few milliseconds for a heap of a few hundred MiB. Call with no lock held. A no-op
// elsewhere than glibc.
void return_free_memory();

// The process's resident set, bytes (VmRSS of /proc/self/status); 0 when unknown.
std::size_t resident_bytes();

// The bytes a picture holds while it is drawn (the budget of big_reads.h): a tree picture
// (`tree_nodes` > 0) holds the tree's records, its layout and the shapes of every node and
// edge (their number of vertices grows with the picture's scale); every picture holds its
// frame buffers (multisampled up to render's kMaxMultisamplePixels) and its PNG.
std::size_t picture_bytes(const Limits& limits, std::uint64_t tree_nodes, int width, int height);

// The bytes a live search tree of `max_nodes` nodes may hold (Limits::live_tree_node_bytes).
std::uint64_t live_tree_bytes(const Limits& limits, std::uint64_t max_nodes);

}  // namespace hexplan::http
