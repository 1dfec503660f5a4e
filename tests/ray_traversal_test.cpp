#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <vector>

#include "agent/growable_grid.h"
#include "common/ray_traversal.h"

namespace rendezvous {
namespace {

TEST_CASE("ray traversal: consecutive cells share an edge, from the origin's cell to the range") {
  GridLimits limits;
  limits.resolution = 0.5;
  std::vector<CellIndex> cells;
  const double stopped = TraverseRay(limits, {0.25, 0.25}, 0.0, 2.0, [&](const CellIndex& cell) {
    cells.push_back(cell);
    return true;
  });
  CHECK(stopped == 2.0);
  // Cells x in [0, 0.5), ..., [2.0, 2.5): the last is entered at 1.75 m, the next would be at 2.25 m.
  REQUIRE(cells.size() == 5u);
  for (int i = 0; i < 5; ++i) CHECK((cells[i] == CellIndex{i, 0}));
  // Stopped by the visit: the distance at which that cell was entered.
  CHECK(TraverseRay(limits, {0.25, 0.25}, 0.0, 5.0, [](const CellIndex& cell) { return cell.x < 3; }) == 1.25);
}

TEST_CASE("ray traversal: the flat walk visits TraverseRay's cells in the same order, at any angle") {
  GridLimits limits;
  limits.resolution = 0.05;
  const CellBox box{{-120, -90}, 250, 200};
  // A row-major grid, and tiled storage (its tiles cut across the box).
  const TileLayout tiles(box);
  for (const bool tiled : {false, true}) {
    CAPTURE(tiled);
    const auto flat_of = [&](const CellIndex& cell) { return tiled ? tiles.Flat(cell) : box.Flat(cell); };
    std::vector<int> row_parts, column_parts;
    for (int y = 0; y < box.height; ++y) row_parts.push_back(flat_of({box.min.x, box.min.y + y}));
    for (int x = 0; x < box.width; ++x) column_parts.push_back(flat_of({box.min.x + x, box.min.y}) - row_parts[0]);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> offset(-0.2, 0.2), angle(-M_PI, M_PI);
    std::vector<double> angles = {0.0, M_PI / 2, M_PI, -M_PI / 2, M_PI / 4, -3 * M_PI / 4};
    for (int i = 0; i < 500; ++i) angles.push_back(angle(rng));
    int differences = 0, visited = 0;
    for (size_t k = 0; k < angles.size(); ++k) {
      const double a = angles[k];
      // Origins on cell corners too, where ties between the axes happen.
      const Point2 origin = k % 3 == 0 ? Point2(0.05, -0.1) : Point2(offset(rng), offset(rng));
      const double range = 4.0;
      std::vector<int> expected, flat;
      TraverseRay(limits, origin, std::cos(a), std::sin(a), range, [&](const CellIndex& cell) {
        expected.push_back(flat_of(cell));
        return true;
      });
      const auto walk = [&](auto&& visit) {
        TraverseRayFlat(limits, box.min, row_parts.data(), column_parts.data(), origin, std::cos(a), std::sin(a),
                        range, visit);
      };
      walk([&](int cell) {
        flat.push_back(cell);
        return true;
      });
      differences += expected != flat;
      visited += static_cast<int>(flat.size());
      // Stopping early stops both at the same cell.
      const int stop = expected[expected.size() / 2];
      std::vector<int> until;
      walk([&](int cell) {
        until.push_back(cell);
        return cell != stop;
      });
      differences += until != std::vector<int>(expected.begin(), expected.begin() + expected.size() / 2 + 1);
    }
    CHECK(differences == 0);
    CHECK(visited > 500 * 80);  // 4 m at 0.05 m: 80 to 113 cells a ray.
  }
}

}  // namespace
}  // namespace rendezvous
