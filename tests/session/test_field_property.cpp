// Every numeric field of a session, set to 0, -1, a huge value and 2^32 + 5 one at a time: the
// load is a LoadError naming that field, or the session runs normally (an episode, and for the
// training fields a training episode) in a child process within a time bound. No value may
// abort, crash or hang (issue: hardening).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <set>
#include <thread>

#include "core/assets/furniture_catalog.h"
#include "core/experiment/noise_search.h"
#include "core/experiment/trainer.h"
#include "core/session/session_run.h"
#include "tests/integration/two_rooms_home.h"
#include "tests/session/field_pointer.h"
#include "tests/temp_dir.h"

using namespace toponav;
using namespace toponav::session;
using toponav::test::pointerOf;
namespace fs = std::filesystem;

namespace {

bool haveCatalog() { return !assets::FurnitureCatalog().entries().empty(); }

Session base(const fs::path& dir) {
  Session s;
  s.sim.scene = (dir / "Home.xml").string();
  s.sim.render.width = s.sim.render.height = 32;
  s.runner.stepBudget = 40;
  s.training.episodes = 1;
  s.training.evalEpisodes = 1;
  s.policy = "oracle";
  s.seed = 5;
  return s;
}

enum class Outcome { Ran, Refused, Crashed, Hung, OtherError };

/// Runs the session's first episode (and one training episode) in a child process; `maxRssMiB`
/// gets the child's peak resident memory (up to its kill, if it ran past `limit`).
Outcome runInChild(const LoadedSession& ls, bool train, std::chrono::seconds limit,
                   long* maxRssMiB = nullptr) {
  const pid_t pid = fork();
  if (pid == 0) {
    try {
      SessionRun run(ls);
      run.beginEpisode(0);
      while (run.step()) {
      }
      if (train) {
        sim::Simulator s(ls.session.sim);
        experiment::EpisodeRunner runner(s, ls.session.runner);
        experiment::Trainer trainer(runner, ls.session.training, learning::CheckpointInfo{});
        trainer.trainEpisode(0);
      }
      _exit(0);
    } catch (const LoadError&) {
      _exit(3);
    } catch (...) {
      _exit(4);
    }
  }
  const auto start = std::chrono::steady_clock::now();
  int status = 0;
  rusage ru{};
  while (wait4(pid, &status, WNOHANG, &ru) == 0) {
    if (std::chrono::steady_clock::now() - start > limit) {
      kill(pid, SIGKILL);
      wait4(pid, &status, 0, &ru);
      if (maxRssMiB) *maxRssMiB = ru.ru_maxrss / 1024;
      return Outcome::Hung;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (maxRssMiB) *maxRssMiB = ru.ru_maxrss / 1024;
  if (!WIFEXITED(status)) return Outcome::Crashed;
  switch (WEXITSTATUS(status)) {
    case 0:
      return Outcome::Ran;
    case 3:
      return Outcome::Refused;
    default:
      return Outcome::OtherError;
  }
}

}  // namespace

TEST(FieldProperty, EveryNumericSessionFieldDeclaresARange) {
  // Seeds take any value; everything else a session holds is a setting with a valid range.
  const std::set<std::string> free = {"seed", "training.dqn.seed", "training.evalSeed"};
  for (const NumericField& f : numericFields(Session{}))
    if (!free.count(f.path)) {
      EXPECT_TRUE(f.declared) << f.path << " has no declared Range";
    }
}

TEST(FieldProperty, BadValuesAreRefusedByNameOrRunNormally) {
  if (!haveCatalog()) GTEST_SKIP() << "furniture catalogs missing: run scripts/setup.sh";
  const fs::path dir = test::freshTempDir("field_property");
  test::writeTwoRoomsHome(dir, false);
  const Session s = base(dir);
  const std::string file = (dir / "s.json").string();
  const Json good = sessionToJson(s);
  ASSERT_NO_THROW(parseSession(good.dump(), file));

  const std::vector<Json> values = {Json(0), Json(-1), Json(1e300), Json(4294967301LL)};
  int refused = 0, ran = 0;
  for (const NumericField& f : numericFields(s)) {
    if (!good.contains(pointerOf(f.path))) continue;  // an empty vector
    for (const Json& v : values) {
      Json j = good;
      j[pointerOf(f.path)] = v;
      const std::string what = f.path + " = " + v.dump();
      LoadedSession ls;
      try {
        ls = parseSession(j.dump(), file);
      } catch (const LoadError& e) {
        ++refused;
        std::string at = f.path;
        if (at.size() > 2 && at.substr(at.size() - 2) == "[]") at.replace(at.size() - 2, 2, "[0]");
        EXPECT_EQ(e.file(), file) << what;
        EXPECT_NE(std::string(e.what()).find(at), std::string::npos) << what << ": " << e.what();
        continue;
      }
      const bool train = f.path.rfind("training.", 0) == 0;
      const Outcome o = runInChild(ls, train, std::chrono::seconds(60));
      EXPECT_TRUE(o == Outcome::Ran || o == Outcome::Refused)
          << what << " was accepted and then "
          << (o == Outcome::Crashed ? "crashed"
              : o == Outcome::Hung  ? "hung"
                                    : "threw something other than a LoadError");
      ++ran;
    }
  }
  EXPECT_GT(refused, 0);
  EXPECT_GT(ran, 0);
  std::cout << refused << " values refused at load, " << ran << " accepted and run\n";
}

TEST(FieldProperty, NanOrInfinityInATunedValueIsRefused) {
  // NaN cannot be written in JSON; a tuning search or a panel sets it in code.
  for (const std::string& path : experiment::tunablePaths()) {
    for (double bad : {std::nan(""), HUGE_VAL, -1e300}) {
      try {
        experiment::withTuningValue(experiment::LiveTuning{}, path, bad);
        ADD_FAILURE() << path << " = " << bad << " was accepted";
      } catch (const LoadError& e) {
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      }
    }
  }
}

// The 1 GB bound (issue: hardening): every numeric session field at the largest value its range
// allows, one at a time, runs in a child for up to 20 s (a huge budget or episode count runs on,
// and is killed) with its peak resident memory under 1 GiB. Slow (about 10 minutes), so not in
// CI: run with build/tests/session/session_test_field_property --gtest_also_run_disabled_tests
// --gtest_filter='*UpperBound*' (docs/reliability.md gives the last result).
TEST(FieldProperty, DISABLED_EveryFieldAtItsUpperBoundStaysUnder1GiB) {
  if (!haveCatalog()) GTEST_SKIP() << "furniture catalogs missing: run scripts/setup.sh";
  const fs::path dir = test::freshTempDir("field_upper");
  test::writeTwoRoomsHome(dir, false);
  const Session s = base(dir);
  const std::string file = (dir / "s.json").string();
  const Json good = sessionToJson(s);
  long worst = 0;
  std::string worstField;
  for (const NumericField& f : numericFields(s)) {
    if (!good.contains(pointerOf(f.path)) || !std::isfinite(f.range.hi)) continue;
    double hi = f.range.hi;
    if (f.integer) hi = f.range.hiOpen ? std::ceil(hi) - 1 : std::floor(hi);
    if (!f.integer && f.range.hiOpen) hi = std::nextafter(hi, f.range.lo);
    Json j = good;
    if (f.integer)
      j[pointerOf(f.path)] = static_cast<long long>(hi);
    else
      j[pointerOf(f.path)] = hi;
    const std::string what = f.path + " = " + j[pointerOf(f.path)].dump();
    LoadedSession ls;
    try {
      ls = parseSession(j.dump(), file);
    } catch (const LoadError&) {
      continue;  // a relation with another field refuses it
    }
    long rss = 0;
    const bool train = f.path.rfind("training.", 0) == 0;
    const Outcome o = runInChild(ls, train, std::chrono::seconds(20), &rss);
    EXPECT_NE(o, Outcome::Crashed) << what;
    EXPECT_LT(rss, 1024) << what << ": " << rss << " MiB resident";
    std::cout << what << ": " << rss << " MiB" << (o == Outcome::Hung ? " (stopped at 20 s)" : "")
              << "\n";
    if (rss > worst) worst = rss, worstField = what;
  }
  std::cout << "largest: " << worstField << ", " << worst << " MiB\n";
}
