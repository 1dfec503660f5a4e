// The figure of a run, like Fig. 1 of the paper: the ground-truth map (free
// white, walls dark, unknown grey), each robot's path in its own colour, a
// circle at each start and a cross where a robot joins a cluster; from then
// on only the cluster's leader moves on its own, so the follower's path stops
// at its cross (and resumes if it splits off as a leader again). A title,
// a legend and a scale bar in metres go around it. Rendered with OpenGL.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "simulator/experiment/run_result.h"
#include "simulator/world/ground_truth_map.h"
#include "visualizer/canvas.h"
#include "visualizer/gl_context.h"

namespace rendezvous {

struct TrajectoryReportOptions {
  RenderBackend backend = RenderBackend::kAuto;
  int width_px = 1600;  // 320-4096; the height follows the map's aspect.
  std::string title;    // Replaces the generated title (map, robots, seed) when not empty.
  std::string method;   // The single-run report's caption, e.g. "FBR" (the comparison
                        // takes one label per run).
  std::optional<std::uint64_t> seed;  // Named in the generated title.
};

// What a report draws of one robot's path (world frame): the pieces while it
// was the lowest id of its cluster, hence its leader (the election elects the
// lowest id), and the points where it joined a lower id's cluster.
struct ReportedPath {
  std::vector<std::vector<Point2>> pieces;
  std::vector<Point2> joins;
};

// One per robot of `outcome`, from its trajectory and cluster events.
std::vector<ReportedPath> ReportedPaths(const RunOutcome& outcome);

// A rendered report and where each run's map lies in it.
struct ReportImage {
  cv::Mat image;             // 8-bit BGR.
  std::vector<View> panels;  // World frame to image pixels, one per run.
};

// Runs side by side on the same map, each captioned with its label and
// outcome ("FBR: rendezvous at 812 s"). Throws InputError for a bad width,
// a label count unlike the run count, or an unavailable backend.
ReportImage RenderReport(const GroundTruthMap& map, const std::vector<RunOutcome>& outcomes,
                         const std::vector<std::string>& labels,
                         const TrajectoryReportOptions& options);

// The PNG of one run, captioned with `options.method`; written atomically,
// throws InputError when it cannot be.
void WriteTrajectoryReport(const GroundTruthMap& map, const RunOutcome& outcome,
                           const TrajectoryReportOptions& options, const std::string& png_path);

// The PNG of runs side by side, e.g. {fbr, fbe} labelled {"FBR", "FBE"}.
void WriteComparisonReport(const GroundTruthMap& map, const std::vector<RunOutcome>& outcomes,
                           const std::vector<std::string>& labels,
                           const TrajectoryReportOptions& options, const std::string& png_path);

// The run as it stood at `time_s`: trajectories and cluster events up to
// then, captioned "at 120 s". The outcome itself at or after its end.
RunOutcome OutcomeAt(const RunOutcome& outcome, double time_s);

// An animation as a PNG sequence in `directory` (which must exist):
// frame_0001.png, ... one every `period_s` simulated seconds and the last at
// the end (`ffmpeg -framerate 10 -i frame_%04d.png run.mp4` makes a video).
// Returns the number of frames; throws InputError for a period that is not
// positive or gives over 10000 frames, or an unwritable directory.
int WriteTrajectoryFrames(const GroundTruthMap& map, const RunOutcome& outcome, const TrajectoryReportOptions& options,
                          double period_s, const std::string& directory);

}  // namespace rendezvous
