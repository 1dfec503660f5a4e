// A grid over an integer cell box that can grow in any direction: the robot
// does not know how large the building is, so its map starts small around
// its start pose and expands as the lidar sees further.
//
// Storage is tiled and sparse. Cells lie in square tiles aligned to
// multiples of kTileSide in cell coordinates, in anonymous memory the system
// maps page by page when first touched: a tile nobody wrote or read (unknown
// space around and inside the building, the margins growth leaves, the
// corners of a box turned against the building's walls) holds no memory.
// (Where the kernel maps a shared zero page on reads, as Linux does by
// default, reading costs no memory either; a kernel booted without it, as
// some virtual machines are, gives a page to each tile read.)
#pragma once

#include <sys/mman.h>

#include <algorithm>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <new>
#include <stdexcept>
#include <type_traits>
#include <utility>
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
  // Row-major index, for vectors laid over the box.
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

// Anonymous memory that reads as zero bytes until written; the system gives
// it a page when a page is first touched. Huge pages are declined, so a lone
// write costs one small page.
class ZeroPages {
 public:
  ZeroPages() = default;
  ZeroPages(const ZeroPages&) = delete;
  ZeroPages& operator=(const ZeroPages&) = delete;
  ZeroPages(ZeroPages&& other) noexcept { swap(other); }
  ZeroPages& operator=(ZeroPages&& other) noexcept {
    ZeroPages(std::move(other)).swap(*this);
    return *this;
  }
  ~ZeroPages() {
    if (data_) munmap(data_, bytes_);
  }
  void swap(ZeroPages& other) noexcept {
    std::swap(data_, other.data_);
    std::swap(bytes_, other.bytes_);
  }

  void* data() const { return data_; }
  std::size_t bytes() const { return bytes_; }
  // Grows to `bytes`, keeping what was written (the pages move, they are not
  // copied); new bytes read as zero.
  void Resize(std::size_t bytes) {
    if (bytes <= bytes_) return;
    void* memory = data_ ? mremap(data_, bytes_, bytes, MREMAP_MAYMOVE)
                         : mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (memory == MAP_FAILED) throw std::bad_alloc();
    madvise(memory, bytes, MADV_NOHUGEPAGE);
    data_ = memory;
    bytes_ = bytes;
  }

 private:
  void* data_ = nullptr;
  std::size_t bytes_ = 0;
};

// Where the cells of a box lie in tiled storage: tile after tile, row-major
// over the tiles that meet the box, and row-major within a tile. A cell's
// index is the sum of a part from its row and a part from its column, so a
// walk along a row or a column can carry the two parts apart.
class TileLayout {
 public:
  static constexpr int kTileShift = 6;
  static constexpr int kTileSide = 1 << kTileShift;  // A tile of bytes is one 4 KiB page.
  static constexpr int kTileCells = kTileSide * kTileSide;

