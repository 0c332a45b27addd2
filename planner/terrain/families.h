#pragma once
// Terrain families (docs/families.md): kinds of field terrain, each map of a kind drawn from
// one seed. All of them use the paper's field (docs/model.md §3: x in [-2, 10.5], y in
// [-2.5, 2.5], start (0, 0) with yaw 0, goal (8, 0)), keep the start pad free (no hole over
// the six nominal start footholds) and stay under kMaxMapPoints. The same family and seed
// give the same MapSpec on every platform (core/random.h: one generator per map).
#include "terrain/map_spec.h"

#include <cstdint>
#include <string>
#include <vector>

namespace hexplan {

// The values a map's seed drew that describe it as a whole (the map's description states
// them too). Fields a family does not use stay 0.
struct FamilyDraw {
  std::string family;
  std::uint64_t seed = 0;
  double spacing = 0;           // m: grid resolution (flat, rubble), lattice spacing (jittered,
                                // rotated, hexagonal: the nearest-neighbour distance a)
  double jitter = 0;            // m, jittered: the largest offset per axis (spacing / 3)
  double angle_deg = 0;         // deg, lattice rotation (rotated: [0, 90), hexagonal: [0, 60))
  Vec2 offset = Vec2::Zero();   // m, lattice origin (rotated, hexagonal)
  int count = 0;                // dense-random: points; rubble: holes; stepping-stones: stones
  double coverage = 0;          // rubble: drawn bound on the holes' share of the field's area
};

struct FamilyMap {
  MapSpec map;
  FamilyDraw draw;
};

// The known family names, in the registry's order (for help texts and validation).
std::vector<std::string> family_names();
// A one-line account of the family and its parameter ranges ("" for an unknown name).
std::string family_summary(const std::string& family);

// The map `family` draws from `seed`, named "family-<family>-seed<seed>", with its drawn
// values. Throws std::invalid_argument naming the known families for an unknown name.
FamilyMap generate_family(const std::string& family, std::uint64_t seed);
inline MapSpec make_family_map(const std::string& family, std::uint64_t seed) {
  return generate_family(family, seed).map;
}

// The six nominal start footholds of the paper's robot (the start pad, docs/model.md §2) at
// the families' start: what the families keep free.
std::vector<Vec2> family_start_pad();

// Parameter ranges (m unless said otherwise), shared with the tests and docs/families.md.
namespace family_ranges {
constexpr double kFlatResolution[2] = {0.03, 0.12};
constexpr double kJitteredSpacing[2] = {0.04, 0.12};
constexpr double kRotatedSpacing[2] = {0.04, 0.12};
constexpr double kHexagonalSpacing[2] = {0.05, 0.12};
constexpr int kDenseRandomCount[2] = {1000, 5000};
constexpr double kStoneSide[2] = {0.25, 0.8};
constexpr double kStoneGap[2] = {0.05, 0.3};
constexpr double kStoneResolution = 0.05;
constexpr double kStartStoneSide = 0.3;         // the stone under each nominal start foothold
constexpr double kRubbleResolution[2] = {0.05, 0.1};
constexpr double kRubbleRadius[2] = {0.1, 0.7};
constexpr double kRubbleCoverage[2] = {0.05, 0.2};  // share of the field's area
constexpr double kRubblePadClearance = 0.3;         // a hole's edge to a nominal start foothold
}  // namespace family_ranges

}  // namespace hexplan
