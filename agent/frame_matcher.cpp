#include "agent/frame_matcher.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace rendezvous {

std::optional<FrameMatch> MatchPoints(const OccupancyMap& map, const std::vector<Point2>& given_points,
                                      const Pose2& given_guess, const FrameMatchOptions& options) {
  if (static_cast<int>(given_points.size()) < std::max(1, options.min_points)) return std::nullopt;
  // Rotations turn about the points' centroid: about their frame's origin,
  // tens of metres off for a map's cells, a step would also shift them.
  Point2 pivot = Point2::Zero();
  for (const Point2& point : given_points) pivot += point;
  pivot /= static_cast<double>(given_points.size());
  std::vector<Point2> points;
  points.reserve(given_points.size());
  for (const Point2& point : given_points) points.push_back(point - pivot);
  const Pose2 guess = given_guess * Pose2{pivot.x(), pivot.y(), 0.0};

  const double resolution = map.resolution();
  const int shift_cells = static_cast<int>(std::floor(options.search_m / resolution));
  const int rotation_steps = options.step_rad > 0.0 ? static_cast<int>(std::floor(options.search_rad / options.step_rad)) : 0;

  // Scores of the cells any tried transform can reach: 2 on an occupied
  // cell, 1 beside one. The points at the guess bound them; rotations move
  // a point by at most its distance from the pivot times the angle.
  CellIndex low{std::numeric_limits<int>::max(), std::numeric_limits<int>::max()};
  CellIndex high{std::numeric_limits<int>::min(), std::numeric_limits<int>::min()};
  double reach_m = 0.0;
  for (const Point2& point : points) {
    const CellIndex cell = map.CellOf(guess * point);
    low = {std::min(low.x, cell.x), std::min(low.y, cell.y)};
    high = {std::max(high.x, cell.x), std::max(high.y, cell.y)};
    reach_m = std::max(reach_m, point.norm());
  }
  const int margin = shift_cells + static_cast<int>(std::ceil(reach_m * options.search_rad / resolution)) + 2;
  const CellBox box{{low.x - margin, low.y - margin}, high.x - low.x + 1 + 2 * margin, high.y - low.y + 1 + 2 * margin};
  std::vector<std::uint8_t> score(static_cast<size_t>(box.width) * box.height, 0);
  const auto at = [&box](int x, int y) { return static_cast<size_t>(y - box.min.y) * box.width + (x - box.min.x); };
  for (int y = box.min.y; y < box.min.y + box.height; ++y) {
    for (int x = box.min.x; x < box.min.x + box.width; ++x) {
      if (map.ClassOf({x, y}) != CellClass::kOccupied) continue;
      score[at(x, y)] = 2;
      for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
        if (!box.Contains(CellIndex{x + dx, y + dy})) continue;
        std::uint8_t& neighbour = score[at(x + dx, y + dy)];
        neighbour = std::max<std::uint8_t>(neighbour, 1);
      }
    }
  }

  // Each rotation once; the translations are whole cells, so a shifted
  // point's score is a lookup.
  const auto inner = [&](const CellIndex& cell) {
    return cell.x >= box.min.x + shift_cells && cell.y >= box.min.y + shift_cells &&
           cell.x < box.min.x + box.width - shift_cells && cell.y < box.min.y + box.height - shift_cells;
  };
  struct Best {
    long score = -1;
    long offset = std::numeric_limits<long>::max();  // Squared distance from the guess, in steps.
    int rotation = 0, shift_x = 0, shift_y = 0;
  } best;
  std::vector<CellIndex> cells(points.size());
  std::vector<long> sums(static_cast<size_t>(2 * shift_cells + 1) * (2 * shift_cells + 1));
  for (int rotation = -rotation_steps; rotation <= rotation_steps; ++rotation) {
    const Pose2 rotated{guess.x, guess.y, NormalizeAngle(guess.theta + rotation * options.step_rad)};
    for (size_t i = 0; i < points.size(); ++i) cells[i] = map.CellOf(rotated * points[i]);
    std::fill(sums.begin(), sums.end(), 0);
    for (const CellIndex& cell : cells) {
      if (!inner(cell)) continue;  // Outside the margin (rounding): scores nothing.
      for (int dy = -shift_cells; dy <= shift_cells; ++dy) {
        const std::uint8_t* row = &score[at(cell.x - shift_cells, cell.y + dy)];
        long* sum = &sums[static_cast<size_t>(dy + shift_cells) * (2 * shift_cells + 1)];
        for (int dx = 0; dx <= 2 * shift_cells; ++dx) sum[dx] += row[dx];
      }
    }
    for (int dy = -shift_cells; dy <= shift_cells; ++dy) {
      for (int dx = -shift_cells; dx <= shift_cells; ++dx) {
        const long sum = sums[static_cast<size_t>(dy + shift_cells) * (2 * shift_cells + 1) + dx + shift_cells];
        const long offset = static_cast<long>(dx) * dx + static_cast<long>(dy) * dy + static_cast<long>(rotation) * rotation;
        if (sum > best.score || (sum == best.score && offset < best.offset)) best = {sum, offset, rotation, dx, dy};
      }
    }
  }

  FrameMatch match;
  const Pose2 best_local{guess.x + best.shift_x * resolution, guess.y + best.shift_y * resolution,
                         NormalizeAngle(guess.theta + best.rotation * options.step_rad)};
  match.transform = best_local * Pose2{-pivot.x(), -pivot.y(), 0.0};
  const auto hit_fraction = [&](const Pose2& transform) {
    int hits = 0;
    for (const Point2& point : points) {
      const CellIndex cell = map.CellOf(transform * point);
      hits += box.Contains(cell) && score[at(cell.x, cell.y)] > 0;
    }
    return static_cast<double>(hits) / points.size();
  };
  match.hit_fraction = hit_fraction(best_local);
  match.guess_hit_fraction = hit_fraction(guess);
  if (match.hit_fraction < options.min_hit_fraction ||
      match.hit_fraction < match.guess_hit_fraction + options.min_gain) {
    return std::nullopt;
  }
  return match;
}

std::vector<Point2> ScanReturns(const LaserScan& scan, int stride) {
  std::vector<Point2> points;
  for (int beam = 0; beam < static_cast<int>(scan.ranges.size()); beam += std::max(1, stride)) {
    if (!scan.IsReturn(beam)) continue;
    const double angle = scan.AngleOf(beam);
    points.emplace_back(scan.ranges[beam] * std::cos(angle), scan.ranges[beam] * std::sin(angle));
  }
  return points;
}

std::vector<Point2> OccupiedCellsNear(const OccupancyMap& map, const Point2& center, double radius_m, int max_points) {
  const CellIndex middle = map.CellOf(center);
  const int reach = static_cast<int>(std::ceil(radius_m / map.resolution()));
  std::vector<Point2> points;
  for (int y = middle.y - reach; y <= middle.y + reach; ++y) {
    for (int x = middle.x - reach; x <= middle.x + reach; ++x) {
      if (map.ClassOf({x, y}) != CellClass::kOccupied) continue;
      const Point2 point = map.CenterOf({x, y});
      if ((point - center).norm() <= radius_m) points.push_back(point);
    }
  }
  if (max_points <= 0 || static_cast<int>(points.size()) <= max_points) return points;
  const size_t stride = (points.size() + max_points - 1) / max_points;
  std::vector<Point2> thinned;
  for (size_t i = 0; i < points.size(); i += stride) thinned.push_back(points[i]);
  return thinned;
}

}  // namespace rendezvous