  TileLayout() = default;
  // The tiles that meet `box`.
  explicit TileLayout(const CellBox& box) {
    if (box.width <= 0 || box.height <= 0) return;
    tile_min_x_ = box.min.x >> kTileShift;
    tile_min_y_ = box.min.y >> kTileShift;
    tiles_x_ = ((box.min.x + box.width - 1) >> kTileShift) - tile_min_x_ + 1;
    tiles_y_ = ((box.min.y + box.height - 1) >> kTileShift) - tile_min_y_ + 1;
  }
  // Tiles covering `box` and `current`'s tiles, each side that has to grow
  // extended by half the current tiles' extent on that axis (at least
  // kFirstMargin tiles; the first layout by kFirstMargin on every side):
  // tiles nobody touches cost no memory, and a box that grows by eighths
  // then crosses into new tiles, and is copied, rarely.
  static constexpr int kFirstMargin = 8;
  static TileLayout GrownToCover(const TileLayout& current, const CellBox& box) {
    const TileLayout needed(box);
    if (needed.tile_count() == 0 || current.Covers(needed)) return current;
    if (current.tile_count() == 0) {
      TileLayout first = needed;
      first.tile_min_x_ -= kFirstMargin;
      first.tile_min_y_ -= kFirstMargin;
      first.tiles_x_ += 2 * kFirstMargin;
      first.tiles_y_ += 2 * kFirstMargin;
      return first;
    }
    const int grow_x = std::max(kFirstMargin, current.tiles_x_ / 2);
    const int grow_y = std::max(kFirstMargin, current.tiles_y_ / 2);
    int min_x = current.tile_min_x_, min_y = current.tile_min_y_;
    int end_x = min_x + current.tiles_x_, end_y = min_y + current.tiles_y_;
    if (needed.tile_min_x_ < min_x) min_x = needed.tile_min_x_ - grow_x;
    if (needed.tile_min_y_ < min_y) min_y = needed.tile_min_y_ - grow_y;
    if (needed.tile_min_x_ + needed.tiles_x_ > end_x) end_x = needed.tile_min_x_ + needed.tiles_x_ + grow_x;
    if (needed.tile_min_y_ + needed.tiles_y_ > end_y) end_y = needed.tile_min_y_ + needed.tiles_y_ + grow_y;
    TileLayout grown;
    grown.tile_min_x_ = min_x;
    grown.tile_min_y_ = min_y;
    grown.tiles_x_ = end_x - min_x;
    grown.tiles_y_ = end_y - min_y;
    return grown;
  }
  // Whether every tile of `other` is one of these.
  bool Covers(const TileLayout& other) const {
    return other.tile_count() == 0 ||
           (other.tile_min_x_ >= tile_min_x_ && other.tile_min_y_ >= tile_min_y_ &&
            other.tile_min_x_ + other.tiles_x_ <= tile_min_x_ + tiles_x_ &&
            other.tile_min_y_ + other.tiles_y_ <= tile_min_y_ + tiles_y_);
  }

  int RowPart(int y) const {
    return ((((y >> kTileShift) - tile_min_y_) * tiles_x_) << (2 * kTileShift)) +
           ((y & (kTileSide - 1)) << kTileShift);
  }
  int ColumnPart(int x) const { return (((x >> kTileShift) - tile_min_x_) << (2 * kTileShift)) + (x & (kTileSide - 1)); }
  int Flat(const CellIndex& cell) const { return RowPart(cell.y) + ColumnPart(cell.x); }
  CellIndex Unflat(int flat) const {
    const int tile = flat >> (2 * kTileShift), within = flat & (kTileCells - 1);
    return {((tile_min_x_ + tile % tiles_x_) << kTileShift) + (within & (kTileSide - 1)),
            ((tile_min_y_ + tile / tiles_x_) << kTileShift) + (within >> kTileShift)};
  }
  int tile_count() const { return tiles_x_ * tiles_y_; }
  // The box of the cells of tile `tile` (an index in [0, tile_count())).
  CellBox TileBox(int tile) const {
    return {{(tile_min_x_ + tile % tiles_x_) << kTileShift, (tile_min_y_ + tile / tiles_x_) << kTileShift},
            kTileSide,
            kTileSide};
  }
  bool operator==(const TileLayout& other) const {
    return tile_min_x_ == other.tile_min_x_ && tile_min_y_ == other.tile_min_y_ && tiles_x_ == other.tiles_x_ &&
           tiles_y_ == other.tiles_y_;
  }
  bool operator!=(const TileLayout& other) const { return !(*this == other); }

 private:
  int tile_min_x_ = 0, tile_min_y_ = 0, tiles_x_ = 0, tiles_y_ = 0;
};

// Cells of type T, zero bytes until written, over a box that only grows.
template <typename T>
class GrowableGrid {
  static_assert(std::is_trivially_copyable_v<T>);

