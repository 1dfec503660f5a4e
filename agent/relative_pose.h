// Where another robot's map frame lies in this robot's map frame. Each robot
// maps in the frame of its own start pose and no one knows the starts; the
// only link between two frames is a (noisy) measurement of the other robot's
// pose relative to this robot's body, taken when they meet. Map merging uses
// the transform this yields.
#pragma once

#include "common/geometry.h"

namespace rendezvous {

// The pose of robot B's map frame in robot A's map frame:
//   a_map_T_b_map = a_map_T_a_body * a_body_T_b_body * inverse(b_map_T_b_body).
// Errors in the measurement carry over one to one, and a heading error moves
// far parts of B's map the most (lever arm = distance from B's body).
inline Pose2 MapFrameTransform(const Pose2& a_pose_in_a_map, const Pose2& b_relative_to_a_body,
                               const Pose2& b_pose_in_b_map) {
  return a_pose_in_a_map * b_relative_to_a_body * b_pose_in_b_map.inverse();
}

}  // namespace rendezvous
