#include "http/memory.h"

#include "render/gl_raster.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace hexplan::http {

void configure_allocator() {
#if defined(__GLIBC__)
  // Before: up to 8 arenas a core, each keeping what its threads freed (48 HTTP workers,
  // run workers and the renderer's threads); and a mmap threshold that rose to the size of
  // the largest block freed (up to 32 MiB), so that tree copies and picture buffers came
  // from the arenas and stayed there.
  mallopt(M_ARENA_MAX, kArenas);
  mallopt(M_MMAP_THRESHOLD, static_cast<int>(kMmapThreshold));
#endif
}

void return_free_memory() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

std::size_t resident_bytes() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmRSS:", 0) == 0) return static_cast<std::size_t>(std::stoull(line.substr(6))) * 1024;  // kB
  return 0;
}

std::size_t picture_bytes(const Limits& limits, std::uint64_t tree_nodes, int width, int height) {
  const double pixels = static_cast<double>(width) * static_cast<double>(height);
  const double per_pixel = pixels <= static_cast<double>(render::kMaxMultisamplePixels)
                               ? static_cast<double>(limits.picture_pixel_bytes)
                               : static_cast<double>(limits.picture_large_pixel_bytes);
  // The picture's scale as render/style.h computes it: shapes (and their vertex counts) grow with it.
  const double scale = std::clamp(std::sqrt(pixels / (1280.0 * 800.0)), 0.5, 4.0);
  const double per_node = 64.0 + static_cast<double>(limits.picture_node_bytes) +
                          static_cast<double>(limits.picture_node_bytes_per_scale) * scale;
  const double bytes = static_cast<double>(tree_nodes) * per_node + pixels * per_pixel;
  return static_cast<std::size_t>(std::ceil(bytes));
}

std::uint64_t live_tree_bytes(const Limits& limits, std::uint64_t max_nodes) {
  return max_nodes * limits.live_tree_node_bytes;
}

}  // namespace hexplan::http
