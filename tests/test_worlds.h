// Small inline worlds for tests, drawn as text: '#' wall, '.' free, ' ' or
// '?' unknown. Each character is a square of `metres_per_char`; the first
// row is the top (highest y), as in a map image.
#pragma once

#include <string>
#include <vector>

#include "simulator/world/ground_truth_map.h"
#include "simulator/experiment/run_config.h"

namespace rendezvous::testing {

inline GroundTruthMap WorldFromText(const std::vector<std::string>& rows, double metres_per_char,
                                    double resolution = 0.05) {
  const int per_char = static_cast<int>(metres_per_char / resolution + 0.5);
  GridLimits limits;
  limits.resolution = resolution;
  limits.width = static_cast<int>(rows.front().size()) * per_char;
  limits.height = static_cast<int>(rows.size()) * per_char;
  GroundTruthMap map{Grid<TerrainCell>(limits, TerrainCell::kUnknown), "inline"};
  for (int row = 0; row < static_cast<int>(rows.size()); ++row) {
    for (int column = 0; column < static_cast<int>(rows[row].size()); ++column) {
      const char symbol = rows[row][column];
      const TerrainCell cell = symbol == '#'   ? TerrainCell::kOccupied
                               : symbol == '.' ? TerrainCell::kFree
                                               : TerrainCell::kUnknown;
      const int y0 = (static_cast<int>(rows.size()) - 1 - row) * per_char;
      for (int y = y0; y < y0 + per_char; ++y) {
        for (int x = column * per_char; x < (column + 1) * per_char; ++x) map.cells.at(x, y) = cell;
      }
    }
  }
  return map;
}

// A closed 5 x 5 m room: free x, y in [0.5, 5.5] inside 0.5 m walls.
inline GroundTruthMap ClosedRoom() {
  return WorldFromText({"############",
                        "#..........#",
                        "#..........#",
                        "#..........#",
                        "#..........#",
                        "#..........#",
                        "#..........#",
                        "#..........#",
                        "#..........#",
                        "#..........#",
                        "#..........#",
                        "############"},
                       0.5);
}

// Two closed 5 x 5 m rooms side by side: A has x in [0.5, 5.5], B x in
// [6.0, 11.0], y in [0.5, 5.5] for both, a solid 0.5 m wall between them
// (cells x 110..119 at 0.05 m).
inline GroundTruthMap TwoClosedRooms() {
  return WorldFromText({"#######################",
                        "#..........#..........#",
                        "#..........#..........#",
                        "#..........#..........#",
                        "#..........#..........#",
                        "#..........#..........#",
                        "#..........#..........#",
                        "#..........#..........#",
                        "#..........#..........#",
                        "#..........#..........#",
                        "#..........#..........#",
                        "#######################"},
                       0.5);
}

// TwoClosedRooms() with a gap of `gap_cells` cells in the wall between
// them (cells x 110..119), centred on y = 3.0 (none when 0).
inline GroundTruthMap TwoRoomsWithGap(int gap_cells) {
  GroundTruthMap map = TwoClosedRooms();
  for (int y = 60 - gap_cells / 2; y < 60 - gap_cells / 2 + gap_cells; ++y) {
    for (int x = 110; x < 120; ++x) map.cells.at(x, y) = TerrainCell::kFree;
  }
  return map;
}

// Four rooms around a corridor, 20 x 16 m (1 m per character), at 0.1 m cells.
inline GroundTruthMap FourRoomBuilding() {
  return WorldFromText({"####################",
                        "#.......#..........#",
                        "#.......#..........#",
                        "#.......#..........#",
                        "#..................#",
                        "#.......#..........#",
                        "#.......#..........#",
                        "####.######.########",
                        "#..................#",
                        "#..................#",
                        "#######.######.#####",
                        "#.......#..........#",
                        "#.......#..........#",
                        "#..................#",
                        "#.......#..........#",
                        "####################"},
                       1.0, 0.1);
}

// A 2 m wide loop corridor around a solid block, 20 x 15 m.
inline GroundTruthMap LoopCorridor() {
  return WorldFromText({
       "########################################",
       "#......................................#",
       "#......................................#",
       "#......................................#",
       "#......................................#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#......................................#",
       "#......................................#",
       "#......................................#",
       "#......................................#",
       "########################################"},
      0.5);
}

// Two 4 x 3 m rooms side by side joined by a 1 m door, and a 2 m wide
// corridor below the left room reached through another door; walls 0.25 m.
inline GroundTruthMap SmallBuilding() {
  return WorldFromText({
                                 "###################################",
                                 "#................#................#",
                                 "#................#................#",
                                 "#................#................#",
                                 "#................#................#",
                                 "#.................................#",
                                 "#.................................#",
                                 "#.................................#",
                                 "#.................................#",
                                 "#................#................#",
                                 "#................#................#",
                                 "#................#................#",
                                 "#................#................#",
                                 "####....###########################",
                                 "#.................................#",
                                 "#.................................#",
                                 "#.................................#",
                                 "#.................................#",
                                 "#.................................#",
                                 "#.................................#",
                                 "#.................................#",
                                 "#.................................#",
                                 "###################################"},
                                0.25);
}

// One robot with the default settings, at most 20 simulated minutes, on
// whatever world the test gives it (no start separation to keep).
inline RunConfig OneRobot(std::uint64_t seed) {
  RunConfig config = ParseRunConfig({{"robots", 1}, {"seed", seed}, {"time_limit_s", 1200}}, "test");
  config.starts.min_separation_m = 0.0;
  return config;
}

}  // namespace rendezvous::testing
