// Fixed-size 2D grids of cells with a metric frame: the ground-truth building
// map and the images drawn from it.
#pragma once

#include <cassert>
#include <cmath>
#include <vector>

#include "common/geometry.h"

namespace rendezvous {

// Integer cell coordinates; x grows with the metric x axis, y with metric y.
struct CellIndex {
  int x = 0;
  int y = 0;
  bool operator==(const CellIndex& other) const { return x == other.x && y == other.y; }
  bool operator!=(const CellIndex& other) const { return !(*this == other); }
};

// Size and placement of a grid: cell (0, 0) has its lower-left corner at
// `origin`, cells are square with side `resolution` metres.
struct GridLimits {
  double resolution = 0.05;
  Point2 origin = Point2::Zero();
  int width = 0;
  int height = 0;

  bool Contains(const CellIndex& cell) const {
    return cell.x >= 0 && cell.y >= 0 && cell.x < width && cell.y < height;
  }
  CellIndex CellOf(const Point2& point) const {
    return {static_cast<int>(std::floor((point.x() - origin.x()) / resolution)),
            static_cast<int>(std::floor((point.y() - origin.y()) / resolution))};
  }
  Point2 CenterOf(const CellIndex& cell) const {
    return origin + Point2((cell.x + 0.5) * resolution, (cell.y + 0.5) * resolution);
  }
  int Flat(const CellIndex& cell) const { return cell.y * width + cell.x; }
  CellIndex Unflat(int index) const { return {index % width, index / width}; }
  int CellCount() const { return width * height; }
  double CellArea() const { return resolution * resolution; }
};

template <typename T>
class Grid {
 public:
  Grid() = default;
  Grid(const GridLimits& limits, T fill) : limits_(limits), cells_(limits.CellCount(), fill) {
    assert(limits.width >= 0 && limits.height >= 0 && limits.resolution > 0.0);
  }

  const GridLimits& limits() const { return limits_; }
  int width() const { return limits_.width; }
  int height() const { return limits_.height; }

  T& at(const CellIndex& cell) {
    assert(limits_.Contains(cell));
    return cells_[limits_.Flat(cell)];
  }
  const T& at(const CellIndex& cell) const {
    assert(limits_.Contains(cell));
    return cells_[limits_.Flat(cell)];
  }
  T& at(int x, int y) { return at(CellIndex{x, y}); }
  const T& at(int x, int y) const { return at(CellIndex{x, y}); }

  std::vector<T>& cells() { return cells_; }
  const std::vector<T>& cells() const { return cells_; }

 private:
  GridLimits limits_;
  std::vector<T> cells_;
};

}  // namespace rendezvous
