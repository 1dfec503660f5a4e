// Exact traversal of the grid cells a ray crosses (Amanatides & Woo 1987, "A
// fast voxel traversal algorithm"), shared by the simulated lidar and the
// robot's map updates. Consecutive cells share an edge.
#pragma once

#include <cmath>
#include <limits>
#include <utility>

#include "common/grid.h"

namespace rendezvous {

// The state of one traversal: the current cell, the step direction on each
// axis, and the distance (in cells) along the ray to the next x and y cell
// edge. Both traversals below step it alike, so they visit the same cells.
struct RayWalk {
  RayWalk(const GridLimits& limits, const Point2& origin, double direction_x, double direction_y) {
    const Point2 start = (origin - limits.origin) / limits.resolution;  // In cell units.
    cell = {static_cast<int>(std::floor(start.x())), static_cast<int>(std::floor(start.y()))};
    step_x = direction_x > 0 ? 1 : -1;
    step_y = direction_y > 0 ? 1 : -1;
    constexpr double kInfinity = std::numeric_limits<double>::infinity();
    delta_x = direction_x != 0 ? std::abs(1.0 / direction_x) : kInfinity;
    delta_y = direction_y != 0 ? std::abs(1.0 / direction_y) : kInfinity;
    next_x = direction_x > 0   ? (cell.x + 1 - start.x()) * delta_x
             : direction_x < 0 ? (start.x() - cell.x) * delta_x
                               : kInfinity;
    next_y = direction_y > 0   ? (cell.y + 1 - start.y()) * delta_y
             : direction_y < 0 ? (start.y() - cell.y) * delta_y
                               : kInfinity;
  }
  CellIndex cell;
  int step_x, step_y;
  double delta_x, delta_y, next_x, next_y;
};

// Calls `visit(cell)` for each cell from the one holding `origin` along the
// unit vector (`direction_x`, `direction_y`), until `visit` returns false or
// the ray has gone `max_range` metres. Returns the distance at which the
// visited cell that stopped it was entered (0 for the origin cell), or
// `max_range`. Only the limits' resolution and origin are used: cells need
// not lie inside the grid.
template <typename Visit>
double TraverseRay(const GridLimits& limits, const Point2& origin, double direction_x, double direction_y,
                   double max_range, Visit&& visit) {
  RayWalk ray(limits, origin, direction_x, direction_y);
  const double max_cells = max_range / limits.resolution;
  double travelled = 0.0;
  while (travelled < max_cells) {
    if (!visit(ray.cell)) return std::min(travelled * limits.resolution, max_range);
    if (ray.next_x < ray.next_y) {
      travelled = ray.next_x;
      ray.next_x += ray.delta_x;
      ray.cell.x += ray.step_x;
    } else {
      travelled = ray.next_y;
      ray.next_y += ray.delta_y;
      ray.cell.y += ray.step_y;
    }
  }
  return max_range;
}

// TraverseRay's cells, in the same order, as indices into a grid whose
// index of a cell is a part from its row plus a part from its column (a
// row-major grid, or the tiled storage of agent/growable_grid.h):
// `visit(row_parts[y - first.y] + column_parts[x - first.x])` instead of
// `visit(cell)`, with no bounds tests, for the map update's beam loop. The
// tables must cover every cell within `max_range` of `origin`.
template <typename Visit>
void TraverseRayFlat(const GridLimits& limits, const CellIndex& first, const int* row_parts,
                     const int* column_parts, const Point2& origin, double direction_x, double direction_y,
                     double max_range, Visit&& visit) {
  RayWalk ray(limits, origin, direction_x, direction_y);
  const double max_cells = max_range / limits.resolution;
  const int* row = row_parts + (ray.cell.y - first.y);
  const int* column = column_parts + (ray.cell.x - first.x);
  double travelled = 0.0;
  while (travelled < max_cells) {
    if (!visit(*row + *column)) return;
    if (ray.next_x < ray.next_y) {
      travelled = ray.next_x;
      ray.next_x += ray.delta_x;
      column += ray.step_x;
    } else {
      travelled = ray.next_y;
      ray.next_y += ray.delta_y;
      row += ray.step_y;
    }
  }
}

// The same along `angle` (radians).
template <typename Visit>
double TraverseRay(const GridLimits& limits, const Point2& origin, double angle, double max_range,
                   Visit&& visit) {
  return TraverseRay(limits, origin, std::cos(angle), std::sin(angle), max_range, std::forward<Visit>(visit));
}

}  // namespace rendezvous