 public:
  GrowableGrid() = default;
  GrowableGrid(GrowableGrid&& other) noexcept { swap(other); }
  GrowableGrid& operator=(GrowableGrid&& other) noexcept {
    GrowableGrid(std::move(other)).swap(*this);
    return *this;
  }
  // Copies the tiles that hold a value; the others hold no memory in the copy either.
  GrowableGrid(const GrowableGrid& other) { CopyOver(other, other.box_, other.layout_); }
  GrowableGrid& operator=(const GrowableGrid& other) {
    if (this != &other) GrowableGrid(other).swap(*this);
    return *this;
  }
  void swap(GrowableGrid& other) noexcept {
    std::swap(box_, other.box_);
    std::swap(layout_, other.layout_);
    storage_.swap(other.storage_);
    written_.swap(other.written_);
  }

  const CellBox& box() const { return box_; }
  bool Contains(const CellIndex& cell) const { return box_.Contains(cell); }
  // The index of `cell` (inside box()) for operator[].
  int Flat(const CellIndex& cell) const { return layout_.Flat(cell); }
  const TileLayout& layout() const { return layout_; }

  // Non-const access counts as a write to the cell's tile (see written_).
  T& at(const CellIndex& cell) {
    assert(box_.Contains(cell));
    return (*this)[layout_.Flat(cell)];
  }
  const T& at(const CellIndex& cell) const {
    assert(box_.Contains(cell));
    return cells()[layout_.Flat(cell)];
  }
  // The value at `cell`, or zero outside the box.
  T Get(const CellIndex& cell) const { return box_.Contains(cell) ? at(cell) : T{}; }
  // Whether the tile of `cell` (inside the box) may hold a value; when not,
  // every cell of the tile is zero, and a loop may skip it unread.
  bool TileWritten(const CellIndex& cell) const { return written_[layout_.Flat(cell) >> (2 * TileLayout::kTileShift)]; }
  T& operator[](int flat) {
    written_[flat >> (2 * TileLayout::kTileShift)] = 1;
    return cells()[flat];
  }
  const T& operator[](int flat) const { return cells()[flat]; }
  // The storage, for loops that only read: cell `cell` is data()[Flat(cell)].
  const T* data() const { return cells(); }

  // Calls `visit(tile_box, values)` for each tile that may hold a value (see
  // TileWritten), with the tile's kTileCells values row by row.
  template <typename Visit>
  void ForEachWrittenTile(Visit&& visit) const {
    for (int tile = 0; tile < layout_.tile_count(); ++tile) {
      if (written_[tile]) visit(layout_.TileBox(tile), cells() + static_cast<std::size_t>(tile) * TileLayout::kTileCells);
    }
  }

  // Calls `visit(run, count)` for the runs of consecutive storage, one per
  // tile, that make up cells [x0, x1] of row y (all inside the box), in
  // order of x.
  template <typename Visit>
  void ForEachRun(int y, int x0, int x1, Visit&& visit) {
    assert(box_.Contains(CellIndex{x0, y}) && box_.Contains(CellIndex{x1, y}));
    const int row = layout_.RowPart(y);
    for (int x = x0; x <= x1;) {
      const int run_end = std::min(x1, x | (TileLayout::kTileSide - 1));
      visit(&(*this)[row + layout_.ColumnPart(x)], run_end - x + 1);
      x = run_end + 1;
    }
  }

  // Grows the grid over `box`, which contains box(), keeping every value.
  // Within the tiles already laid out this moves nothing; beyond them the
  // tiles grow by half (TileLayout::GrownToCover).
  void Grow(const CellBox& box) { Grow(box, TileLayout::GrownToCover(layout_, box)); }
  // The same in tiles `layout`, which covers `box` and the present tiles:
  // for grids that must index their cells as another grid does.
  void Grow(const CellBox& box, const TileLayout& layout) {
    assert(box.Contains(box_) && layout.Covers(TileLayout(box)) && layout.Covers(layout_));
    if (layout == layout_) {
      box_ = box;
      return;
    }
    GrowableGrid grown;
    grown.CopyOver(*this, box, layout);
    swap(grown);
  }

