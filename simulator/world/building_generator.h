// Synthetic office buildings for the simulator: seeded generators of the four
// simulated environments of the paper (a ring corridor, an office comb and two
// campuses of about a hundred rooms), so that experiments need no map files
// and rerun bit-identically on every platform.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "simulator/world/ground_truth_map.h"

namespace rendezvous {

enum class BuildingKind {
  kRing,     // ~42 rooms around one rectangular loop corridor.
  kOffice,   // ~40 rooms along a main corridor and four dead-end side corridors.
  kCampus1,  // ~104 rooms on a 4 x 3 grid of corridors (six loops).
  kCampus2,  // ~100 rooms in ten wings off one long hall, courtyards between.
};

struct BuildingOptions {
  double resolution_m = 0.05;
  std::uint64_t seed = 1;
};

struct GeneratedBuilding {
  GroundTruthMap map;
  int room_count = 0;
};

// Free space is one 8-connected component; walls are kOccupied and at least
// two cells thick, everything outside the building (including a 1 m margin
// and courtyards) is kUnknown; the grid's origin is (0, 0). The seed varies
// room sizes, door positions and corridor widths, while the kind fixes the
// topology and the room count. Throws InputError for a resolution outside
// [0.01, 0.25] m.
GeneratedBuilding GenerateBuilding(BuildingKind kind, const BuildingOptions& options);

// Names as used on the command line: "ring", "office", "campus-1", "campus-2".
std::optional<BuildingKind> BuildingKindFromName(const std::string& name);
std::string BuildingKindName(BuildingKind kind);

}  // namespace rendezvous
