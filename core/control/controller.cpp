#include "core/control/controller.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/check.h"
#include "core/map/explored_grid.h"

namespace toponav::control {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

double dist(const Vec2& a, const Vec2& b) { return std::hypot(a.x - b.x, a.z - b.z); }
Vec2 ground(const map::Vec3& p) { return {p.x, p.z}; }

// The first of waypoints k..n-1 not yet passed. A waypoint is passed once within `reach` of it
// (the last one within `lastReach`), or once nearer the next one than it is, so a point a step
// overshot is not turned back for.
template <class At>
std::size_t nextWaypoint(const Vec2& pos, std::size_t k, std::size_t n, At at, double reach,
                         double lastReach) {
  for (; k < n; ++k) {
    const bool last = k + 1 == n;
    const bool reached = dist(pos, at(k)) < (last ? lastReach : reach);
    const bool passed = !last && dist(pos, at(k + 1)) < dist(at(k), at(k + 1));
    if (!reached && !passed) break;
  }
  return k;
}
}  // namespace

double bearingTo(const Pose2& pose, const Vec2& point) {
  const Vec2 local = pose.inverseTransform(point);  // forward is -z, right is +x
  return std::atan2(-local.x, -local.z);
}
double cameraBearing(const double p[3]) { return std::atan2(-p[0], p[2]); }
double cameraDistance(const double p[3]) { return std::hypot(p[0], p[2]); }

Controller::Controller(const ControllerConfig& config) : config_(config) {}

void Controller::reset(std::uint64_t episodeSeed) {
  rng_ = RandomStream(episodeSeed, "controller");
  phase_ = Phase::LookAround;
  counter_ = config_.lookAroundTurns;
  target_ = 0;
  path_.clear();
  macroSteps_ = 0;
  lastAction_ = Action::Found;
  near_.clear();
  withheld_ = false;
  disarmed_ = 0;
  depthStops_ = 0;
  walk_.clear();
  triedFrontiers_.clear();
  triedResets_ = 0;
  forgiven_.clear();
  checkLook_ = lookWrote_ = false;
  script_.clear();
  scriptNext_ = 0;
}

bool Controller::startMacro(std::uint32_t objectId, const map::TopologicalMap& map) {
  if (!map.knows(objectId)) return false;
  target_ = objectId;
  phase_ = Phase::Route;
  path_.clear();
  goalNode_ = -1;
  goalsTried_ = 0;
  triedGoals_.clear();
  macroSteps_ = 0;
  recoveries_ = 0;
  bumps_ = 0;
  lostSteps_ = 0;
  homed_ = false;
  return true;
}

void Controller::explore() {
  phase_ = Phase::Explore;
  walk_.clear();
  turnsLeft_ = static_cast<int>(rng_.index(static_cast<std::uint64_t>(config_.lookAroundTurns)));
  counter_ = config_.exploreSteps;
}

void Controller::retrace(std::vector<Action> actions) {
  for (Action a : actions) TOPONAV_ASSERT(a != Action::Found);
  phase_ = Phase::Retrace;
  walk_.clear();
  script_ = std::move(actions);
  scriptNext_ = 0;
}

ControlStep Controller::face(double bearing, double tol) const {
  if (bearing > tol) return {Action::TurnLeft};
  if (bearing < -tol) return {Action::TurnRight};
  return {Action::MoveForward};
}

const perception::ObjectObservation* Controller::targetInView(const ControlInput& in) const {
  if (!in.objects) return nullptr;
  for (const auto& o : *in.objects)
    if (o.id == target_ && o.hasPoint) return &o;
  return nullptr;
}

ControlStep Controller::found(FoundCause cause, const char* reason) {
  path_.clear();
  if (cause == FoundCause::Arrived) {
    phase_ = Phase::LookAround;
    counter_ = config_.lookAroundTurns;
  } else {
    phase_ = Phase::Idle;
  }
  return {Action::Found, cause, reason};
}

ControlStep Controller::stall(const ControlInput& in, const char* reason) {
  if (++recoveries_ > config_.maxRecoveries) return found(FoundCause::GaveUp, reason);
  resume_ = phase_ == Phase::Home ? Phase::Home : Phase::Route;
  phase_ = Phase::Recover;
  counter_ = config_.recoverTurns + config_.recoverSteps;
  recoverDir_ = rng_.uniform() < 0.5 ? 1 : -1;
  if (config_.depthStop) {
    // Away from the side the depth showed more of, within a metre (a tie keeps the draw).
    const int left = near_.countSide(true, 1.0), right = near_.countSide(false, 1.0);
    if (left != right) recoverDir_ = left < right ? 1 : -1;
  }
  bumps_ = 0;
  path_.clear();
  return recoverStep(in);
}