  // A grid over `box` holding this grid's values there (zero where this grid
  // has no cells), in the tiles that meet `box`.
  GrowableGrid Over(const CellBox& box) const {
    GrowableGrid copy;
    copy.CopyOver(*this, box, TileLayout(box));
    return copy;
  }

 private:
  T* cells() const { return static_cast<T*>(storage_.data()); }

  // Lays this (empty) grid over `box` in tiles `layout` (covering it) and
  // copies the values of `source` there, tile by tile, skipping the tiles of
  // `source` that hold no value (never written, so never touched): cells
  // outside a grid's box are zero, so whole tiles may be copied.
  void CopyOver(const GrowableGrid& source, const CellBox& box, const TileLayout& layout) {
    box_ = box;
    layout_ = layout;
    storage_ = ZeroPages();
    // Indices are ints: 2^31 cells (a square of 46,000 cells a side) at most.
    if (layout_.tile_count() > std::numeric_limits<int>::max() / TileLayout::kTileCells) {
      throw std::length_error("a grid of more than 2^31 cells");
    }
    written_.assign(static_cast<std::size_t>(layout_.tile_count()), 0);
    if (layout_.tile_count() == 0) return;
    storage_.Resize(static_cast<std::size_t>(layout_.tile_count()) * TileLayout::kTileCells * sizeof(T));
    for (int tile = 0; tile < source.layout_.tile_count(); ++tile) {
      const CellBox tile_box = source.layout_.TileBox(tile);
      const T* from = source.cells() + static_cast<std::size_t>(tile) * TileLayout::kTileCells;
      if (!source.written_[tile] || !TileMeets(tile_box, box) || AllZero(from)) continue;
      const int to = layout_.Flat(tile_box.min);
      std::memcpy(cells() + to, from, TileLayout::kTileCells * sizeof(T));
      written_[to >> (2 * TileLayout::kTileShift)] = 1;
    }
    if (!box.Contains(source.box_)) ClearOutside();
  }
  // Whether `tile` (a tile's box) has a cell in `box`.
  static bool TileMeets(const CellBox& tile, const CellBox& box) {
    return tile.min.x < box.min.x + box.width && box.min.x < tile.min.x + tile.width &&
           tile.min.y < box.min.y + box.height && box.min.y < tile.min.y + tile.height;
  }
  static bool AllZero(const T* tile) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(tile);
    constexpr std::size_t kBytes = TileLayout::kTileCells * sizeof(T);
    for (std::size_t offset = 0; offset < kBytes; offset += 64) {
      std::uint64_t words[8];
      std::memcpy(words, bytes + offset, sizeof words);
      std::uint64_t any = 0;
      for (const std::uint64_t word : words) any |= word;
      if (any != 0) return false;
    }
    return true;
  }
  // Zeroes the cells of the laid-out tiles that lie outside the box (copied
  // whole from a grid whose box reached further).
  void ClearOutside() {
    for (int tile = 0; tile < layout_.tile_count(); ++tile) {
      const CellBox tile_box = layout_.TileBox(tile);
      T* const cells = this->cells() + static_cast<std::size_t>(tile) * TileLayout::kTileCells;
      if (!written_[tile] || box_.Contains(tile_box)) continue;
      // Writes only where a value lies: a zero written to a page never
      // written would give it memory.
      static const T kZero{};
      for (int flat = 0; flat < TileLayout::kTileCells; ++flat) {
        if (std::memcmp(&cells[flat], &kZero, sizeof(T)) != 0 &&
            !box_.Contains(layout_.Unflat(tile * TileLayout::kTileCells + flat))) {
          cells[flat] = T{};
        }
      }
    }
  }

  CellBox box_;
  TileLayout layout_;
  ZeroPages storage_;
  // Per tile: whether anything may have been written to it. Growth and
  // copies read only these, so they touch no page that was never touched.
  std::vector<std::uint8_t> written_;
};

}  // namespace rendezvous
