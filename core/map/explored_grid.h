#pragma once
// What the agent has seen of the floor, in the map frame, for exploration (issue 22): a coarse
// grid whose cells are free where a depth ray crossed them at body height and occupied where
// one ended on an obstacle. A frontier is a free cell next to one never seen; walking there
// and looking round shows what lies beyond. It is drawn at the estimated pose, so it drifts
// with it; the map builder writes it only while the map-write gate is open.

#include <cstdint>
#include <limits>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "core/common/json_util.h"
#include "core/common/observation.h"
#include "core/common/pose2.h"

namespace toponav::map {

struct ExploredGridConfig {
  double cellSize = 0.25;            ///< metres
  double maxRange = 4.0;             ///< metres; rays are cut here (farther depth is coarse)
  int columnStride = 2;              ///< image columns per ray
  double obstacleMin = 0.1;          ///< metres above the floor; lower returns are floor
  double obstacleMax = 1.5;          ///< metres; higher returns do not block the body
  double minFrontierDistance = 1.0;  ///< metres from the agent; nearer frontiers are no goal
  int minFrontierSize = 3;           ///< frontier cells in a goal's 3 × 3 block, itself included
  double triedRadius = 1.5;          ///< metres; frontiers this near a tried goal are no goal
  /// Metres of ground along a ray where the floor is missing (nothing hit, or a return from
  /// below it) that end the ray with an occupied cell: a drop, or the void past a terrace. A
  /// threshold between room floors is shorter. 0 = off, rays then cross the void as free.
  double holeLength = 1.0;
  double holeDepth = 0.1;  ///< metres below the floor a return must lie to see through it
  /// Metres ahead of the pose where a blocked forward step marks a bump: a cell the approach
  /// walk (pathToward) avoids, for gaps the rays pass and the body does not. 0 = no marks.
  double bumpAhead = 0.2;
  double minApproachGain = 1.0;  ///< metres an approach walk must bring the goal nearer
  /// 0: a cell a ray ended in stays occupied (rays through it grazed its free part). N > 0:
  /// occupancy by votes, as a log-odds occupancy grid (Moravec & Elfes; OctoMap): a ray ending
  /// in a cell adds N, one crossing it takes 1, the sum clamped to [-2N, 4N]; occupied while
  /// it is positive. A doorway edge that a drifted pose once painted shut reopens as rays pass.
  int hitVotes = 0;
  /// Ours, off (the default): with hitVotes, one depth image votes once per cell, +N where any
  /// of its rays ended, else -1 where any crossed, so a cell's votes count views, not rays (one
  /// view's rays fill a near cell's votes to the cap).
  bool viewVotes = false;
  /// Ours, 0 = off (the default): with occupiedCost and hitVotes, a walk may cross only occupied
  /// cells whose votes are at most crossViews × hitVotes, i.e. seen shut by that many views net
  /// (with viewVotes); a wall seen again and again stays closed.
  int crossViews = 0;
  /// Ours, 0 = off (the default): extra cells a walk pays to step onto an occupied cell, which is
  /// then passable unless bumped; frontier walks then avoid bumped cells too. A wall drawn from a
  /// pose a cell off can seal a doorway on the grid; the body, which slides, may still pass,
  /// and where it cannot, the bump closes the cell for the next walk.
  double occupiedCost = 0;
  /// Ours, 0 = off (the default): metres a drawn cell may lie off for the pose's 1σ spread.
  /// A ray is cut where positionSd + range × yawSd reaches it, and nothing is drawn (nor a bump
  /// marked) once positionSd alone does: at 4 m a 10° yaw error moves a wall by 0.7 m, onto floor
  /// seen free before, and occupied cells are kept.
  double maxDrift = 0;
  /// Ours, 0 = off (the default): metres of position σ up to which the floor is drawn while
  /// the map-write gate is closed (objects still wait for it). Where nothing is there to
  /// measure against, as out of doors, the gate closes for staleness, and a frontier walked to
  /// then stays one: its look-around draws nothing.
  double closedGateSd = 0;
};
template <class V>
void describe(V& v, ExploredGridConfig& c) {
  v("cellSize", c.cellSize, Range::within(0.05, 10));  // finer would mark slowly
  v("maxRange", c.maxRange, Range::within(0, 20));
  v("columnStride", c.columnStride, Range::within(1, 10000));
  v("obstacleMin", c.obstacleMin, Range::within(0, 10));
  v("obstacleMax", c.obstacleMax, Range::within(0, 10));
  v("minFrontierDistance", c.minFrontierDistance, Range::within(0, 100));
  v("minFrontierSize", c.minFrontierSize, Range::within(1, 9));
  v("triedRadius", c.triedRadius, Range::within(0, 100));
  v("holeLength", c.holeLength, Range::within(0, 100));
  v("holeDepth", c.holeDepth, Range::within(0, 10));
  v("bumpAhead", c.bumpAhead, Range::within(0, 10));
  v("minApproachGain", c.minApproachGain, Range::within(0, 100));
  v("hitVotes", c.hitVotes, Range::within(0, 100));
  v("viewVotes", c.viewVotes);
  v("crossViews", c.crossViews, Range::within(0, 100));
  v("occupiedCost", c.occupiedCost, Range::within(0, 1000));
  v("maxDrift", c.maxDrift, Range::within(0, 100));
  v("closedGateSd", c.closedGateSd, Range::within(0, 100));
}

class ExploredGrid {
 public:
  enum class Cell : std::uint8_t { Unknown, Free, Occupied };
  struct Index {
    int i = 0, k = 0;  ///< along x, along z
  };

