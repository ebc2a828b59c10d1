#pragma once
// 2D navigability grid over a scene's rooms: reachability, geodesic distances (for SPL and the
// evaluator) and uniform sampling of start poses. A cell is navigable if its centre is indoors
// (inside a room outline, or within roomMargin of one, which bridges door openings whose room
// outlines stop at the wall faces) and farther than agentRadius from every footprint that the
// agent's cylinder would hit. Grid cell (i, j) covers x in origin.x + [i, i+1) cellSize and
// z in origin.z + [j, j+1) cellSize; cells are stored row-major, index j * width + i.

#include <cstdint>
#include <limits>
#include <vector>

#include "core/assets/scene.h"
#include "core/common/pose2.h"
#include "core/common/range.h"
#include "core/common/rng.h"
#include "core/sim/agent.h"

namespace toponav::sim {

/// The grid's own parameters; the agent's radius (obstacles are inflated by it) and height
/// (footprints above it do not block) come from its AgentConfig.
struct NavGridConfig {
  double cellSize = 0.05;    ///< metres
  double roomMargin = 0.15;  ///< metres, cells this close to a room outline count as indoors
};
template <class V>
void describe(V& v, NavGridConfig& c) {
  v("cellSize", c.cellSize, Range::aboveUpTo(0, 2));
  v("roomMargin", c.roomMargin, Range::within(0, 2));
}

struct GridCell {
  int i = 0;  ///< column, along x
  int j = 0;  ///< row, along z
};

class NavGrid {
 public:
  static constexpr float kUnreachable = std::numeric_limits<float>::infinity();

  explicit NavGrid(const assets::Scene& scene, const NavGridConfig& config = {},
                   const AgentConfig& agent = {});

  const NavGridConfig& config() const { return config_; }
  int width() const { return width_; }
  int height() const { return height_; }
  Vec2 origin() const { return origin_; }  ///< corner of cell (0, 0), metres

  bool inGrid(const GridCell& c) const {
    return c.i >= 0 && c.j >= 0 && c.i < width_ && c.j < height_;
  }
  /// The cell containing p (may lie outside the grid).
  GridCell cellOf(const Vec2& p) const;
  Vec2 cellCentre(const GridCell& c) const;
  int index(const GridCell& c) const { return c.j * width_ + c.i; }

  bool navigable(const GridCell& c) const;
  bool navigable(const Vec2& p) const { return navigable(cellOf(p)); }
  /// True if the cell's centre is indoors (regardless of obstacles).
  bool indoors(const GridCell& c) const;

  /// Connected components of navigable cells (8-connected), numbered by decreasing size:
  /// 0 is the largest. -1 for a point that is not navigable.
  int componentOf(const Vec2& p) const;
  int componentCount() const { return static_cast<int>(componentCells_.size()); }
  bool reachable(const Vec2& a, const Vec2& b) const;

  /// Shortest path length through navigable cells (8-connected, diagonal steps cost sqrt 2
  /// cells) between the cells of a and b; +inf if either is not navigable or unreachable.
  double geodesicDistance(const Vec2& a, const Vec2& b) const;
  /// Geodesic distance of every cell to the goal's cell (kUnreachable where there is no path),
  /// indexed like the grid. Compute once per target, then look up with distanceAt.
  std::vector<float> distanceField(const Vec2& goal) const;
  /// Distance to the nearest navigable cell within `radius` of `centre` (e.g. a target's
  /// success region; the target itself stands in an obstacle).
  std::vector<float> distanceFieldToRegion(const Vec2& centre, double radius) const;
  /// Looks p up in a field from distanceField; kUnreachable outside the grid.
  double distanceAt(const std::vector<float>& field, const Vec2& p) const;

  /// Navigable area, m²: of all cells, or of one component.
  double navigableArea() const;
  double componentArea(int component) const;

  /// The centre of a navigable cell, uniform over the cells of `component` (-1: all navigable
  /// cells). The component must exist and be non-empty.
  Vec2 sampleNavigable(RandomStream& rng, int component = -1) const;

  /// A wall object fencing the indoor region: one footprint per row run of outdoor cells that
  /// touch indoor cells. Added to a CollisionWorld it keeps the agent in where a scene has no
  /// walls (terraces, open sides of houses); it has no mesh. `id` must be unused in the scene.
  assets::SceneObject fenceObject(int id, double height = 2.5) const;
  /// The fence's faces the agent could see (ours): a vertical quad, facing indoors, on every
  /// edge between an indoor cell and a fence cell farther than `wallClearance` metres from each
  /// footprint of `structure` (walls, doors, windows: where they stand, they are what is seen).
  /// Collinear edges are merged, and each face has a strip just below the floor that fills the
  /// gap to the floor's edge. One part, material 0; empty where walls close every side.
  assets::Mesh fenceFaces(const std::vector<assets::SceneObject>& structure, double height,
                          double wallClearance) const;

  /// A copy with the footprints of `objects` added as obstacles and the components numbered
  /// anew: the grid an episode's placed objects leave (the simulator's own grid stays static).
  NavGrid withObstacles(const std::vector<assets::SceneObject>& objects) const;

  /// Grey image, row 0 = the lowest z: 255 navigable, 110 indoors but blocked, 0 outdoors.
  std::vector<std::uint8_t> occupancyImage(int& w, int& h) const;

 private:
  void rasteriseRooms(const assets::Scene& scene);
  void rasteriseObstacles(const std::vector<assets::SceneObject>& objects);
  void labelComponents();
  /// An outdoor cell beside an indoor one (8-neighbourhood): where the fence stands.
  bool fenceCell(const GridCell& c) const;
  /// Metres from the nearest source to every cell; stops once stopAt (if >= 0) is settled.
  std::vector<double> dijkstra(const std::vector<int>& sources, int stopAt) const;
  static std::vector<float> toField(const std::vector<double>& dist);

  NavGridConfig config_;
  double agentRadius_, agentHeight_;  ///< metres, from the AgentConfig
  int width_ = 0, height_ = 0;
  Vec2 origin_;
  std::vector<std::uint8_t> indoors_;             ///< per cell
  std::vector<std::uint8_t> blocked_;             ///< per cell: within agentRadius of a footprint
  std::vector<int> component_;                    ///< per cell, -1 if not navigable
  std::vector<std::vector<int>> componentCells_;  ///< ascending cell indices per component
  std::vector<int> navigableCells_;               ///< ascending indices of all navigable cells
};

}  // namespace toponav::sim