bool Controller::plan(const ControlInput& in) {
  const map::TopologicalMap& m = *in.map;
  const map::ObjectNode* o = m.object(target_);
  const int start = m.currentNode();
  if (!o || start < 0 || o->seenFrom.empty()) return false;
  const std::vector<double> d = m.distancesFrom(start);
  // The graph-nearest node that saw the object from within homing range; else the node that
  // saw it from closest.
  int best = -1, closest = -1;
  double bestCost = kInf, closestDist = kInf;
  for (int n : o->seenFrom) {
    if (!std::isfinite(d[static_cast<std::size_t>(n)])) continue;
    if (std::find(triedGoals_.begin(), triedGoals_.end(), n) != triedGoals_.end()) continue;
    const double dObj = dist(m.node(n).pose.position(), ground(o->position));
    if (dObj <= config_.homingRange && d[static_cast<std::size_t>(n)] < bestCost) {
      best = n;
      bestCost = d[static_cast<std::size_t>(n)];
    }
    if (dObj < closestDist) {
      closest = n;
      closestDist = dObj;
    }
  }
  goalNode_ = best >= 0 ? best : closest;
  if (goalNode_ < 0) return false;
  path_ = m.shortestPath(start, goalNode_);
  waypoint_ = 0;
  sinceProgress_ = 0;
  bestDistance_ = kInf;
  return !path_.empty();
}

ControlStep Controller::next(const ControlInput& in) {
  TOPONAV_ASSERT(in.map && in.observation);
  const bool inMacro = phase_ == Phase::Route || phase_ == Phase::Search || phase_ == Phase::Home ||
                       phase_ == Phase::Recover;
  if (config_.depthStop) {
    // What the last command did: a bumped step moved nothing (nor did a FOUND).
    const bool bumped = lastAction_ == Action::MoveForward && in.observation->collided;
    if (lastAction_ != Action::Found && !bumped) near_.moved(in.actions.motion(lastAction_));
    if (lastAction_ == Action::MoveForward && !bumped && disarmed_ > 0) --disarmed_;
    near_.add(*in.observation, in.actions, config_.stopHeightMin, config_.stopMemory);
  }
  ControlStep s;
  if (inMacro && ++macroSteps_ > config_.macroTimeout) {
    s = found(FoundCause::GaveUp, "timeout");
  } else {
    s = phaseStep(in);
    // A withheld step is answered at once, as a bump would be the step after. A retrace is a
    // script to undo; maxBumps + 1 answers end any phase's forward steps but a recovery's.
    const auto stop = [&] {
      return config_.depthStop && disarmed_ == 0 && phase_ != Phase::Retrace &&
             s.action == Action::MoveForward;
    };
    if (stop() && near_.blocksStep(in.actions)) {
      for (int k = 0; stop() && k <= config_.maxBumps; ++k) {
        ++depthStops_;
        lastAction_ = Action::MoveForward;
        withheld_ = true;
        s = phaseStep(in);
      }
      if (phase_ == Phase::Recover) disarmed_ = config_.stopRearm;
    }
    withheld_ = false;
  }
  lastAction_ = s.action;
  return s;
}

bool Controller::bumpedLast(const ControlInput& in) const {
  return lastAction_ == Action::MoveForward && (in.observation->collided || withheld_);
}

