#pragma once
// The object-centric topological map (paper §3.3): an undirected weighted graph of backbone nodes
// (poses the agent occupied, waypoints only) and object nodes (id, a 3D position fixed at its
// first write, up to maxPatches image patches, the backbone nodes it was seen from). Positions are
// in the map frame (the start pose); nothing here enforces global consistency.
//
// Backbone edges never cross a wall the agent has not crossed. An edge exists only if
//   walked  the agent stepped from one node to the other (consecutive poses), or
//   detour  the nodes are within linkRadius and already joined by a walked route at most
//           maxDetour times their distance (a shortcut across a corner the agent went round), or
//   seen    the nodes are within linkRadius and the current depth image shows the straight
//           segment free for the agent's body (FreeSpace below).
// A wall between two nodes fails all three: the agent never stepped through it, the walked
// route round it is long, and the depth image shows the wall.

#include <cstdint>
#include <map>
#include <unordered_map>
#include <vector>

#include "core/common/json_util.h"
#include "core/common/pose2.h"

namespace toponav::map {

struct MapConfig {
  double mergeRadius = 0.2;  ///< metres; a pose this close to a backbone node revisits it
  double linkRadius = 0.75;  ///< metres; longest detour or seen edge
  double maxDetour = 1.6;    ///< walked route / straight distance allowed for a detour edge
  int maxPatches = 4;        ///< N_i, patches kept per object
};
template <class V>
void describe(V& v, MapConfig& c) {
  v("mergeRadius", c.mergeRadius, Range::within(0, 10));
  v("linkRadius", c.linkRadius, Range::within(0, 10));
  v("maxDetour", c.maxDetour, Range::within(1, 100));
  v("maxPatches", c.maxPatches, Range::within(0, 64));
}

/// Whether the straight segment between two ground points is free for the agent, as far as the
/// agent's current sensing can tell. Implementations answer false when they cannot see it.
class FreeSpace {
 public:
  virtual ~FreeSpace() = default;
  virtual bool clear(const Vec2& from, const Vec2& to) const = 0;
};

enum class EdgeKind { Walked, Detour, Seen };

struct Edge {
  int to = 0;
  double length = 0.0;  ///< metres, straight distance between the node positions
  EdgeKind kind = EdgeKind::Walked;
};

struct BackboneNode {
  int index = 0;
  Pose2 pose;         ///< estimated pose at the first visit, map frame
  int firstStep = 0;  ///< elementary step of the first visit
  int visits = 1;
  std::vector<Edge> edges;
};

struct Vec3 {
  double x = 0, y = 0, z = 0;  ///< metres, map frame (y up)
};

struct Patch {
  int size = 0;                   ///< side, pixels (square RGB)
  std::vector<std::uint8_t> rgb;  ///< size² × 3
  int sourceArea = 0;             ///< bounding-box area in the camera image it came from, pixels
  int step = 0;                   ///< elementary step it was taken at
};

struct ObjectNode {
  std::uint32_t id = 0;        ///< instance id from the semantic mask
  Vec3 position;               ///< at the first write, never moved afterwards
  std::vector<Patch> patches;  ///< at most maxPatches
  std::vector<int> seenFrom;   ///< backbone node indices, ascending, unique
  int firstStep = 0;
};

class TopologicalMap {
 public:
  explicit TopologicalMap(const MapConfig& config = {});
  const MapConfig& config() const { return config_; }
  void setConfig(const MapConfig& c) { config_ = c; }

  /// Empty map: the start of an episode.
  void clear();

  /// The agent now stands at `pose` (after elementary step `step`): merges it into a backbone
  /// node within mergeRadius (the nearest) or adds a node, links it to the previous current node
  /// (walked) and to nearby nodes (detour, seen through `view` if given). Returns the node index,
  /// which becomes the current node.
  int addPose(const Pose2& pose, int step, const FreeSpace* view = nullptr);
  /// The node of the latest addPose, -1 before the first.
  int currentNode() const { return current_; }

  /// Records an object seen from backbone node `node`. A new id creates the node at `position`;
  /// a known id keeps its position. Either way `node` joins seenFrom and the patch is offered
  /// (offerPatch). Returns true if the object is new.
  bool writeObject(std::uint32_t id, const Vec3& position, Patch patch, int node, int step);
  /// Patch and sighting for an object that is already known (no position: used while the
  /// map-write gate is closed). False if the id is unknown.
  bool updateKnownObject(std::uint32_t id, Patch patch, int node);

  const std::vector<BackboneNode>& nodes() const { return nodes_; }
  const BackboneNode& node(int i) const { return nodes_.at(i); }
  int nodeCount() const { return static_cast<int>(nodes_.size()); }
  /// Object nodes in the order they were first written.
  const std::vector<ObjectNode>& objects() const { return objects_; }
  const ObjectNode* object(std::uint32_t id) const;
  bool knows(std::uint32_t id) const { return object(id) != nullptr; }
  int edgeCount() const;  ///< undirected edges

  /// Nearest backbone node to p (Euclidean), -1 if there is none.
  int nearestNode(const Vec2& p) const;
  /// Dijkstra over backbone edges: node indices from `from` to `to` inclusive, empty if `to`
  /// is unreachable. `length` (if given) receives the path length in metres.
  std::vector<int> shortestPath(int from, int to, double* length = nullptr) const;
  /// Lengths from `from` to every node (+inf where unreachable), for choosing among goals.
  std::vector<double> distancesFrom(int from) const;

 private:
  void link(int a, int b, EdgeKind kind);
  bool linked(int a, int b) const;
  /// Walked-route distance from a to b, stopping the search at `limit` (returns +inf beyond).
  double boundedDistance(int a, int b, double limit) const;

  /// Backbone nodes within `radius` of p (stored positions), ascending index.
  std::vector<int> nodesWithin(const Vec2& p, double radius) const;

  MapConfig config_;
  std::vector<BackboneNode> nodes_;
  /// Uniform hash grid over node positions for neighbour look-ups; the cell side is fixed while
  /// the map is non-empty (clear() takes it from the current linkRadius).
  std::unordered_map<std::int64_t, std::vector<int>> grid_;
  double cell_ = 0.75;  ///< metres
  std::vector<ObjectNode> objects_;
  std::map<std::uint32_t, int> objectIndex_;  ///< id -> index in objects_
  int current_ = -1;
};

/// Offers a patch: kept if there is room, else it replaces the smallest patch (by sourceArea)
/// when it is bigger; otherwise dropped. Returns true if kept.
bool offerPatch(std::vector<Patch>& patches, Patch patch, int maxPatches);

}  // namespace toponav::map

template <>
struct toponav::EnumNames<toponav::map::EdgeKind> {
  static constexpr std::array<std::pair<toponav::map::EdgeKind, const char*>, 3> table{
      {{toponav::map::EdgeKind::Walked, "walked"},
       {toponav::map::EdgeKind::Detour, "detour"},
       {toponav::map::EdgeKind::Seen, "seen"}}};
};
