#include "simulator/world/map_description.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace rendezvous {
namespace {

constexpr double kRegionErosionRadiusM = 0.6;
constexpr double kMinRegionAreaM2 = 1.0;

static_assert(sizeof(TerrainCell) == 1, "the grid is wrapped as an 8-bit image");

// 255 where the cell is free, 0 elsewhere; rows are grid rows (y).
cv::Mat FreeMask(const GroundTruthMap& map) {
  // The wrapper is only read, so dropping const is safe.
  const cv::Mat cells(map.cells.height(), map.cells.width(), CV_8UC1,
                      const_cast<TerrainCell*>(map.cells.cells().data()));
  cv::Mat mask;
  cv::compare(cells, static_cast<int>(TerrainCell::kFree), mask, cv::CMP_EQ);
  return mask;
}

}  // namespace

int FreeBorderCells(const GroundTruthMap& map) {
  const GridLimits& limits = map.limits();
  int count = 0;
  for (int x = 0; x < limits.width; ++x) {
    // Every row of the first and last column, the first and last row of the others.
    const int step = (x == 0 || x == limits.width - 1) ? 1 : std::max(1, limits.height - 1);
    for (int y = 0; y < limits.height; y += step) count += map.cells.at(x, y) == TerrainCell::kFree;
  }
  return count;
}

std::string FreeBorderWarning(int free_border_cells) {
  return std::to_string(free_border_cells) +
         " free cells on the image border: if the outside of the building is marked free, robots may start and "
         "explore outside it (mark it unknown or occupied)";
}

MapDescription DescribeMap(const GroundTruthMap& map) {
  const GridLimits& limits = map.limits();
  MapDescription description;
  description.width_cells = limits.width;
  description.height_cells = limits.height;
  description.resolution_m = limits.resolution;
  description.width_m = limits.width * limits.resolution;
  description.height_m = limits.height * limits.resolution;
  const std::vector<TerrainCell>& cells = map.cells.cells();
  const double cell_area = limits.CellArea();
  description.free_area_m2 = cell_area * std::count(cells.begin(), cells.end(), TerrainCell::kFree);
  description.occupied_area_m2 =
      cell_area * std::count(cells.begin(), cells.end(), TerrainCell::kOccupied);
  description.unknown_area_m2 =
      cell_area * std::count(cells.begin(), cells.end(), TerrainCell::kUnknown);
  if (limits.CellCount() == 0) return description;
  description.free_border_cells = FreeBorderCells(map);

  const cv::Mat free_mask = FreeMask(map);
  cv::Mat labels, stats, centroids;
  const int free_labels = cv::connectedComponentsWithStats(free_mask, labels, stats, centroids, 8);
  description.free_components = free_labels - 1;  // Label 0 is the non-free background.
  for (int label = 1; label < free_labels; ++label) {
    description.largest_component_area_m2 = std::max(
        description.largest_component_area_m2, cell_area * stats.at<int>(label, cv::CC_STAT_AREA));
  }

  const int radius = static_cast<int>(std::lround(kRegionErosionRadiusM / limits.resolution));
  const cv::Mat disc =
      cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1));
  cv::Mat eroded;
  // Beyond the grid counts as not free, like unknown cells.
  cv::erode(free_mask, eroded, disc, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  const int eroded_labels = cv::connectedComponentsWithStats(eroded, labels, stats, centroids, 8);
  for (int label = 1; label < eroded_labels; ++label) {
    if (cell_area * stats.at<int>(label, cv::CC_STAT_AREA) >= kMinRegionAreaM2) {
      ++description.regions;
    }
  }
  return description;
}

nlohmann::json ToJson(const MapDescription& description) {
  return {
      {"width_cells", description.width_cells},
      {"height_cells", description.height_cells},
      {"resolution_m", description.resolution_m},
      {"width_m", description.width_m},
      {"height_m", description.height_m},
      {"free_area_m2", description.free_area_m2},
      {"occupied_area_m2", description.occupied_area_m2},
      {"unknown_area_m2", description.unknown_area_m2},
      {"free_components", description.free_components},
      {"largest_component_area_m2", description.largest_component_area_m2},
      {"free_border_cells", description.free_border_cells},
      {"regions", description.regions},
  };
}

std::vector<int> LabelFreeComponents(const GroundTruthMap& map, int* component_count) {
  std::vector<int> labels(map.limits().CellCount(), -1);
  int count = 0;
  if (!labels.empty()) {
    // Wraps `labels` so OpenCV writes straight into it; its label 0 is the
    // background, shifted to -1 below.
    cv::Mat label_image(map.cells.height(), map.cells.width(), CV_32SC1, labels.data());
    count = cv::connectedComponents(FreeMask(map), label_image, 8, CV_32S) - 1;
    for (int& label : labels) --label;
  }
  if (component_count != nullptr) *component_count = count;
  return labels;
}

}  // namespace rendezvous
