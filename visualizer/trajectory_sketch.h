// A quick raster picture of a run: the ground-truth map with each robot's
// path in its own colour and a circle at each start (OpenCV). The OpenGL
// report renderer supersedes it for publication figures.
#pragma once

#include <string>
#include <vector>

#include "simulator/batch_run.h"
#include "simulator/ground_truth_map.h"

namespace rendezvous {

// Writes the PNG atomically; throws InputError when it cannot.
void WriteTrajectorySketch(const GroundTruthMap& map, const RunOutcome& outcome,
                           const std::string& png_path);

}  // namespace rendezvous