ControlStep Controller::phaseStep(const ControlInput& in) {
  ControlStep s;
  const auto* inView =
      phase_ == Phase::Route || phase_ == Phase::Search ? targetInView(in) : nullptr;
  if (inView) {
    if (phase_ == Phase::Search || cameraDistance(inView->point) <= config_.homingRange) {
      phase_ = Phase::Home;
      sinceProgress_ = 0;
      bestDistance_ = kInf;
    }
  }
  switch (phase_) {
    case Phase::Idle:
      TOPONAV_ASSERT_MSG(false, "Controller::next while idle: start a macro or explore");
      break;
    case Phase::LookAround:
      lookWrote_ = lookWrote_ || in.mapWritten;
      if (--counter_ <= 0) {
        phase_ = Phase::Idle;
        if (checkLook_ && !lookWrote_) forgiveLastWalk(1);
        checkLook_ = false;
      }
      s = {Action::TurnLeft};
      break;
    case Phase::Explore:
      s = exploreStep(in);
      break;
    case Phase::Route:
      s = routeStep(in);
      break;
    case Phase::Search:
      s = searchStep(in);
      break;
    case Phase::Home: {
      const auto* seen = targetInView(in);
      if (seen) {
        s = homeStep(in, *seen);
      } else if (++lostSteps_ > config_.lostPatience) {
        phase_ = Phase::Route;  // lost it: route again from here
        path_.clear();
        lostSteps_ = 0;
        s = routeStep(in);
      } else {
        s = homeBlind(in);
      }
      break;
    }
    case Phase::Recover:
      s = recoverStep(in);
      break;
    case Phase::Retrace:
      s = scriptNext_ < script_.size() ? ControlStep{script_[scriptNext_++]} : endWalk(false);
      break;
  }
  return s;
}

ControlStep Controller::routeStep(const ControlInput& in) {
  if (path_.empty() && !plan(in)) return found(FoundCause::GaveUp, "no route");
  const map::TopologicalMap& m = *in.map;
  const Vec2 pos = in.estimate.position();
  auto at = [&](std::size_t k) { return m.node(path_[k]).pose.position(); };
  const std::size_t next = nextWaypoint(pos, waypoint_, path_.size(), at, config_.waypointReached,
                                        config_.waypointReached);
  if (next != waypoint_) {
    waypoint_ = next;
    sinceProgress_ = 0;
    bestDistance_ = kInf;
  }
  if (waypoint_ >= path_.size()) {
    phase_ = Phase::Search;
    counter_ = config_.lookAroundTurns;
    return searchStep(in);
  }
  const double d = dist(pos, at(waypoint_));
  const bool bumped = bumpedLast(in);
  if (bumped && d > lastDistance_ - 0.05) {
    if (++bumps_ >= config_.maxBumps) return stall(in, "blocked");
  } else if (lastAction_ == Action::MoveForward) {
    bumps_ = 0;
  }
  if (progressStalled(d)) return stall(in, "stalled");
  return face(bearingTo(in.estimate, at(waypoint_)), deg2rad(config_.faceToleranceDeg));
}

bool Controller::progressStalled(double d) {
  lastDistance_ = d;
  if (d < bestDistance_ - 0.1) {
    bestDistance_ = d;
    sinceProgress_ = 0;
    return false;
  }
  return ++sinceProgress_ > config_.stallWindow;
}

ControlStep Controller::searchStep(const ControlInput& in) {
  if (counter_-- > 0) return {Action::TurnLeft};
  // Not here: another node that saw it, unless enough were tried.
  triedGoals_.push_back(goalNode_);
  if (++goalsTried_ >= config_.maxGoals || !plan(in))
    return found(FoundCause::GaveUp, "not in view at the goal");
  phase_ = Phase::Route;
  return routeStep(in);
}

ControlStep Controller::homeStep(const ControlInput& in,
                                 const perception::ObjectObservation& seen) {
  homed_ = true;
  lostSteps_ = 0;
  const double d = cameraDistance(seen.point);
  const double b = cameraBearing(seen.point);
  homeGoal_ = in.estimate.transform({seen.point[0], -seen.point[2]});  // local: right, -forward
  const double tol = deg2rad(config_.homingToleranceDeg);
  if (d <= config_.arriveDistance) return found(FoundCause::Arrived, "arrived");
  const bool bumped = bumpedLast(in);
  if (bumped) {
    // Touching it, centred: as close as the body allows.
    if (std::fabs(b) <= tol && d <= config_.contactDistance)
      return found(FoundCause::Arrived, "arrived (contact)");
    if (d > lastDistance_ - 0.05 && ++bumps_ >= config_.maxBumps) return stall(in, "blocked");
  } else if (lastAction_ == Action::MoveForward) {
    bumps_ = 0;
  }
  if (progressStalled(d)) return stall(in, "stalled homing");
  return face(b, tol);
}

ControlStep Controller::homeBlind(const ControlInput& in) {
  const double d = dist(in.estimate.position(), homeGoal_);
  if (d <= config_.arriveDistance) {
    // Where it was, and not in view: look round for it.
    phase_ = Phase::Search;
    counter_ = config_.lookAroundTurns;
    return searchStep(in);
  }
  // Consecutive bumps only, as on a route and in seen homing: a clean forward step resets them.
  if (lastAction_ == Action::MoveForward) bumps_ = bumpedLast(in) ? bumps_ + 1 : 0;
  if (bumps_ >= config_.maxBumps) return stall(in, "blocked homing");
  return face(bearingTo(in.estimate, homeGoal_), deg2rad(config_.homingToleranceDeg));
}

