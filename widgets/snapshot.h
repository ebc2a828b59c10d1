#pragma once
// What the worker publishes after a command (DESIGN.md convention 7): an immutable snapshot that
// the GUI shows and never writes back. Per-step data for paths and plots travels as StepSamples
// (only the steps since the previous snapshot the GUI took), so a snapshot stays O(map size)
// and the GUI accumulates the history itself.

#include <QImage>
#include <QMetaType>
#include <QString>
#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "core/common/json_util.h"
#include "core/common/pose2.h"
#include "core/session/session.h"
#include "widgets/tuning.h"

namespace toponav::widgets {

/// What the worker runs: one episode setting, applied at the next load or reset.
struct EpisodeSettings {
  std::string condition = "full";  ///< a PoseCondition name (enumNames)
  std::string task = "1";          ///< 1, 2-immediate, 2-terminal, 3-immediate or 3-terminal
  std::string policy = "oracle";   ///< oracle, random or a checkpoint (DIR or DIR/policy.json)
  int stepBudget = 10000;          ///< elementary actions per episode
};
template <class V>
void describe(V& v, EpisodeSettings& c) {
  v("condition", c.condition);
  v("task", c.task);
  v("policy", c.policy);
  v("stepBudget", c.stepBudget);
}

/// One elementary step (or the start, step 0), as the plots and paths need it.
struct StepSample {
  int step = 0;
  Pose2 trueWorld, estWorld;  ///< world frame (estimate: start ∘ estimate)
  double posError = 0;        ///< metres, start-aligned frame
  double yawErrorDeg = 0;     ///< degrees, wrapped
  double sigmaPos = 0;        ///< metres, 1σ along the major axis of the position covariance
  double sigmaYawDeg = 0;     ///< degrees, 1σ
  int matches = 0;            ///< re-found anchors used by Kabsch
  bool measured = false;      ///< Kabsch produced a measurement
  bool accepted = false;      ///< ... and the gate let it in
  bool recovered = false;     ///< Full-Plus re-initialised the filter here
  bool bumped = false;        ///< a forward step the bump sensor fired on
  double nees = 0;            ///< NaN where undefined (no covariance)
  double nis = 0;             ///< the measurement's; NaN without one
  char action = '-';          ///< commanded action ('-' at the start)
};

/// A run pinned as "A" for comparison (Episode ▸ Pin as A): its name and every step; the views
/// draw it beside the current run, which is then "B".
struct PinnedRun {
  QString name;  ///< "full, seed 1000, 2BedroomApartment"
  std::vector<StepSample> steps;
};

/// A live tuning change, drawn as a vertical marker in the plots.
struct TuningMark {
  int step = 0;  ///< the first step that ran with the new values
  QString what;  ///< the changed fields, "ekf.gateChi2 11.34 → 20; …"
};

/// One ORB keypoint of the current frame.
struct KeypointView {
  float u = 0, v = 0;    ///< pixels
  bool matched = false;  ///< re-found an anchor used by Kabsch (else new)
};

/// Where the running macro's target is in the current frame.
struct HomingView {
  std::uint32_t id = 0;                ///< 0: no macro running
  bool visible = false;                ///< its mask is in view: box valid
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< pixels, box of the mask (x1, y1 one past)
  bool projected = false;  ///< not visible, but its map position projects into the image
  double u = 0, v = 0;     ///< pixels, that projection (through the estimated pose)
};

struct MapNodeView {
  double x = 0, z = 0;  ///< metres, world frame (map position through the start pose)
};
/// A cell of the explored floor (map::ExploredGrid), in the map frame.
struct ExploredCellView {
  int i = 0, k = 0;  ///< cell index along the map frame's x and z
  enum Kind : std::uint8_t { Free, Occupied, Frontier, Bumped } kind = Free;
};
struct MapEdgeView {
  int a = 0, b = 0;  ///< node indices, a < b
};
struct ObjectView {
  std::uint32_t id = 0;
  double x = 0, z = 0;       ///< metres, world frame (where the map put it)
  bool target = false;       ///< one of the episode's targets
  bool current = false;      ///< the current target
  bool macroTarget = false;  ///< what the running macro homes on
};
struct TargetTruth {
  std::uint32_t id = 0;
  double x = 0, z = 0;  ///< metres, world frame, true placement
};

/// The floor plan, made once per load and shared by every snapshot of that scene.
struct FloorPlan {
  QImage occupancy;         ///< row 0 = lowest z; 255 free, 110 blocked indoors, 0 outdoors
  double originX = 0;       ///< metres, corner of cell (0, 0)
  double originZ = 0;       ///< metres
  double cellSize = 0.05;   ///< metres
  QStringList levelIds;     ///< every level of the home; empty if it has none
  QStringList levelLabels;  ///< "1st floor (1.12 m, 9 rooms, 85 m²)", in the same order
  int level = -1;           ///< index of the level loaded
  QString levelName;        ///< its name (empty for a home without levels)
};

struct FrameSnapshot {
  QString scene;
  std::uint64_t seed = 0;
  int episode = 0;  ///< increments on every load / reset: the GUI clears its history on a change
  int step = 0;
  bool finished = false;
  bool collided = false;
  EpisodeSettings settings;
  QImage rgb, depth, ids;  ///< depth as grey (0-5 m), ids colourised
  int visibleObjects = 0;  ///< objects (not structure) with pixels in view
  std::shared_ptr<const FloorPlan> plan;
  Pose2 start;                         ///< world pose of the map frame
  Pose2 trueWorld, estWorld;           ///< world frame
  Pose2 trueStart, estStart;           ///< start-aligned (map) frame
  std::array<double, 4> covXzWorld{};  ///< position covariance in world axes, row-major, m²
  double sigmaYawDeg = 0;              ///< degrees
  std::vector<MapNodeView> nodes;
  std::vector<MapEdgeView> edges;
  std::vector<ObjectView> objects;
  std::vector<TargetTruth> targets;        ///< in task order
  std::vector<int> route;                  ///< node indices of the planned route
  std::vector<ExploredCellView> explored;  ///< the explored floor (map frame, via `start`)
  double exploredCellSize = 0;             ///< metres, the grid's own (set with the cells)
  std::vector<MapNodeView> walk;           ///< a frontier walk's cells ahead, world frame
  QString phase;                           ///< the controller's phase
  std::uint32_t macroTarget = 0;
  std::uint32_t currentTarget = 0;
  int progress = 0, numTargets = 1;
  int macros = 0, founds = 0, foundsArrived = 0;
  int bumps = 0;  ///< forward steps the bump sensor fired on, this episode (the runner's count)
  double posRmse = 0, yawRmseDeg = 0;  ///< so far: metres, degrees
  QString lastFound;                   ///< the latest FOUND, described
  bool success = false;
  bool genuine = false;                 ///< success with no target reached by a give-up (paper)
  bool deliberate = false;              ///< every target reached by arriving at it (ours)
  std::vector<StepSample> samples;      ///< steps since the previous snapshot taken, ascending
  std::vector<KeypointView> keypoints;  ///< this frame's ORB keypoints (vision conditions)
  HomingView homing;
  std::vector<TuningMark> marks;  ///< every live change of this episode, ascending
  Tuning applied;                 ///< read back from the core objects after the last command
  /// The session that reproduces this episode: its settings and seed, the initial tuning and
  /// its tuning events (as episode 0). Shared by snapshots until it changes.
  std::shared_ptr<const session::Session> session;
  QString sessionFile;        ///< anchors the session's relative paths; empty: never saved
  int sessionOpened = 0;      ///< increments with every session opened from a file
  Tuning tuning;              ///< in effect now (the panel's, or a session event's)
  int tuningFromSession = 0;  ///< increments when a session event (not the panel) set `tuning`
  QString recording;          ///< the recording being written (empty: none)
};
using SnapshotPtr = std::shared_ptr<const FrameSnapshot>;

/// Newest wins: the worker puts, the GUI takes. A snapshot that replaces one not yet taken
/// inherits its samples (same episode), so the history never loses a step.
class SnapshotMailbox {
 public:
  /// True if the box was empty (the taker needs a notification).
  bool put(std::shared_ptr<FrameSnapshot> s);
  SnapshotPtr take();

 private:
  std::mutex mutex_;
  SnapshotPtr pending_;
};

}  // namespace toponav::widgets

Q_DECLARE_METATYPE(toponav::widgets::SnapshotPtr)
Q_DECLARE_METATYPE(toponav::widgets::EpisodeSettings)
