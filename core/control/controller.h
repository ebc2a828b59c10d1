#pragma once
// The macro-action executor (paper §3.7). A macro targets one object node:
//   route   shortest backbone path to the node that saw the object from closest, waypoint by
//           waypoint (turn to face, step);
//   search  at the route's end, turn on the spot until the object is in view; if it does not
//           show (a drifted pose puts the node elsewhere), try the next node that saw it;
//   home    once the object is in view and near: turn to centre its mask, step forward, and
//           FOUND (`arrived`) when its depth is within arriveDistance or a centred step bumps;
//           when it drops out of view (small objects fall under perception's pixel minimum
//           near the image centre, where a wide lens shows them smallest), keep going to where
//           it was last seen, and look round there;
//   recover on a stall (no progress on the waypoint, repeated bumps): turn away and step, then
//           re-plan; after maxRecoveries, or at the macro time-out, FOUND (`gave_up`).
// Looking around (a full turn on the spot) happens at the start of an episode and after each
// arrival, so that the map grows; when the map knows no object yet, an exploration walk
// (straight until blocked, then a random turn, then another look-around) finds some.
// The controller reads only the pose estimate, the observation and the map.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/common/action.h"
#include "core/common/action_space.h"
#include "core/common/json_util.h"
#include "core/common/observation.h"
#include "core/common/pose2.h"
#include "core/common/rng.h"
#include "core/control/near_obstacles.h"
#include "core/map/topological_map.h"
#include "core/perception/perception.h"

namespace toponav::map {
class ExploredGrid;
}

