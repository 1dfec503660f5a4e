// `rendezvous map generate` and `map describe` (`map trace`: trace_map_command.cpp).
#include <cstdio>
#include <iostream>

#include "apps/commands.h"
#include "common/input_error.h"
#include "simulator/world/building_generator.h"
#include "simulator/world/map_description.h"
#include "simulator/world/map_io.h"
#include "simulator/experiment/run_config.h"

namespace rendezvous {
namespace {

std::string MapPathFor(const std::string& map) {
  RunConfig config;
  config.map = map;
  config.source = "map describe";
  return ResolveMapPath(config);
}

}  // namespace


int GenerateMapCommand(const GenerateMapOptions& options) {
  const std::optional<BuildingKind> kind = BuildingKindFromName(options.kind);
  if (!kind) {
    throw InputError("--kind: value '" + options.kind + "' must be one of: ring, office, campus-1, campus-2");
  }
  BuildingOptions building_options;
  building_options.seed = options.seed;
  building_options.resolution_m = options.resolution_m;
  GeneratedBuilding building;
  try {
    building = GenerateBuilding(*kind, building_options);
  } catch (const InputError& error) {
    throw InputError(std::string("--resolution: ") + error.what());
  }
  SaveRosMap(building.map, options.output_yaml);
  const MapDescription description = DescribeMap(building.map);
  std::printf("%s (seed %llu): %.1f x %.1f m, free %.0f m^2, %d rooms -> %s\n", options.kind.c_str(),
              options.seed, description.width_m, description.height_m, description.free_area_m2,
              building.room_count, options.output_yaml.c_str());
  return 0;
}

int DescribeMapCommand(const std::string& map, bool as_json) {
  const std::string path = MapPathFor(map);
  const MapDescription description = DescribeMap(LoadRosMap(path));
  if (as_json) {
    nlohmann::json json = ToJson(description);
    json["map_path"] = path;
    std::cout << json.dump(1) << "\n";
    return 0;
  }
  std::printf("%s\n  size        %d x %d cells at %.3f m = %.1f x %.1f m\n"
              "  free        %.1f m^2\n  occupied    %.1f m^2\n  unknown     %.1f m^2\n"
              "  free components %d (largest %.1f m^2)\n  regions (rooms and corridor pieces) %d\n",
              path.c_str(), description.width_cells, description.height_cells, description.resolution_m,
              description.width_m, description.height_m, description.free_area_m2, description.occupied_area_m2,
              description.unknown_area_m2, description.free_components, description.largest_component_area_m2,
              description.regions);
  if (description.free_border_cells > 0) {
    std::printf("  warning: %s\n", FreeBorderWarning(description.free_border_cells).c_str());
  }
  return 0;
}

}  // namespace rendezvous
