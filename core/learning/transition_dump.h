#pragma once
// A training run's macro transitions on disk (toponav train with trainer.dumpTransitions), for
// retraining without rendering (offline_lab.h). Binary, little-endian: a magic line, a JSON
// header (the caller's: task, network, trainer config), then records — 'P' a patch the first
// time it is used (key, side, RGB), 'T' a transition (its states refer to patches by key) with
// what the evaluator knew of the macro (the task's target ids, the FOUND's cause and distance
// to every target), and 'E' with the record count, so a truncated file is told from a whole one.
// Reading restores the patch sharing of the live run, so a retrain does the same work.

#include <cstdint>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "core/common/json_util.h"
#include "core/learning/replay_buffer.h"

namespace toponav::learning {

/// What the learner does not see but the offline lab scores and relabels with.
struct TransitionMeta {
  int episode = 0;                       ///< 0-based training episode
  int macro = 0;                         ///< index in the episode
  int progressIndex = 0;                 ///< g_t's active entry at the decision
  std::vector<std::uint32_t> targetIds;  ///< the task's targets in order (map object ids)
  std::string cause;                     ///< "arrived", "gave_up", "" (cut off by the budget)
  std::vector<double> targetDistances;   ///< metres at the FOUND, per target (empty: none)
  std::vector<double> losses;            ///< of the learner updates made right after it (live run)
};

struct DumpedTransition {
  Transition t;
  TransitionMeta meta;
};

struct TransitionDump {
  Json header;
  std::vector<DumpedTransition> records;
};

class TransitionDumpWriter {
 public:
  /// Creates (truncates) `path`; LoadError if it cannot.
  TransitionDumpWriter(const std::string& path, const Json& header);
  ~TransitionDumpWriter();
  void add(const Transition& t, const TransitionMeta& meta);
  /// Writes the end record and closes; LoadError if anything failed to write.
  void close();
  std::size_t count() const { return count_; }

 private:
  void writeState(const DecisionState& s);
  std::string path_;
  std::ofstream out_;
  /// Patch key in this process → key in the file (1, 2, … in order of first use), so the
  /// bytes depend only on the content: a reloaded dump written again is identical.
  std::map<std::uint64_t, std::uint64_t> fileKey_;
  std::size_t count_ = 0;
  bool closed_ = false;
};

/// Reads a whole dump. LoadError naming the file, the record and the byte offset for a bad
/// magic, a truncated file, sizes out of bounds or a patch used before it was defined.
/// `partial`: a dump still being written (or cut) gives its complete records instead of a
/// "truncated" error (other damage is still an error).
TransitionDump readTransitionDump(const std::string& path, bool partial = false);

}  // namespace toponav::learning