namespace toponav::control {

struct ControllerConfig {
  double faceToleranceDeg = 6.0;    ///< degrees; a waypoint farther off the heading is turned to
  double waypointReached = 0.2;     ///< metres
  double homingRange = 2.5;         ///< metres; a visible target this near switches to homing
  double arriveDistance = 0.6;      ///< metres, camera to the target's median surface point
  double contactDistance = 1.1;     ///< metres; a centred bump this near the target arrives too
  double homingToleranceDeg = 8.0;  ///< degrees; the target's bearing beyond this is turned to
  int lookAroundTurns = 36;         ///< turns of a look-around (36 × 10° = a full turn)
  int macroTimeout = 800;           ///< elementary steps before a macro gives up
  int stallWindow = 24;             ///< steps in which a waypoint must come 0.1 m closer
  int maxBumps = 3;                 ///< consecutive bumps that count as a stall
  int maxRecoveries = 3;            ///< stalls per macro before it gives up
  int maxGoals = 3;                 ///< goal nodes searched before the macro gives up
  int recoverTurns = 9;             ///< turns of a recovery (90°)
  int recoverSteps = 2;             ///< forward steps of a recovery
  int lostPatience = 40;            ///< homing steps without seeing the target before re-planning
  int exploreSteps = 30;            ///< longest straight leg of an exploration walk
  /// A policy may ask for a walk to the frontier of the explored floor (the oracle does); off
  /// reproduces the runs made before 2026-12-20.
  bool frontierWalks = true;
  /// Ours (issue 22): a policy that cannot ask for a walk (the DQN, Random-Macro) gets one after
  /// each macro that earned no reward, when a frontier is reachable; off is the paper's rule.
  bool walkAfterMacro = false;
  /// Ours (issue 20): once no measurement has been accepted for retraceAfterSteps steps and the
  /// position σ exceeds retraceSigma, the runner has the controller turn round and undo what it
  /// commanded since the last accepted one (control/retrace.h), then look round. Once per spell
  /// without an accepted measurement. Off: the paper's controller.
  bool retraceWhenLost = false;
  int retraceAfterSteps = 300;  ///< steps since the last accepted measurement
  double retraceSigma = 1.0;    ///< metres, position σ = √(σx² + σz²) that counts as lost
  int retraceMaxSteps = 400;    ///< the latest actions kept for undoing (older ones are dropped)
  /// Ours (issue 22): a forward step that would sweep the body into what the depth images of
  /// the last steps showed (NearObstacles) is not commanded; the phase answers as to a bump
  /// that moved nothing (on a route or in homing: a stall, whose recovery turns away from the
  /// side that showed more). A bump under Full is a whole step of false odometry. After such a
  /// stall, forward steps go through (the bump sensor decides) until stopRearm of them moved
  /// the body, so that clutter the body would slide past does not hold it. Off: the paper's
  /// controller, which learns of an obstacle by hitting it.
  bool depthStop = false;
  double stopHeightMin = 0.1;  ///< metres above the floor; lower returns are floor or sill
  double stopMemory = 2.0;     ///< metres round the body within which returns are kept
  int stopRearm = 2;           ///< clean forward steps after a depth-stop stall
  /// Ours, off: a frontier walk whose closing look-around wrote nothing into the map (the
  /// map-write gate was closed throughout) does not retire its goal, once per goal: the agent
  /// learned nothing there, and under a closed gate a frontier stays one.
  bool retryBlindWalks = false;
  /// Ours, 0 = off: times a frontier walk that maxBumps consecutive bumps end before its last
  /// cell gives its goal back instead of retiring it: the goal was never reached, and the bumped
  /// cell (map.explored.bumpAhead) sends the next walk round it. Matters where walks may cross
  /// occupied cells (map.explored.occupiedCost), which may be real walls.
  int blockedWalkRetries = 0;
  /// Ours, off: once no untried frontier goal is left, the tried ones are forgotten and the
  /// nearest frontier is a goal again. A walk that cleared nothing (its look-around blind, its
  /// floor drawn from a pose a cell off, bumped short) gets another try; so do dead ends, but
  /// with no goal left the agent had nothing better to walk to.
  bool retryTriedWhenStuck = false;
};
template <class V>
void describe(V& v, ControllerConfig& c) {
  v("faceToleranceDeg", c.faceToleranceDeg, Range::aboveUpTo(0, 180));
  v("waypointReached", c.waypointReached, Range::aboveUpTo(0, 100));
  v("homingRange", c.homingRange, Range::within(0, 100));
  v("arriveDistance", c.arriveDistance, Range::aboveUpTo(0, 100));
  v("contactDistance", c.contactDistance, Range::within(0, 100));
  v("homingToleranceDeg", c.homingToleranceDeg, Range::aboveUpTo(0, 180));
  v("lookAroundTurns", c.lookAroundTurns, Range::within(1, 100000));
  v("macroTimeout", c.macroTimeout, Range::within(1, 1000000));
  v("stallWindow", c.stallWindow, Range::within(1, 1000000));
  v("maxBumps", c.maxBumps, Range::within(1, 100000));
  v("maxRecoveries", c.maxRecoveries, Range::within(0, 100000));
  v("maxGoals", c.maxGoals, Range::within(1, 100000));
  v("recoverTurns", c.recoverTurns, Range::within(0, 100000));
  v("recoverSteps", c.recoverSteps, Range::within(0, 100000));
  v("lostPatience", c.lostPatience, Range::within(0, 1000000));
  v("exploreSteps", c.exploreSteps, Range::within(1, 1000000));
  v("frontierWalks", c.frontierWalks);
  v("walkAfterMacro", c.walkAfterMacro);
  v("retraceWhenLost", c.retraceWhenLost);
  v("retraceAfterSteps", c.retraceAfterSteps, Range::within(1, 1000000));
  v("retraceSigma", c.retraceSigma, Range::within(0, 100));
  v("retraceMaxSteps", c.retraceMaxSteps, Range::within(1, 1000000));
  v("depthStop", c.depthStop);
  v("stopHeightMin", c.stopHeightMin, Range::within(0, 10));
  v("stopMemory", c.stopMemory, Range::within(0, 100));
  v("stopRearm", c.stopRearm, Range::within(0, 1000000));
  v("retryBlindWalks", c.retryBlindWalks);
  v("blockedWalkRetries", c.blockedWalkRetries, Range::within(0, 1000000));
  v("retryTriedWhenStuck", c.retryTriedWhenStuck);
}

enum class FoundCause { Arrived, GaveUp };
enum class Phase { Idle, LookAround, Explore, Route, Search, Home, Recover, Retrace };

/// The elementary action to command and, for FOUND, why.
struct ControlStep {
  ControlStep() = default;
  ControlStep(Action a, FoundCause c = FoundCause::Arrived, std::string r = {})
      : action(a), cause(c), reason(std::move(r)) {}
  Action action = Action::TurnLeft;
  FoundCause cause = FoundCause::Arrived;  ///< meaningful when action == Found
  std::string reason;                      ///< short, for logs: "arrived", "timeout", ...
};

/// What the controller sees each step (all from the agent's side).
struct ControlInput {
  Pose2 estimate;                            ///< map frame
  const Observation* observation = nullptr;  ///< for collided
  const std::vector<perception::ObjectObservation>* objects = nullptr;
  const map::TopologicalMap* map = nullptr;
  ActionSpace actions;     ///< step and body, for depthStop
  bool mapWritten = true;  ///< the map-write gate let the last view into the map
};

class Controller {
 public:
  explicit Controller(const ControllerConfig& config = {});
  const ControllerConfig& config() const { return config_; }
  void setConfig(const ControllerConfig& c) { config_ = c; }

