// A dense grid over an integer cell box that can grow in any direction: the
// robot does not know how large the building is, so its map starts small
// around its start pose and expands as the lidar sees further.
#pragma once

#include <algorithm>
#include <cassert>
#include <vector>

#include "common/grid.h"

namespace rendezvous {

// An axis-aligned box of cells [min.x, min.x + width) x [min.y, min.y + height).
struct CellBox {
  CellIndex min;
  int width = 0;
  int height = 0;

  bool Contains(const CellIndex& cell) const {
    return cell.x >= min.x && cell.y >= min.y && cell.x < min.x + width && cell.y < min.y + height;
  }
  bool Contains(const CellBox& other) const {
    return other.width <= 0 || other.height <= 0 ||
           (Contains(other.min) &&
            Contains(CellIndex{other.min.x + other.width - 1, other.min.y + other.height - 1}));
  }
  int Flat(const CellIndex& cell) const { return (cell.y - min.y) * width + (cell.x - min.x); }
  CellIndex Unflat(int index) const { return {min.x + index % width, min.y + index / width}; }
  int CellCount() const { return width * height; }
  bool operator==(const CellBox& other) const {
    return min == other.min && width == other.width && height == other.height;
  }
  bool operator!=(const CellBox& other) const { return !(*this == other); }
};

// The smallest box containing both boxes, each side that grows enlarged by an
// eighth of the current extent so that repeated growth is amortised (a
// quarter held 15% more memory for no time saved; see docs/benchmarks.md).
inline CellBox GrownToContain(const CellBox& current, const CellBox& wanted) {
  if (current.width == 0) return wanted;
  int min_x = std::min(current.min.x, wanted.min.x);
  int min_y = std::min(current.min.y, wanted.min.y);
  int max_x = std::max(current.min.x + current.width, wanted.min.x + wanted.width);
  int max_y = std::max(current.min.y + current.height, wanted.min.y + wanted.height);
  const int grow_x = current.width / 8, grow_y = current.height / 8;
  if (min_x < current.min.x) min_x -= grow_x;
  if (min_y < current.min.y) min_y -= grow_y;
  if (max_x > current.min.x + current.width) max_x += grow_x;
  if (max_y > current.min.y + current.height) max_y += grow_y;
  return {{min_x, min_y}, max_x - min_x, max_y - min_y};
}

template <typename T>
class GrowableGrid {
 public:
  explicit GrowableGrid(T fill = T()) : fill_(fill) {}

  const CellBox& box() const { return box_; }
  bool Contains(const CellIndex& cell) const { return box_.Contains(cell); }

  T& at(const CellIndex& cell) {
    assert(box_.Contains(cell));
    return cells_[box_.Flat(cell)];
  }
  const T& at(const CellIndex& cell) const {
    assert(box_.Contains(cell));
    return cells_[box_.Flat(cell)];
  }
  // The value at `cell`, or the fill value outside the box.
  T Get(const CellIndex& cell) const { return box_.Contains(cell) ? at(cell) : fill_; }
  T& operator[](int flat) { return cells_[flat]; }
  const T& operator[](int flat) const { return cells_[flat]; }

  // Re-lays the grid over `box`, keeping the values inside both boxes.
  void Reshape(const CellBox& box) {
    if (box == box_) return;
    std::vector<T> cells(static_cast<size_t>(box.CellCount()), fill_);
    const int x0 = std::max(box.min.x, box_.min.x);
    const int x1 = std::min(box.min.x + box.width, box_.min.x + box_.width);
    const int y0 = std::max(box.min.y, box_.min.y);
    const int y1 = std::min(box.min.y + box.height, box_.min.y + box_.height);
    for (int y = y0; y < y1 && x0 < x1; ++y) {
      std::copy_n(&cells_[box_.Flat({x0, y})], x1 - x0, &cells[box.Flat({x0, y})]);
    }
    cells_.swap(cells);
    box_ = box;
  }

 private:
  T fill_;
  CellBox box_;
  std::vector<T> cells_;
};

}  // namespace rendezvous
