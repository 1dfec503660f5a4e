// Exact traversal of the grid cells a ray crosses (Amanatides & Woo 1987, "A
// fast voxel traversal algorithm"), shared by the simulated lidar and the
// robot's map updates. Consecutive cells share an edge.
#pragma once

#include <cmath>
#include <limits>
#include <utility>

#include "common/grid.h"

namespace rendezvous {

// Calls `visit(cell)` for each cell from the one holding `origin` along the
// unit vector (`direction_x`, `direction_y`), until `visit` returns false or
// the ray has gone `max_range` metres. Returns the distance at which the
// visited cell that stopped it was entered (0 for the origin cell), or
// `max_range`. Only the limits' resolution and origin are used: cells need
// not lie inside the grid.
template <typename Visit>
double TraverseRay(const GridLimits& limits, const Point2& origin, double direction_x, double direction_y,
                   double max_range, Visit&& visit) {
  const Point2 start = (origin - limits.origin) / limits.resolution;  // In cell units.
  CellIndex cell{static_cast<int>(std::floor(start.x())), static_cast<int>(std::floor(start.y()))};
  const int step_x = direction_x > 0 ? 1 : -1, step_y = direction_y > 0 ? 1 : -1;
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  const double delta_x = direction_x != 0 ? std::abs(1.0 / direction_x) : kInfinity;
  const double delta_y = direction_y != 0 ? std::abs(1.0 / direction_y) : kInfinity;
  double next_x = direction_x > 0   ? (cell.x + 1 - start.x()) * delta_x
                  : direction_x < 0 ? (start.x() - cell.x) * delta_x
                                    : kInfinity;
  double next_y = direction_y > 0   ? (cell.y + 1 - start.y()) * delta_y
                  : direction_y < 0 ? (start.y() - cell.y) * delta_y
                                    : kInfinity;
  const double max_cells = max_range / limits.resolution;
  double travelled = 0.0;
  while (travelled < max_cells) {
    if (!visit(cell)) return std::min(travelled * limits.resolution, max_range);
    if (next_x < next_y) {
      travelled = next_x;
      next_x += delta_x;
      cell.x += step_x;
    } else {
      travelled = next_y;
      next_y += delta_y;
      cell.y += step_y;
    }
  }
  return max_range;
}

// The same along `angle` (radians).
template <typename Visit>
double TraverseRay(const GridLimits& limits, const Point2& origin, double angle, double max_range,
                   Visit&& visit) {
  return TraverseRay(limits, origin, std::cos(angle), std::sin(angle), max_range, std::forward<Visit>(visit));
}

}  // namespace rendezvous
