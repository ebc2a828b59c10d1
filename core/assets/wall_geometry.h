#pragma once
// Wall meshes and collision footprints. A wall is cut into straight segments (an arc wall into
// pieces of at most maxArcStep); each segment is a quadrilateral prism in plan (left and right
// side lines), with its top linear from start to end height. Doors and windows cut rectangular
// holes (an along-wall interval x [yMin, yMax]); the mesh is built as boxes around the holes,
// emitting only the faces that can be seen. Collision footprints are the segment boxes minus
// the along-wall intervals of passable (open door) holes only.
//
// Left/right follow Sweet Home 3D: walking from the wall's start to its end, the left side is
// on the left in the plan (plan y down), i.e. at (dz, -dx) for a direction (dx, dz).
// A positive arcExtent bulges the wall to its left side (checked against the example homes'
// room outlines along the round wall of 1BedroomApartmentWithRoundWall).

#include <vector>

#include "core/assets/scene.h"

namespace toponav::assets {

/// A wall in toponav units with joins and materials resolved.
struct WallInput {
  Vec2 start, end;           ///< centre line ends, metres
  double thickness = 0.1;    ///< metres
  double heightStart = 2.5;  ///< metres
  double heightEnd = 2.5;    ///< metres
  double arcExtent = 0.0;    ///< radians (Sweet Home 3D sign), 0 = straight
  double extendStart = 0.0;  ///< metres added before the start (joined walls close corners)
  double extendEnd = 0.0;    ///< metres added after the end
  bool joinedStart = false;  ///< no end face at the start (it is inside the joined wall)
  bool joinedEnd = false;
  int leftMaterial = 0, rightMaterial = 0;  ///< Scene::materials indices of the two sides
  int topMaterial = 0;                      ///< the wall's top face
  int edgeMaterial = 0;                     ///< end faces, jambs, sills and lintels of openings
  double leftTexWidth = 1.0, leftTexHeight = 1.0;    ///< metres per texture tile (uv scale)
  double rightTexWidth = 1.0, rightTexHeight = 1.0;  ///< metres per texture tile
};

/// One straight piece of a wall; f in [0, 1] runs from c0 to c1.
struct WallSegment {
  Vec2 c0, c1;                            ///< centre line, metres
  Vec2 l0, l1;                            ///< left side line
  Vec2 r0, r1;                            ///< right side line
  double h0 = 2.5, h1 = 2.5;              ///< top height at c0 and c1, metres
  double s0 = 0.0;                        ///< along-wall distance at c0 (texture u), metres
  bool capStart = false, capEnd = false;  ///< draw the wall's end faces here
  double length() const;
  Vec2 direction() const;  ///< unit c0 -> c1
};

/// A door or window in plan: its outline (convex, 4 corners) and width axis.
struct WallOpening {
  std::vector<Vec2> outline;
  Vec2 widthAxis{1, 0};       ///< unit vector along the piece's width
  double yMin = 0, yMax = 2;  ///< metres
  bool passable = false;      ///< an open door: no collision across it
};

/// An opening's cut in one segment.
struct WallHole {
  double f0 = 0, f1 = 0;  ///< along-segment fractions
  double y0 = 0, y1 = 0;  ///< metres
  bool passable = false;
};

/// Straight segments of a wall; arcs get ceil(|arcExtent| / maxArcStep) pieces.
std::vector<WallSegment> wallSegments(const WallInput& wall, double maxArcStep);

/// Where `o` cuts `seg`: true with fractions [f0, f1] if their plan shapes overlap and the
/// opening runs along the segment (width axis within 30 degrees of it).
bool openingInterval(const WallSegment& seg, const WallOpening& o, double& f0, double& f1);

/// Appends the visible faces of `seg` around `holes` to per-material triangle buckets.
class WallMeshBuilder {
 public:
  explicit WallMeshBuilder(const WallInput& wall) : wall_(wall) {}
  void addSegment(const WallSegment& seg, const std::vector<WallHole>& holes);
  /// The finished mesh (one SubMesh per material used).
  Mesh finish();

 private:
  struct Bucket {
    int material = 0;
    std::vector<std::uint32_t> indices;
  };
  Bucket& bucket(int material);
  void quad(int material, const float (*p)[3], const float (*uv)[2], const float* outward);

  const WallInput& wall_;
  Mesh mesh_;
  std::vector<Bucket> buckets_;
};

/// Collision boxes of `seg` with gaps at passable holes; y from 0 to the segment's top.
std::vector<Footprint> wallFootprints(const WallSegment& seg, double thickness,
                                      const std::vector<WallHole>& holes);

}  // namespace toponav::assets
