#pragma once
// Writes one elementary step into the topological map (paper §3.3 and §3.6): the estimated pose
// becomes a backbone node (always: the agent did stand there, and the controller needs the
// route), and every perceived object is written — its position only while the map-write gate is
// open. An unknown object seen while the gate is closed waits in a bounded queue together with
// its camera pose relative to the agent, carried along by the commanded motion; when the gate
// opens it is written at the trusted estimate composed with that short relative motion, rather
// than at the untrusted estimate of the moment it was seen ("rather late than wrong").

#include <cstdint>
#include <vector>

#include "core/common/action.h"
#include "core/common/action_space.h"
#include "core/common/json_util.h"
#include "core/common/observation.h"
#include "core/common/pose2.h"
#include "core/map/depth_free_space.h"
#include "core/map/explored_grid.h"
#include "core/map/topological_map.h"
#include "core/perception/perception.h"

namespace toponav::map {

/// The map builder's own parameters; the camera height and the commanded steps (which carry
/// pending sightings) come from the action space.
struct MapBuilderConfig {
  MapConfig map;
  DepthFreeSpaceConfig freeSpace;
  double maxObjectDepth = 5.0;  ///< metres; farther sightings give no position (too coarse)
  int pendingCapacity = 256;    ///< queued sightings while the gate is closed
  bool seenEdges = true;        ///< link nearby nodes the depth image shows free
  ExploredGridConfig explored;  ///< the floor seen so far, for frontier walks
};
template <class V>
void describe(V& v, MapBuilderConfig& c) {
  v("map", c.map);
  v("freeSpace", c.freeSpace);
  v("maxObjectDepth", c.maxObjectDepth, Range::within(0, 100));
  v("pendingCapacity", c.pendingCapacity, Range::within(0, 100000));
  v("seenEdges", c.seenEdges);
  v("explored", c.explored);
}

/// What one update did, for recordings and the workbench.
struct MapUpdate {
  int node = -1;            ///< current backbone node
  bool newNode = false;     ///< the pose was not merged
  int objectsWritten = 0;   ///< new object nodes this step (incl. released pending ones)
  int objectsDeferred = 0;  ///< sightings queued this step (gate closed)
  int pending = 0;          ///< queue length after the step
};

/// The estimate's 1σ spread, for what the explored floor may draw (ExploredGridConfig::maxDrift).
struct PoseSpread {
  double positionSd = 0;  ///< metres, √(σx² + σz²)
  double yawSd = 0;       ///< radians
};

class MapBuilder {
 public:
  explicit MapBuilder(const MapBuilderConfig& config = {}, const ActionSpace& actions = {});
  const MapBuilderConfig& config() const { return config_; }
  const ActionSpace& actions() const { return actions_; }
  void setConfig(const MapBuilderConfig& c);

  void reset();  ///< empty map, queue and explored grid
  /// One step: `commanded` is the action just executed (MoveForward, TurnLeft, TurnRight; Found
  /// and the first call of an episode move nothing), `estimate` the localizer's pose after it,
  /// `trustworthy` the map-write gate's verdict, `obs` the new observation (depth for seen
  /// edges) and `objects` its perceived objects; `spread` the estimate's (zero: exact).
  MapUpdate update(int step, Action commanded, const Pose2& estimate, bool trustworthy,
                   const Observation& obs,
                   const std::vector<perception::ObjectObservation>& objects,
                   const PoseSpread& spread = {});

  const TopologicalMap& map() const { return map_; }
  /// The floor seen from trusted poses (written while the map-write gate is open, and with
  /// explored.closedGateSd while it is closed and the position σ is small enough).
  const ExploredGrid& explored() const { return explored_; }
  int pending() const { return static_cast<int>(pending_.size()); }

  /// The map-frame position of a camera-frame point (x right, y down, z forward) seen from a
  /// camera at `pose` and `cameraHeight` above the floor.
  static Vec3 toMapFrame(const Pose2& pose, double cameraHeight, const double camPoint[3]);

 private:
  struct Pending {
    std::uint32_t id = 0;
    double camPoint[3] = {0, 0, 0};
    Pose2 cameraInAgent;  ///< where the camera was, in the agent's current (commanded) frame
    int node = -1;
    Patch patch;
    int step = 0;
  };
  void carryPending(Action commanded);
  int releasePending(const Pose2& estimate);

  MapBuilderConfig config_;
  ActionSpace actions_;
  TopologicalMap map_;
  ExploredGrid explored_;
  std::vector<Pending> pending_;
};

/// The patch of an object observation as the map stores it.
Patch patchOf(const perception::ObjectObservation& o, int step);

}  // namespace toponav::map
