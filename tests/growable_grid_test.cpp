#include <doctest/doctest.h>

#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <vector>

#include "agent/growable_grid.h"

namespace rendezvous {
namespace {

// Pages of this process held in memory now (/proc/self/statm).
long ResidentPages() {
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  statm >> size >> resident;
  return resident;
}

TEST_CASE("tile layout: every cell of a box, negative coordinates too, has its own index and comes back from it") {
  const CellBox box{{-150, -70}, 230, 140};  // Tiles cut across it on both axes.
  const TileLayout layout(box);
  std::set<int> seen;
  int mismatches = 0;
  for (int y = box.min.y; y < box.min.y + box.height; ++y) {
    for (int x = box.min.x; x < box.min.x + box.width; ++x) {
      const int flat = layout.Flat({x, y});
      seen.insert(flat);
      mismatches += flat != layout.RowPart(y) + layout.ColumnPart(x) || layout.Unflat(flat) != CellIndex{x, y} ||
                    flat < 0 || flat >= layout.tile_count() * TileLayout::kTileCells;
    }
  }
  CHECK(mismatches == 0);
  CHECK(seen.size() == static_cast<size_t>(box.CellCount()));
  // -150..79 meets tiles -3..1 (5), -70..69 meets -2..1 (4).
  CHECK(layout.tile_count() == 20);
  CHECK(layout.TileBox(0) == CellBox{{-192, -128}, 64, 64});
}

TEST_CASE("growable grid: growing in any direction keeps every value, and cells outside the box read zero") {
  GrowableGrid<float> grid;
  CHECK(grid.Get({0, 0}) == 0.0f);
  std::mt19937 rng(3);
  std::map<std::pair<int, int>, float> written;  // The last value of each cell written.
  CellBox box{{-5, -5}, 10, 10};
  grid.Grow(box);
  for (int round = 0; round < 6; ++round) {
    std::uniform_int_distribution<int> x(box.min.x, box.min.x + box.width - 1), y(box.min.y, box.min.y + box.height - 1);
    for (int i = 0; i < 50; ++i) {
      const CellIndex cell{x(rng), y(rng)};
      grid.at(cell) = static_cast<float>(round * 100 + i + 1);
      written[{cell.x, cell.y}] = grid.at(cell);
    }
    // Alternately far to the lower left and to the upper right.
    box = round % 2 == 0 ? CellBox{{box.min.x - 90, box.min.y - 40}, box.width + 90, box.height + 40}
                         : CellBox{box.min, box.width + 130, box.height + 70};
    grid.Grow(box);
    CHECK(grid.box() == box);
    int lost = 0;
    for (const auto& [cell, value] : written) lost += grid.Get({cell.first, cell.second}) != value;
    CHECK(lost == 0);
  }
  // The last value written to each cell is there; the rest is zero.
  std::vector<float> expected(box.CellCount(), 0.0f);
  for (const auto& [cell, value] : written) expected[box.Flat({cell.first, cell.second})] = value;
  int differences = 0;
  for (int flat = 0; flat < box.CellCount(); ++flat) differences += grid.at(box.Unflat(flat)) != expected[flat];
  CHECK(differences == 0);
  CHECK(grid.Get({box.min.x - 1, box.min.y}) == 0.0f);
}

TEST_CASE("growable grid: a row's runs follow the tiles, in order, and cover the row once") {
  GrowableGrid<std::uint16_t> grid;
  grid.Grow({{-100, -3}, 300, 6});
  std::vector<int> counts;
  CellIndex next{-70, 1};
  grid.ForEachRun(1, -70, 140, [&](std::uint16_t* run, int count) {
    CHECK(run == &grid.at(next));
    for (int i = 0; i < count; ++i) run[i] = static_cast<std::uint16_t>(run[i] + 1);
    counts.push_back(count);
    next.x += count;
  });
  // Tiles break the row at -64, 0, 64 and 128.
  CHECK(counts == std::vector<int>{6, 64, 64, 64, 13});
  int wrong = 0;
  for (int x = -100; x < 200; ++x) wrong += grid.at({x, 1}) != (x >= -70 && x <= 140 ? 1 : 0) || grid.at({x, 0}) != 0;
  CHECK(wrong == 0);
}


TEST_CASE("growable grid: the written tiles are visited, each once with its box and values, the others not") {
  GrowableGrid<float> grid;
  grid.Grow({{-200, -150}, 400, 300});
  grid.at({-130, -100}) = 1.5f;  // Tile (-3, -2).
  grid.at({70, 20}) = -2.0f;     // Tile (1, 0).
  grid.at({71, 21}) = 3.0f;      // The same tile.
  const float read = grid.Get({0, 0});  // A read writes nothing.
  CHECK(read == 0.0f);
  std::map<std::pair<int, int>, float> sums;
  int visits = 0;
  grid.ForEachWrittenTile([&](const CellBox& tile, const float* values) {
    ++visits;
    CHECK(tile.width == TileLayout::kTileSide);
    CHECK(tile.height == TileLayout::kTileSide);
    float sum = 0.0f;
    for (int row = 0; row < tile.height; ++row) {
      for (int column = 0; column < tile.width; ++column) {
        const float value = values[row * tile.width + column];
        CHECK(value == grid.Get({tile.min.x + column, tile.min.y + row}));
        sum += value;
      }
    }
    sums[{tile.min.x, tile.min.y}] = sum;
  });
  CHECK(visits == 2);
  CHECK(sums == std::map<std::pair<int, int>, float>{{{-192, -128}, 1.5f}, {{64, 0}, 1.0f}});
}
TEST_CASE("growable grid: copies hold the same values, and a copy over a smaller box holds only that box's") {
  GrowableGrid<std::uint8_t> grid;
  const CellBox box{{-200, -200}, 400, 400};
  grid.Grow(box);
  for (int i = -150; i < 150; i += 7) grid.at({i, i / 2}) = static_cast<std::uint8_t>(i & 0x7f) | 1;
  const GrowableGrid<std::uint8_t> copy = grid;
  const CellBox part{{-30, -20}, 50, 40};
  const GrowableGrid<std::uint8_t> over = grid.Over(part);
  CHECK(copy.box() == box);
  CHECK(over.box() == part);
  int differences = 0;
  for (int flat = 0; flat < box.CellCount(); ++flat) {
    const CellIndex cell = box.Unflat(flat);
    differences += copy.at(cell) != grid.at(cell);
    differences += over.Get(cell) != (part.Contains(cell) ? grid.at(cell) : 0);
  }
  CHECK(differences == 0);
  // Growing the smaller copy back shows zero, not the original's cells
  // beyond its box that shared its tiles.
  GrowableGrid<std::uint8_t> regrown = over;
  regrown.Grow(box);
  int leaked = 0;
  for (int flat = 0; flat < box.CellCount(); ++flat) {
    const CellIndex cell = box.Unflat(flat);
    leaked += !part.Contains(cell) && regrown.at(cell) != 0;
  }
  CHECK(leaked == 0);
}

TEST_CASE("tile layout: growth beyond the tiles adds margins on the sides that grow, so a box growing by eighths is rarely re-laid") {
  constexpr int kMargin = TileLayout::kFirstMargin, kSide = TileLayout::kTileSide;
  const CellBox start{{0, 0}, 100, 100};  // Tiles 0..1 on both axes.
  CHECK(TileLayout::GrownToCover(TileLayout(), start) ==
        TileLayout(CellBox{{-kMargin * kSide, -kMargin * kSide}, (2 + 2 * kMargin) * kSide, (2 + 2 * kMargin) * kSide}));
  const TileLayout tight(start);
  CHECK(TileLayout::GrownToCover(tight, {{10, 10}, 50, 50}) == tight);
  const TileLayout grown = TileLayout::GrownToCover(tight, {{0, 0}, 140, 100});  // Needs tile 2 in x.
  CHECK(grown.Covers(tight));
  CHECK(grown == TileLayout(CellBox{{0, 0}, (3 + kMargin) * kSide, 2 * kSide}));  // Only x grows.
  CellBox box{{-20, -20}, 40, 40};
  GrowableGrid<std::uint8_t> grid;
  grid.Grow(box);
  int relaid = 0;
  for (int i = 0; i < 20; ++i) {
    const TileLayout before = grid.layout();
    box = GrownToContain(box, {{box.min.x - 1, box.min.y - 1}, box.width + 2, box.height + 2});
    grid.Grow(box);
    relaid += grid.layout() != before;
    CHECK(grid.layout().Covers(TileLayout(box)));
  }
  CHECK(box.width > 2000);  // 20 growths by about a quarter (an eighth on each side).
  CHECK(relaid <= 6);
}

TEST_CASE("growable grid: cells never written hold no memory, in the grid and in its copies") {
  const long page_bytes = sysconf(_SC_PAGESIZE);
  const long before = ResidentPages();
  GrowableGrid<float> grid;
  grid.Grow({{-4000, -4000}, 8000, 8000});  // 256 MB if it were dense.
  grid.at({-3900, -3900}) = 1.0f;
  grid.at({3900, 3900}) = 2.0f;
  grid.Grow({{-4100, -4000}, 8100, 8100});  // Moves both tiles.
  const GrowableGrid<float> copy = grid;
  const long held_mb = (ResidentPages() - before) * page_bytes / (1 << 20);
  CHECK(copy.at({-3900, -3900}) == 1.0f);
  CHECK(copy.at({3900, 3900}) == 2.0f);
  CHECK(grid.at({0, 0}) == 0.0f);
  CHECK(held_mb < 8);
}

}  // namespace
}  // namespace rendezvous
