// replayCheck lives apart from the recording's reader and writer, which read and write files
// only: the reader is fuzzed without linking the simulator and the agent's stack.
#include <algorithm>
#include <iomanip>
#include <sstream>

#include "core/session/recording.h"

namespace toponav::session {

ReplayReport replayCheck(const Recording& rec,
                         const std::function<void(int episode, int step)>& progress) {
  ReplayReport rep;
  LoadedSession ls;
  ls.session = rec.session;
  ls.file = rec.sessionFile;
  SessionRun run(ls);
  std::size_t i = 0;
  while (i < rec.steps.size()) {
    const int episode = rec.steps[i].episode;
    run.beginEpisode(episode);
    ++rep.episodes;
    std::uint64_t previous = 0;
    for (; i < rec.steps.size() && rec.steps[i].episode == episode; ++i) {
      const StepRecord& want = rec.steps[i];
      while (run.last().step < want.step && run.step()) {
      }
      const StepRecord& got = run.last();
      // The recorded row must also hash to its own hash: an edited row is a divergence too.
      const bool intact = chainHash(want.step == 0 ? 0 : previous, want) == want.hash;
      previous = want.hash;
      if (got.step != want.step || got.hash != want.hash || !intact) {
        std::ostringstream s;
        s << std::setprecision(6) << "episode " << episode << ", step " << want.step
          << ": recorded true (" << want.truth.x() << ", " << want.truth.z() << ", "
          << rad2deg(want.truth.yaw()) << "°) est (" << want.estimate.x() << ", "
          << want.estimate.z() << ")";
        if (got.step != want.step)
          s << "; the replay ended at step " << got.step;
        else if (!intact)
          s << "; the recorded row does not match its own hash (edited after recording)";
        else
          s << "; replayed true (" << got.truth.x() << ", " << got.truth.z() << ", "
            << rad2deg(got.truth.yaw()) << "°) est (" << got.estimate.x() << ", "
            << got.estimate.z() << ")";
        rep.identical = false;
        rep.divergence = s.str();
        return rep;
      }
      ++rep.steps;
      if (progress) progress(episode, want.step);
    }
    const auto ended = std::find(rec.endedEpisodes.begin(), rec.endedEpisodes.end(), episode);
    if (ended == rec.endedEpisodes.end()) continue;  // a run stopped mid-episode: steps suffice
    const int lastRecorded = rec.steps[i - 1].step;
    while (run.step()) {
    }
    std::ostringstream s;
    if (run.last().step != lastRecorded) {
      s << "episode " << episode << ": the recording ends at step " << lastRecorded
        << ", the episode ran to step " << run.last().step << " (steps missing from the recording)";
    } else {
      const Json& want =
          rec.episodeRecords[static_cast<std::size_t>(ended - rec.endedEpisodes.begin())];
      const Json got = toJson(run.runner().record());
      for (auto it = got.begin(); it != got.end(); ++it) {
        // Wall time differs on every run; a field an older recorder did not write is skipped.
        if (it.key().find("Seconds") != std::string::npos || !want.contains(it.key())) continue;
        if (want[it.key()] != it.value()) {
          s << "episode " << episode << ": final record field " << it.key() << " recorded "
            << want[it.key()].dump() << ", replayed " << it.value().dump();
          break;
        }
      }
    }
    if (!s.str().empty()) {
      rep.identical = false;
      rep.divergence = s.str();
      return rep;
    }
  }
  for (int e : rec.endedEpisodes)
    if (std::none_of(rec.steps.begin(), rec.steps.end(),
                     [&](const StepRecord& r) { return r.episode == e; })) {
      rep.identical = false;
      rep.divergence = "episode " + std::to_string(e) + " ended but has no recorded step";
      return rep;
    }
  return rep;
}

}  // namespace toponav::session