  /// A new episode: starts with a look-around.
  void reset(std::uint64_t episodeSeed);
  /// True when no macro is running and nothing is queued: the policy must choose (or, with an
  /// empty map, call explore()).
  bool idle() const { return phase_ == Phase::Idle; }
  Phase phase() const { return phase_; }
  /// Starts a macro towards a known object. False (and stays idle) if the map does not know it.
  bool startMacro(std::uint32_t objectId, const map::TopologicalMap& map);
  /// No object known yet: walk to find some.
  void explore();
  /// Walks `path` (map frame, from map::ExploredGrid::pathToFrontier) to a frontier of the
  /// explored floor, then looks around; a blocked walk (maxBumps consecutive bumps) or one of
  /// macroTimeout steps ends early. Its goal joins triedFrontiers(). No FOUND: it is no macro.
  void exploreTo(std::vector<Vec2> path);
  /// Commands `actions` (turns and forward steps, from retraceActions) in order, then looks
  /// around. No FOUND: it is no macro.
  void retrace(std::vector<Action> actions);
  /// The frontier walk's remaining cells (map frame); empty outside a walk.
  std::vector<Vec2> walkAhead() const;
  /// Frontier goals walked to this episode (not to be chosen again).
  const std::vector<Vec2>& triedFrontiers() const { return triedFrontiers_; }
  /// The walk from `from` to the nearest frontier goal of `g` not tried yet
  /// (ExploredGrid::pathToFrontier), empty if none; with retryTriedWhenStuck and none left,
  /// the tried goals are forgotten (counted in triedResets) and the search runs again.
  std::vector<Vec2> frontierPath(const map::ExploredGrid& g, const Vec2& from);
  int triedResets() const { return triedResets_; }
  /// The next elementary action. After a FOUND the controller is idle, or looks around first
  /// if it arrived.
  ControlStep next(const ControlInput& in);
  /// Forward steps not commanded this episode because the depth showed them blocked.
  int depthStops() const { return depthStops_; }
  const NearObstacles& nearObstacles() const { return near_; }

  std::uint32_t macroTarget() const { return target_; }
  int macroSteps() const { return macroSteps_; }
  /// The backbone path of the current route (node indices), for display.
  const std::vector<int>& route() const { return path_; }

