#include "simulator/world/building_generator.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "common/input_error.h"

namespace rendezvous {
namespace {

constexpr double kMarginM = 1.0;
constexpr double kMinResolutionM = 0.01;
constexpr double kMaxResolutionM = 0.25;
constexpr double kMinDoorM = 0.9;
// Strictly below 1.2 m so that a door never exceeds 24 cells at 0.05 m and an
// erosion by 0.6 m always closes it.
constexpr double kMaxDoorM = 1.19;
// Keeps door jambs this far off the free-space corners of rooms and corridors.
constexpr double kDoorClearanceM = 0.25;
constexpr int kInternalDoorOneIn = 6;

// Axis-aligned rectangle in metres; for rooms and corridors the edges are the
// centrelines of the surrounding walls, so neighbours share an edge.
struct Rect {
  double x0, y0, x1, y1;
};

enum class Axis { kX, kY };

// Builds a rectangle from extents along a row's axis and across it.
Rect Oriented(Axis axis, double along0, double across0, double along1, double across1) {
  if (axis == Axis::kX) return {along0, across0, along1, across1};
  return {across0, along0, across1, along1};
}

// Rooms standing side by side on one side of a corridor, each with a door
// onto it.
struct RoomRow {
  Axis axis;          // The direction the row runs in.
  double wall_line;   // Centreline of the wall the rooms share with the corridor.
  double depth;       // Signed: rooms span wall_line .. wall_line + depth.
  double start, end;  // Extent of the row along `axis`.
  int count;
  // Where the corridor runs along `axis`; doors must open into it.
  double open_start, open_end;
};

class LayoutBuilder {
 public:
  explicit LayoutBuilder(const BuildingOptions& options)
      : rng_(options.seed), resolution_(options.resolution_m) {
    // Two cells at least: a lidar ray stepping diagonally cannot cross that.
    wall_cells_ = std::max(2, static_cast<int>(std::lround(Uniform(0.15, 0.2) / resolution_)));
  }

  // Hand-rolled instead of std::uniform_real_distribution, whose output
  // differs between standard libraries.
  double Uniform(double low, double high) {
    return low + (high - low) * static_cast<double>(rng_() >> 11) * 0x1.0p-53;
  }
  double wall() const { return wall_cells_ * resolution_; }
  // Centreline width of a corridor with 2-3 m of free width.
  double CorridorWidth() { return Uniform(2.0, 3.0) + wall(); }

  void AddCorridor(const Rect& corridor) { corridors_.push_back(corridor); }
  // Building mass without rooms, e.g. the core of a block.
  void AddSolid(const Rect& solid) { solids_.push_back(solid); }
  void AddRoomRow(const RoomRow& row);

  GeneratedBuilding Rasterise(const std::string& name) const;

