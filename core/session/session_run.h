#pragma once
// Runs a session: loads its scene into a simulator, builds the episode runner and the policy,
// plays the session's tuning events at their steps, and describes every elementary step as a
// StepRecord with a running hash. The same session gives the same records on every run
// (DESIGN.md convention 8); replay compares the hashes.

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>

#include "core/common/pose2.h"
#include "core/control/candidates.h"
#include "core/control/policy.h"
#include "core/experiment/episode_runner.h"
#include "core/session/session.h"
#include "core/sim/simulator.h"

namespace toponav::session {

/// One elementary step (step 0: the episode's start) as a recording keeps it.
struct StepRecord {
  int episode = 0;                     ///< 0-based index into the session's episodes
  int step = 0;                        ///< elementary steps so far
  char action = '-';                   ///< commanded action (actionChar; '-' at the start)
  Pose2 truth, estimate;               ///< start-aligned (map) frame
  std::array<double, 9> covariance{};  ///< (x, z, ψ), row-major; m², m·rad, rad²
  bool measured = false;               ///< Kabsch produced a measurement
  bool accepted = false;               ///< ... and the gate let it in
  int matches = 0;                     ///< re-found anchors used by Kabsch
  std::string found;                   ///< "arrived" or "gave_up" on a FOUND, else empty
  std::uint32_t macroTarget = 0;       ///< object the running macro homes on (0: none)
  int progress = 0;                    ///< targets reached so far
  int mapNodes = 0;                    ///< backbone nodes
  int mapObjects = 0;                  ///< object nodes
  std::string newObjects;              ///< ids of objects the map gained this step, "12 40"
  bool collided = false;
  // Derived from the fields above and the measurement (not hashed): NaN where undefined.
  double nees = std::numeric_limits<double>::quiet_NaN();  ///< true error vs covariance
  double nis = std::numeric_limits<double>::quiet_NaN();   ///< the measurement's innovation
  bool recovered = false;                                  ///< Full-Plus re-initialised here
  std::uint64_t hash = 0;  ///< running hash of the episode up to and including this step
};

/// The hash of `r` chained onto `previous` (FNV-1a over action, poses, progress, FOUND, map).
std::uint64_t chainHash(std::uint64_t previous, const StepRecord& r);

/// "oracle", "random" or a checkpoint path (already resolved), for `runner`'s task.
std::unique_ptr<control::Policy> makePolicy(const std::string& policy,
                                            experiment::EpisodeRunner& runner,
                                            const control::CandidateConfig& candidates = {});

class SessionRun {
 public:
  /// Loads the scene and the policy (LoadError on a bad scene or checkpoint).
  explicit SessionRun(const LoadedSession& s);
  ~SessionRun();

  const Session& session() const { return session_; }
  const std::string& file() const { return file_; }
  /// Starts episode `index` (seed = session seed + index) with the initial tuning.
  void beginEpisode(int index);
  /// One elementary step; false once the episode has ended. Tuning events due at the new step
  /// are applied first.
  bool step();
  bool finished() const { return runner_->finished(); }
  /// The latest step (the start after beginEpisode).
  const StepRecord& last() const { return last_; }
  std::uint64_t episodeSeed() const { return session_.seed + std::uint64_t(episode_); }

  /// A live change from the next step on, appended to the session's tuning events (a later
  /// event of this episode at or after that step is dropped: the run has branched).
  void setTuning(const experiment::LiveTuning& t);
  const experiment::LiveTuning& tuning() const { return tuning_; }

  sim::Simulator& simulator() { return *sim_; }
  const sim::Simulator& simulator() const { return *sim_; }
  const experiment::EpisodeRunner& runner() const { return *runner_; }

 private:
  void describeStep();

  Session session_;
  std::string file_;
  std::unique_ptr<sim::Simulator> sim_;
  std::unique_ptr<experiment::EpisodeRunner> runner_;
  std::unique_ptr<control::Policy> policy_;
  experiment::LiveTuning tuning_;
  StepRecord last_;
  std::size_t knownObjects_ = 0;
  int episode_ = 0;
};

}  // namespace toponav::session
