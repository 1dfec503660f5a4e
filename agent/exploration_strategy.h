// How a robot chooses among candidate goals. A strategy scores candidates;
// the explorer drives to the best-scoring reachable one. Add a strategy by
// implementing this interface and registering it in MakeExplorationStrategy.
#pragma once

#include <memory>
#include <string>

#include "common/geometry.h"

namespace rendezvous {

// A frontier as the strategy sees it.
struct FrontierCandidate {
  Point2 goal = Point2::Zero();      // Where the robot would drive: a traversable cell.
  Point2 centroid = Point2::Zero();  // Mean of the frontier's cells.
  double length_m = 0.0;
  double distance_m = 0.0;  // From the robot, by the explorer's distance metric.
  bool is_virtual = false;  // A virtual frontier of the exploration trace (FBR).
};

class ExplorationStrategy {
 public:
  virtual ~ExplorationStrategy() = default;
  virtual std::string name() const = 0;
  // Whether the explorer keeps an exploration trace and offers its virtual
  // frontiers as candidates too.
  virtual bool uses_virtual_frontiers() const = 0;
  // Higher is better.
  virtual double Utility(const FrontierCandidate& candidate) const = 0;
};

// The paper's utility theta = alpha * length - (1 - alpha) * distance, over
// the real frontiers only (FBE: frontier-based exploration, Yamauchi 1998) or
// over real and virtual frontiers (FBR: frontier-based rendezvous).
// `virtual_extra_distance_m` (not in the paper; 0 is the paper's FBR) ranks a
// virtual frontier as if it were that much farther away: a real frontier then
// wins unless it is more than that much farther than the virtual one, and a
// very large value explores first and patrols only once no real frontier is
// left.
class FrontierUtilityStrategy : public ExplorationStrategy {
 public:
  FrontierUtilityStrategy(double alpha, bool virtual_frontiers, double virtual_extra_distance_m = 0.0)
      : alpha_(alpha), virtual_frontiers_(virtual_frontiers), virtual_extra_distance_m_(virtual_extra_distance_m) {}
  std::string name() const override { return virtual_frontiers_ ? "fbr" : "fbe"; }
  bool uses_virtual_frontiers() const override { return virtual_frontiers_; }
  double Utility(const FrontierCandidate& candidate) const override {
    const double distance = candidate.distance_m + (candidate.is_virtual ? virtual_extra_distance_m_ : 0.0);
    return alpha_ * candidate.length_m - (1.0 - alpha_) * distance;
  }

 private:
  const double alpha_;
  const bool virtual_frontiers_;
  const double virtual_extra_distance_m_;
};

}  // namespace rendezvous

namespace rendezvous {

// The strategy for a config's `method` name; nullptr for an unknown name.
inline std::unique_ptr<ExplorationStrategy> MakeExplorationStrategy(const std::string& method, double alpha,
                                                                    double virtual_extra_distance_m = 0.0) {
  if (method == "fbe") return std::make_unique<FrontierUtilityStrategy>(alpha, false);
  if (method == "fbr") return std::make_unique<FrontierUtilityStrategy>(alpha, true, virtual_extra_distance_m);
  return nullptr;
}

}  // namespace rendezvous
