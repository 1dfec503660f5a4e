// One planar lidar sweep in the sensor's own frame (ROS sensor_msgs/LaserScan
// without the timing fields).
#pragma once

#include <vector>

namespace rendezvous {

struct LaserScan {
  double angle_min = 0.0;        // Angle of the first beam, radians, in the robot frame.
  double angle_increment = 0.0;  // Radians between beams.
  double range_max = 10.0;       // Beams that saw nothing report exactly range_max.
  std::vector<float> ranges;

  double AngleOf(int beam) const { return angle_min + beam * angle_increment; }
  bool IsReturn(int beam) const { return ranges[beam] < range_max; }
};

}  // namespace rendezvous