  explicit ExploredGrid(const ExploredGridConfig& config = {}) : config_(config) {}
  const ExploredGridConfig& config() const { return config_; }
  /// A new cell size clears the grid (its cells would mean other places).
  void setConfig(const ExploredGridConfig& c);
  void clear() {
    cells_.clear();
    votes_.clear();
    bumps_.clear();
  }

  /// Marks the rays of one depth image taken by a camera at `camera` (map frame, looking along
  /// its local -z) `cameraHeight` above the floor. An obstacle cell stays one: a ray through it
  /// only grazed its free part. A ray also ends where the floor below it goes missing for
  /// holeLength (config): the agent cannot walk where it sees no floor. Rays end at `range`
  /// metres of ground if that is short of maxRange (config).
  void integrate(const Observation& obs, const Pose2& camera, double cameraHeight,
                 double range = std::numeric_limits<double>::infinity());
  /// The ray length maxDrift (config) allows for a pose spread (1σ position in metres, yaw in
  /// radians): infinite when off or for no spread, 0 when nothing may be drawn.
  double driftRange(double positionSd, double yawSd) const;

  /// A blocked forward step at `pose` (map frame): marks the cell bumpAhead in front of it,
  /// unless that is the cell the pose stands in.
  void markBump(const Pose2& pose);
  bool bumped(const Index& c) const { return bumps_.count(key(c)) > 0; }
  int bumpCount() const { return static_cast<int>(bumps_.size()); }
  /// Calls f(index) for every bumped cell, in no set order.
  template <class F>
  void forEachBump(F&& f) const {
    for (const std::int64_t b : bumps_) f(indexOfKey(b));
  }

  Index indexOf(const Vec2& p) const;
  Vec2 centre(const Index& c) const;
  Cell at(const Index& c) const;
  /// A free cell with a 4-neighbour never seen.
  bool frontier(const Index& c) const;
  int count(Cell kind) const;
  int frontierCount() const;
  /// Calls f(index, cell) for every cell seen (free or occupied), in no set order.
  template <class F>
  void forEachCell(F&& f) const {
    for (const auto& e : cells_) f(indexOfKey(e.first), e.second);
  }

  /// The shortest walk over free cells (8-connected, no corner cutting; occupied ones at
  /// occupiedCost, config) from `from` to the nearest
  /// frontier goal: a frontier cell with enough frontier around it, at least minFrontierDistance
  /// away and not within triedRadius of a `tried` point. Cell centres, the start's first; empty if
  /// there is none.
  std::vector<Vec2> pathToFrontier(const Vec2& from, const std::vector<Vec2>& tried) const;
  /// The shortest walk over free, unbumped cells from `from` to the reachable cell nearest
  /// `goal`, if that cell is at least minApproachGain nearer the goal than `from`; else empty.
  std::vector<Vec2> pathToward(const Vec2& from, const Vec2& goal) const;
  /// The cells pathToFrontier could walk to from `from` (itself included), in no set order.
  std::vector<Index> reachable(const Vec2& from) const;
  /// Whether pathToFrontier would take `c` for a goal, walking from `from` after `tried`.
  bool goal(const Index& c, const Vec2& from, const std::vector<Vec2>& tried) const;

 private:
  static std::int64_t key(const Index& c);
  static Index indexOfKey(std::int64_t key);
  void mark(const Index& c, Cell kind);
  /// One ray's verdict on a cell: it ended there (`hit`) or crossed it.
  void vote(const Index& c, bool hit);
  /// Whether a walk may step onto occupied cell `c` (occupiedCost, crossViews).
  bool crossable(const Index& c) const;
  double holeStart(const Observation& obs, int u, double slant, double cameraHeight,
                   double limit) const;
  using Parents = std::unordered_map<std::int64_t, std::int64_t>;
  /// Cheapest-first from `start` over free cells (unbumped ones too if `avoidBumps`; occupied,
  /// unbumped ones at occupiedCost per step when that is on), 8-
  /// connected without corner cutting, a diagonal move costing `diagonal` cells: true at the
  /// first cell `stop` accepts (put in `found`), else false once every reachable cell was
  /// visited. `parent` gets the search tree.
  template <class Stop>
  bool search(const Index& start, bool avoidBumps, double diagonal, Parents& parent, Stop&& stop,
              Index* found) const;
  std::vector<Vec2> pathFrom(const Parents& parent, const Index& end) const;

  ExploredGridConfig config_;
  std::unordered_map<std::int64_t, Cell> cells_;
  std::unordered_map<std::int64_t, int> votes_;  ///< hitVotes > 0 only
  std::unordered_set<std::int64_t> bumps_;
};

/// The grid as JSON, for dumps read outside the program (scripts/explored_png.py): cellSize and
/// the [i, k] indices of its free, occupied, frontier and bumped cells, and of the cells a
/// frontier walk from `from` reaches and takes for goals after `tried`; each list sorted.
Json toJson(const ExploredGrid& g, const Vec2& from, const std::vector<Vec2>& tried);

}  // namespace toponav::map
