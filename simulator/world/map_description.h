// Summary figures of a ground-truth map, for reports and for checking that a
// map is usable: areas by cell kind, connectivity of the free space and a
// room-count estimate that works on any map, generated or loaded.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "simulator/world/ground_truth_map.h"

namespace rendezvous {

struct MapDescription {
  int width_cells = 0;
  int height_cells = 0;
  double resolution_m = 0.0;
  double width_m = 0.0;
  double height_m = 0.0;
  double free_area_m2 = 0.0;
  double occupied_area_m2 = 0.0;
  double unknown_area_m2 = 0.0;
  // 8-connected components of free cells, however small.
  int free_components = 0;
  double largest_component_area_m2 = 0.0;
  // Estimated rooms plus corridor systems: components of at least 1 m^2 left
  // after eroding the free space by a 0.6 m disc, which closes doors up to
  // 1.2 m wide while 2-3 m corridors survive.
  int regions = 0;
  // Free cells on the image's outermost rows and columns. A building drawn
  // with its outside marked free has many: robots may then start, and
  // frontiers lead, outside the building.
  int free_border_cells = 0;
};

MapDescription DescribeMap(const GroundTruthMap& map);

// Free cells on the map's outermost rows and columns (MapDescription::free_border_cells).
int FreeBorderCells(const GroundTruthMap& map);
// What `free_border_cells` (> 0) means for a user, one line without "warning: ".
std::string FreeBorderWarning(int free_border_cells);

// Keys are the field names.
nlohmann::json ToJson(const MapDescription& description);

// The 8-connected component of free space each cell belongs to, in the grid's
// flat cell order: labels 0 .. count - 1, and -1 for cells that are not free.
// Stores the count in *component_count unless that is null.
std::vector<int> LabelFreeComponents(const GroundTruthMap& map, int* component_count);

}  // namespace rendezvous