 private:
  /// The current phase's step (next() without the time-out and the depth stop).
  ControlStep phaseStep(const ControlInput& in);
  /// The previous forward step bumped, or was withheld as blocked (depthStop).
  bool bumpedLast(const ControlInput& in) const;
  ControlStep routeStep(const ControlInput& in);
  /// Records the distance to the goal; true once it has not shrunk by 0.1 m for stallWindow
  /// steps.
  bool progressStalled(double d);
  ControlStep searchStep(const ControlInput& in);
  ControlStep homeStep(const ControlInput& in, const perception::ObjectObservation& seen);
  ControlStep homeBlind(const ControlInput& in);
  ControlStep recoverStep(const ControlInput& in);
  ControlStep exploreStep(const ControlInput& in);
  ControlStep frontierStep(const ControlInput& in);
  /// Ends an exploration walk with a look-around (its first turn returned).
  ControlStep endWalk(bool frontier);  ///< `frontier`: the walk had a frontier goal
  /// retryBlindWalks, blockedWalkRetries: the last goal is untried again unless it was given
  /// back `times` times already (false then).
  bool forgiveLastWalk(int times);
  ControlStep found(FoundCause cause, const char* reason);
  ControlStep stall(const ControlInput& in, const char* reason);
  bool plan(const ControlInput& in);
  const perception::ObjectObservation* targetInView(const ControlInput& in) const;
  ControlStep face(double bearing, double toleranceRad) const;

  ControllerConfig config_;
  RandomStream rng_;
  Phase phase_ = Phase::Idle;
  Phase resume_ = Phase::Idle;  ///< after a recovery
  std::uint32_t target_ = 0;
  std::vector<int> path_;
  std::size_t waypoint_ = 0;
  int goalNode_ = -1;
  int goalsTried_ = 0;  ///< goal nodes searched in vain this macro
  std::vector<int> triedGoals_;
  int counter_ = 0;    ///< steps left in a look-around, search, recovery or walk leg
  int turnsLeft_ = 0;  ///< exploration: turns before the walk leg
  int macroSteps_ = 0;
  int recoveries_ = 0;
  int bumps_ = 0;
  int lostSteps_ = 0;
  int recoverDir_ = 1;     ///< +1 left, -1 right
  int sinceProgress_ = 0;  ///< steps since the waypoint came closer
  double bestDistance_ = 0.0;
  bool homed_ = false;                 ///< the target has been in view this macro
  Vec2 homeGoal_;                      ///< where the target was last seen, map frame
  double lastDistance_ = 0.0;          ///< to the waypoint or target, the previous step
  Action lastAction_ = Action::Found;  ///< what the previous next() commanded
  NearObstacles near_;
  bool withheld_ = false;  ///< lastAction_ is a forward step the depth stop withheld
  int disarmed_ = 0;       ///< clean forward steps still to go before the depth stop acts again
  int depthStops_ = 0;
  std::vector<Vec2> walk_;  ///< frontier walk waypoints; empty: a random walk
  std::vector<Vec2> triedFrontiers_;
  int triedResets_ = 0;
  std::vector<std::pair<Vec2, int>> forgiven_;  ///< goals given back, and how often
  bool checkLook_ = false;                      ///< the look-around closes a frontier walk
  bool lookWrote_ = false;                      ///< ... and some of its views were written
  std::vector<Action> script_;                  ///< a retrace's actions
  std::size_t scriptNext_ = 0;
};

/// Bearing (radians, positive = to the left) of a map-frame point seen from `pose`.
double bearingTo(const Pose2& pose, const Vec2& point);
/// Bearing and horizontal distance of a camera-frame point (x right, z forward).
double cameraBearing(const double point[3]);
double cameraDistance(const double point[3]);

}  // namespace toponav::control

template <>
struct toponav::EnumNames<toponav::control::FoundCause> {
  static constexpr std::array<std::pair<toponav::control::FoundCause, const char*>, 2> table{
      {{toponav::control::FoundCause::Arrived, "arrived"},
       {toponav::control::FoundCause::GaveUp, "gave_up"}}};
};
template <>
struct toponav::EnumNames<toponav::control::Phase> {
  static constexpr std::array<std::pair<toponav::control::Phase, const char*>, 8> table{
      {{toponav::control::Phase::Idle, "idle"},
       {toponav::control::Phase::LookAround, "look-around"},
       {toponav::control::Phase::Explore, "explore"},
       {toponav::control::Phase::Route, "route"},
       {toponav::control::Phase::Search, "search"},
       {toponav::control::Phase::Home, "home"},
       {toponav::control::Phase::Recover, "recover"},
       {toponav::control::Phase::Retrace, "retrace"}}};
};
