// A disc of grid cells as rows, for stamping it with one run per row: the
// footprints of the costmap's zones and of the exploration trace's poses.
#pragma once

#include <cmath>
#include <vector>

namespace rendezvous {

// A disc's cells in one row: dx in [-half_width, half_width] at dy.
struct DiscRow {
  int dy;
  int half_width;
};

// The cells whose centres lie within `radius_m` of the centre cell's, by dy
// from the lowest row up.
inline std::vector<DiscRow> DiscRows(double radius_m, double resolution_m) {
  const int reach = static_cast<int>(std::ceil(radius_m / resolution_m));
  const double limit = radius_m / resolution_m;
  std::vector<DiscRow> rows;
  for (int dy = -reach; dy <= reach; ++dy) {
    int half_width = -1;
    for (int dx = 0; dx <= reach; ++dx) {
      if (std::hypot(dx, dy) <= limit) half_width = dx;
    }
    if (half_width >= 0) rows.push_back({dy, half_width});
  }
  return rows;
}

}  // namespace rendezvous