 private:
  std::mt19937_64 rng_;
  double resolution_;
  int wall_cells_;
  std::vector<Rect> rooms_;
  std::vector<Rect> corridors_;
  std::vector<Rect> solids_;
  std::vector<Rect> doors_;
};

void LayoutBuilder::AddRoomRow(const RoomRow& row) {
  std::vector<double> weights(row.count);
  for (double& weight : weights) weight = Uniform(0.85, 1.15);
  const double scale = (row.end - row.start) / std::accumulate(weights.begin(), weights.end(), 0.0);
  const double across_low = std::min(row.wall_line, row.wall_line + row.depth);
  const double across_high = std::max(row.wall_line, row.wall_line + row.depth);
  // Free space ends half a wall off each wall line.
  const double clearance = 0.5 * wall() + kDoorClearanceM;
  double room_start = row.start;
  for (int i = 0; i < row.count; ++i) {
    const double room_end = i + 1 == row.count ? row.end : room_start + weights[i] * scale;
    rooms_.push_back(Oriented(row.axis, room_start, across_low, room_end, across_high));

    const double width = Uniform(kMinDoorM, kMaxDoorM);
    const double low = std::max(room_start, row.open_start) + clearance;
    const double high = std::min(room_end, row.open_end) - clearance - width;
    if (high < low) throw std::logic_error("building layout leaves no space for a door");
    const double door = Uniform(low, high);
    // Twice the wall thickness across, so the door surely cuts the whole wall.
    doors_.push_back(
        Oriented(row.axis, door, row.wall_line - wall(), door + width, row.wall_line + wall()));

    if (i + 1 < row.count && rng_() % kInternalDoorOneIn == 0) {
      const double internal_width = Uniform(kMinDoorM, kMaxDoorM);
      const double internal =
          Uniform(across_low + clearance, across_high - clearance - internal_width);
      doors_.push_back(Oriented(row.axis, room_end - wall(), internal, room_end + wall(),
                                internal + internal_width));
    }
    room_start = room_end;
  }
}

GeneratedBuilding LayoutBuilder::Rasterise(const std::string& name) const {
  double width_m = 0.0, height_m = 0.0;
  for (const auto* rects : {&rooms_, &corridors_, &solids_}) {
    for (const Rect& rect : *rects) {
      width_m = std::max(width_m, rect.x1);
      height_m = std::max(height_m, rect.y1);
    }
  }
  const int margin = static_cast<int>(std::lround(kMarginM / resolution_));
  GridLimits limits;
  limits.resolution = resolution_;
  limits.width = static_cast<int>(std::lround(width_m / resolution_)) + 2 * margin;
  limits.height = static_cast<int>(std::lround(height_m / resolution_)) + 2 * margin;
  GeneratedBuilding building;
  building.map.name = name;
  building.map.cells = Grid<TerrainCell>(limits, TerrainCell::kUnknown);
  building.room_count = static_cast<int>(rooms_.size());

  // Every coordinate goes through the same rounding, so rectangles sharing an
  // edge in metres share it in cells too.
  auto cell = [&](double metres) {
    return static_cast<int>(std::lround(metres / resolution_)) + margin;
  };
  auto fill = [&](const Rect& rect, int grow_low, int grow_high, TerrainCell value) {
    const int x0 = cell(rect.x0) - grow_low, x1 = cell(rect.x1) + grow_high;
    const int y0 = cell(rect.y0) - grow_low, y1 = cell(rect.y1) + grow_high;
    std::vector<TerrainCell>& cells = building.map.cells.cells();
    for (int y = y0; y < y1; ++y) {
      std::fill(cells.begin() + limits.Flat({x0, y}), cells.begin() + limits.Flat({x1, y}), value);
    }
  };
  // A wall's cells straddle its centreline, `wall_below` of them on the low
  // side and `wall_above` on the high side. The footprint of a rectangle adds
  // the outer part of its walls, its free space leaves out the inner part.
  const int wall_above = wall_cells_ / 2;
  const int wall_below = wall_cells_ - wall_above;
  for (const auto* rects : {&rooms_, &corridors_, &solids_}) {
    for (const Rect& rect : *rects) fill(rect, wall_below, wall_above, TerrainCell::kOccupied);
  }
  for (const auto* rects : {&rooms_, &corridors_}) {
    for (const Rect& rect : *rects) fill(rect, -wall_above, -wall_below, TerrainCell::kFree);
  }
  for (const Rect& door : doors_) fill(door, 0, 0, TerrainCell::kFree);
  return building;
}

// Corridors along the lines of a grid, each of its own width, that enclose
// blocks of the given sizes and leave `facade` metres of rooms outside them.
struct CorridorGrid {
  double width = 0.0, height = 0.0;
  std::vector<Rect> blocks;  // Row by row, from the bottom left.
};

CorridorGrid AddCorridorGrid(LayoutBuilder& builder, double facade,
                             const std::vector<double>& block_widths,
                             const std::vector<double>& block_heights) {
  // Low and high wall lines of each corridor across its running direction.
  auto corridor_lines = [&](const std::vector<double>& block_sizes) {
    std::vector<std::pair<double, double>> lines;
    double position = facade;
    for (std::size_t i = 0; i <= block_sizes.size(); ++i) {
      const double width = builder.CorridorWidth();
      lines.emplace_back(position, position + width);
      position += width + (i < block_sizes.size() ? block_sizes[i] : 0.0);
    }
    return lines;
  };
  const auto columns = corridor_lines(block_widths);
  const auto rows = corridor_lines(block_heights);
  CorridorGrid grid;
  grid.width = columns.back().second + facade;
  grid.height = rows.back().second + facade;
  // Corridors overlap at crossings, so their free space joins there.
  for (const auto& [x0, x1] : columns) builder.AddCorridor({x0, facade, x1, grid.height - facade});
  for (const auto& [y0, y1] : rows) builder.AddCorridor({facade, y0, grid.width - facade, y1});
  for (std::size_t j = 0; j + 1 < rows.size(); ++j) {
    for (std::size_t i = 0; i + 1 < columns.size(); ++i) {
      grid.blocks.push_back(
          {columns[i].second, rows[j].second, columns[i + 1].first, rows[j + 1].first});
    }
  }
  return grid;
}

// Rooms along the facade, outside the grid's outermost corridors. The four
// corner rooms belong to the bottom and top rows and reach past the corner of
// the corridor loop so that they can have a door onto it.
void AddFacadeRooms(LayoutBuilder& builder, const CorridorGrid& grid, double facade,
                    int rooms_along_x, int rooms_along_y) {
  const double corner = facade + builder.Uniform(2.5, 3.5);
  const double width = grid.width, height = grid.height;
  for (const auto& [line, depth] : {std::pair{facade, -facade}, {height - facade, facade}}) {
    builder.AddRoomRow({Axis::kX, line, depth, 0.0, corner, 1, facade, width - facade});
    builder.AddRoomRow(
        {Axis::kX, line, depth, corner, width - corner, rooms_along_x, facade, width - facade});
    builder.AddRoomRow({Axis::kX, line, depth, width - corner, width, 1, facade, width - facade});
  }
  for (const auto& [line, depth] : {std::pair{facade, -facade}, {width - facade, facade}}) {
    builder.AddRoomRow(
        {Axis::kY, line, depth, facade, height - facade, rooms_along_y, facade, height - facade});
  }
}

// Rooms around a block that corridors enclose on all sides: rows along its
// bottom and top and, if rooms_along_y > 0, columns along its left and right
// sides; whatever the rooms leave in the middle is solid.
void AddBlockRooms(LayoutBuilder& builder, const Rect& block, double depth, int rooms_along_x,
                   int rooms_along_y) {
  builder.AddRoomRow(
      {Axis::kX, block.y0, depth, block.x0, block.x1, rooms_along_x, block.x0, block.x1});
  builder.AddRoomRow(
      {Axis::kX, block.y1, -depth, block.x0, block.x1, rooms_along_x, block.x0, block.x1});
  if (rooms_along_y == 0) return;
  for (const auto& [line, signed_depth] : {std::pair{block.x0, depth}, {block.x1, -depth}}) {
    builder.AddRoomRow({Axis::kY, line, signed_depth, block.y0 + depth, block.y1 - depth,
                        rooms_along_y, block.y0, block.y1});
  }
  builder.AddSolid({block.x0 + depth, block.y0 + depth, block.x1 - depth, block.y1 - depth});
}

// One rectangular loop corridor with 26 rooms on the facade outside it and 16
// around a solid core inside it: two robots can circle it without meeting.
void LayOutRing(LayoutBuilder& builder) {
  const double facade = builder.Uniform(7.0, 8.0);
  const double block_width = builder.Uniform(49.0, 51.0);
  const double block_height = builder.Uniform(27.0, 29.0);
  const double inner_depth = builder.Uniform(6.5, 7.5);
  const CorridorGrid grid = AddCorridorGrid(builder, facade, {block_width}, {block_height});
  AddFacadeRooms(builder, grid, facade, 7, 4);
  AddBlockRooms(builder, grid.blocks.front(), inner_depth, 6, 2);
}

// A main corridor with a row of 8 rooms on one side and four dead-end side
// corridors off the other, each with 4 rooms on both sides: a tree, no loop.
void LayOutOffice(LayoutBuilder& builder) {
  constexpr int kSideCorridors = 4;
  constexpr int kRoomsAlongMain = 8;
  constexpr int kRoomsPerSide = 4;
  const double front = builder.Uniform(5.5, 6.5);
  const double main_far = front + builder.CorridorWidth();
  const double top = main_far + builder.Uniform(22.0, 26.0);
  double x = 0.0;
  for (int i = 0; i < kSideCorridors; ++i) {
    const double depth = builder.Uniform(5.0, 6.0);
    const double left = x + depth;
    const double right = left + builder.CorridorWidth();
    // Reaches into the main corridor so that their free space joins.
    builder.AddCorridor({left, front, right, top});
    builder.AddRoomRow({Axis::kY, left, -depth, main_far, top, kRoomsPerSide, main_far, top});
    builder.AddRoomRow({Axis::kY, right, depth, main_far, top, kRoomsPerSide, main_far, top});
    x = right + depth;
  }
  builder.AddCorridor({0.0, front, x, main_far});
  builder.AddRoomRow({Axis::kX, front, -front, 0.0, x, kRoomsAlongMain, 0.0, x});
}

// A 4 x 3 grid of corridors (six loops) around 3 x 2 blocks of 10 rooms each,
// with 44 more rooms on the facade.
void LayOutCampus1(LayoutBuilder& builder) {
  constexpr int kBlockColumns = 3;
  constexpr int kBlockRows = 2;
  const double facade = builder.Uniform(7.0, 8.0);
  std::vector<double> block_widths, room_depths;
  for (int i = 0; i < kBlockColumns; ++i) block_widths.push_back(builder.Uniform(38.0, 42.0));
  for (int j = 0; j < kBlockRows; ++j) room_depths.push_back(builder.Uniform(8.0, 9.0));
  std::vector<double> block_heights;
  for (double depth : room_depths) block_heights.push_back(2.0 * depth);
  const CorridorGrid grid = AddCorridorGrid(builder, facade, block_widths, block_heights);
  AddFacadeRooms(builder, grid, facade, 15, 5);
  for (std::size_t i = 0; i < grid.blocks.size(); ++i) {
    // Two rows back to back, one facing the corridor below, one above.
    AddBlockRooms(builder, grid.blocks[i], room_depths[i / kBlockColumns], 5, 0);
  }
}

// A long hall with five wings off each side, each wing a dead-end corridor
// with 5 rooms on both sides; open courtyards lie between the wings.
void LayOutCampus2(LayoutBuilder& builder) {
  constexpr int kWingsPerSide = 5;
  constexpr int kRoomsPerWingSide = 5;
  const double wing_length = builder.Uniform(39.0, 42.0);
  const double hall_low = wing_length;
  const double hall_high = hall_low + builder.CorridorWidth();
  double hall_end = 0.0;
  for (const auto& [room_start, room_end] :
       {std::pair{0.0, hall_low}, {hall_high, hall_high + wing_length}}) {
    double x = 0.0;
    for (int i = 0; i < kWingsPerSide; ++i) {
      if (i > 0) x += builder.Uniform(10.0, 12.0);  // Courtyard.
      const double depth = builder.Uniform(7.5, 8.5);
      const double left = x + depth;
      const double right = left + builder.CorridorWidth();
      // Reaches across the hall so that their free space joins.
      builder.AddCorridor(
          {left, std::min(room_start, hall_low), right, std::max(room_end, hall_high)});
      for (const auto& [line, signed_depth] : {std::pair{left, -depth}, {right, depth}}) {
        builder.AddRoomRow({Axis::kY, line, signed_depth, room_start, room_end, kRoomsPerWingSide,
                            room_start, room_end});
      }
      x = right + depth;
    }
    hall_end = std::max(hall_end, x);
  }
  builder.AddCorridor({0.0, hall_low, hall_end, hall_high});
}

}  // namespace

GeneratedBuilding GenerateBuilding(BuildingKind kind, const BuildingOptions& options) {
  if (!(options.resolution_m >= kMinResolutionM && options.resolution_m <= kMaxResolutionM)) {
    std::ostringstream message;
    message << "building resolution_m must lie in [" << kMinResolutionM << ", " << kMaxResolutionM
            << "] m, got " << options.resolution_m;
    throw InputError(message.str());
  }
  LayoutBuilder builder(options);
  switch (kind) {
    case BuildingKind::kRing:
      LayOutRing(builder);
      break;
    case BuildingKind::kOffice:
      LayOutOffice(builder);
      break;
    case BuildingKind::kCampus1:
      LayOutCampus1(builder);
      break;
    case BuildingKind::kCampus2:
      LayOutCampus2(builder);
      break;
  }
  return builder.Rasterise(BuildingKindName(kind));
}

std::optional<BuildingKind> BuildingKindFromName(const std::string& name) {
  for (BuildingKind kind : {BuildingKind::kRing, BuildingKind::kOffice, BuildingKind::kCampus1,
                            BuildingKind::kCampus2}) {
    if (BuildingKindName(kind) == name) return kind;
  }
  return std::nullopt;
}

std::string BuildingKindName(BuildingKind kind) {
  switch (kind) {
    case BuildingKind::kRing:
      return "ring";
    case BuildingKind::kOffice:
      return "office";
    case BuildingKind::kCampus1:
      return "campus-1";
    case BuildingKind::kCampus2:
      return "campus-2";
  }
  throw std::logic_error("unknown BuildingKind");
}

}  // namespace rendezvous
