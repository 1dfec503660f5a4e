// Loading and saving building maps in the ROS map_server format: a YAML file
// with the metric placement and thresholds, next to an image of the cells.
//
// Loading classifies pixels the way map_server does:
//   * shade v is the pixel's mean over its colour channels (alpha excluded),
//     0..255; 16-bit images are scaled to 8 bits first;
//   * trinary and scale modes: occupancy p = negate ? v / 255 : (255 - v) / 255;
//     p > occupied_thresh is occupied, p < free_thresh is free, the rest is
//     unknown, and so is every pixel whose alpha is 0. Scale mode's
//     intermediate probabilities have no place in a free/occupied/unknown
//     map, so scale classifies exactly like trinary;
//   * raw mode: v is the occupancy in percent (negate is ignored, as in ROS);
//     v > 100 (e.g. 255) is unknown, otherwise v / 100 is compared with the
//     thresholds as above.
// Image row 0 is the top of the map, and `origin` is the lower-left corner of
// cell (0, 0). Rotated origins (yaw != 0) are rejected rather than ignored.
// PNM images (P1-P6) are parsed here, by magic number rather than extension;
// anything else (PNG, ...) is decoded by OpenCV.
#pragma once

#include <string>

#include "simulator/world/ground_truth_map.h"

namespace rendezvous {

// Reads the map described by the YAML file at `yaml_path`; the map is named
// after the file's stem. Throws InputError, with a one-line message naming
// the file, key and value, on any unreadable or invalid input, including a
// map without a single free cell.
GroundTruthMap LoadRosMap(const std::string& yaml_path);

// Writes `map` as `yaml_path` plus `<stem>.pgm` beside it (P5; free 254,
// occupied 0, unknown 205, as map_saver does), such that LoadRosMap gives the
// same map back. Each file is written under a temporary name in the target
// directory and renamed into place, image first, so a reader never sees a
// half-written file. Throws InputError if the map cannot be saved or loaded
// back, or on any I/O failure; temporary files are removed then.
void SaveRosMap(const GroundTruthMap& map, const std::string& yaml_path);

}  // namespace rendezvous