ControlStep Controller::recoverStep(const ControlInput& in) {
  (void)in;
  const int left = counter_--;
  if (counter_ <= 0) {
    phase_ = resume_ == Phase::Home ? Phase::Home : Phase::Route;
    path_.clear();
    sinceProgress_ = 0;
    bestDistance_ = kInf;
  }
  if (left > config_.recoverSteps) return {recoverDir_ > 0 ? Action::TurnLeft : Action::TurnRight};
  return {Action::MoveForward};
}

std::vector<Vec2> Controller::frontierPath(const map::ExploredGrid& g, const Vec2& from) {
  std::vector<Vec2> path = g.pathToFrontier(from, triedFrontiers_);
  if (!path.empty() || !config_.retryTriedWhenStuck || triedFrontiers_.empty()) return path;
  triedFrontiers_.clear();
  forgiven_.clear();
  ++triedResets_;
  return g.pathToFrontier(from, triedFrontiers_);
}

void Controller::exploreTo(std::vector<Vec2> path) {
  TOPONAV_ASSERT(!path.empty());
  triedFrontiers_.push_back(path.back());
  // Every cell but the start's: skipping cells would cut corners through cells never seen.
  walk_.assign(path.begin() + 1, path.end());
  if (walk_.empty()) walk_.push_back(path.back());
  phase_ = Phase::Explore;
  waypoint_ = 0;
  counter_ = config_.macroTimeout;
  bumps_ = 0;
}

std::vector<Vec2> Controller::walkAhead() const {
  if (phase_ != Phase::Explore || waypoint_ >= walk_.size()) return {};
  return {walk_.begin() + static_cast<std::ptrdiff_t>(waypoint_), walk_.end()};
}

ControlStep Controller::endWalk(bool frontier) {
  walk_.clear();
  phase_ = Phase::LookAround;
  counter_ = config_.lookAroundTurns - 1;
  if (counter_ <= 0) phase_ = Phase::Idle;
  // The views that count start with this turn's, which the next call sees.
  checkLook_ = frontier && config_.retryBlindWalks && phase_ == Phase::LookAround;
  lookWrote_ = false;
  return {Action::TurnLeft};
}

bool Controller::forgiveLastWalk(int times) {
  if (times <= 0 || triedFrontiers_.empty()) return false;
  const Vec2 goal = triedFrontiers_.back();
  auto it = std::find_if(forgiven_.begin(), forgiven_.end(),
                         [&](const auto& f) { return f.first.x == goal.x && f.first.z == goal.z; });
  if (it == forgiven_.end()) it = forgiven_.insert(forgiven_.end(), {goal, 0});
  if (it->second >= times) return false;
  ++it->second;
  triedFrontiers_.pop_back();
  return true;
}

ControlStep Controller::frontierStep(const ControlInput& in) {
  if (lastAction_ == Action::MoveForward) bumps_ = bumpedLast(in) ? bumps_ + 1 : 0;
  if (--counter_ <= 0) return endWalk(true);
  if (bumps_ >= config_.maxBumps) {
    // Short of the goal: given back, its look-around is not judged again (it has no goal now).
    if (waypoint_ + 1 < walk_.size() && forgiveLastWalk(config_.blockedWalkRetries))
      return endWalk(false);
    return endWalk(true);
  }
  // The walk's last cell counts as reached within twice the reach: it is a frontier, not a node.
  waypoint_ = nextWaypoint(
      in.estimate.position(), waypoint_, walk_.size(), [&](std::size_t k) { return walk_[k]; },
      config_.waypointReached, 2 * config_.waypointReached);
  if (waypoint_ == walk_.size()) return endWalk(true);
  return face(bearingTo(in.estimate, walk_[waypoint_]), deg2rad(config_.faceToleranceDeg));
}

ControlStep Controller::exploreStep(const ControlInput& in) {
  if (!walk_.empty()) return frontierStep(in);
  if (turnsLeft_ > 0) {
    --turnsLeft_;
    return {Action::TurnLeft};
  }
  const bool bumped = bumpedLast(in);
  if (counter_-- > 0 && !bumped) return {Action::MoveForward};
  return endWalk(false);
}

}  // namespace toponav::control
