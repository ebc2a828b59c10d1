// Recordings and replay in the default apartment: a recorded run replays with equal hashes, a
// tampered step is reported where it diverges, a tuning event changes the run only from its
// step on, and a recorder killed with SIGKILL leaves a readable file with every complete step.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "core/assets/furniture_catalog.h"
#include "core/session/recording.h"
#include "core/session/session_run.h"
#include "tests/temp_dir.h"

using namespace toponav;
using namespace toponav::session;
namespace fs = std::filesystem;

namespace {

bool haveCatalog() { return !assets::FurnitureCatalog().entries().empty(); }

LoadedSession smallSession(const fs::path& dir, int budget) {
  LoadedSession ls;
  ls.file = (dir / "s.json").string();
  ls.session.sim.render.width = ls.session.sim.render.height = 64;
  ls.session.runner.stepBudget = budget;
  ls.session.policy = "random";
  ls.session.seed = 31;
  return ls;
}

/// Runs every episode of `ls`, recording into `path`; returns the records as run.
std::vector<StepRecord> record(const LoadedSession& ls, const std::string& path) {
  SessionRun run(ls);
  RecordingWriter w(path, ls.session, ls.file);
  for (const auto& e : ls.session.tuning) w.appendTuning(e);
  std::vector<StepRecord> out;
  for (int i = 0; i < ls.session.episodes; ++i) {
    run.beginEpisode(i);
    w.append(run.last());
    out.push_back(run.last());
    while (run.step()) {
      w.append(run.last());
      out.push_back(run.last());
    }
    w.endEpisode(i, toJson(run.runner().record()));
  }
  return out;
}

void execSql(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
}

}  // namespace

TEST(Recording, ARecordedRunReplaysWithEqualHashes) {
  if (!haveCatalog()) GTEST_SKIP() << "furniture catalogs missing: run scripts/setup.sh";
  const fs::path d = test::freshTempDir("rec_replay");
  LoadedSession ls = smallSession(d, 150);
  ls.session.episodes = 2;
  const std::string path = (d / "run.sqlite").string();
  const std::vector<StepRecord> ran = record(ls, path);

  const Recording rec = readRecording(path);
  ASSERT_EQ(rec.steps.size(), ran.size());
  EXPECT_EQ(rec.steps.size(), 2u * 151u);  // random policy: 150 steps + the start, per episode
  EXPECT_EQ(rec.episodeRecords.size(), 2u);
  for (std::size_t i = 0; i < ran.size(); ++i) {
    EXPECT_EQ(rec.steps[i].hash, ran[i].hash);
    EXPECT_EQ(rec.steps[i].truth.x(), ran[i].truth.x());  // REAL keeps every bit
    EXPECT_EQ(rec.steps[i].covariance, ran[i].covariance);
    EXPECT_EQ(rec.steps[i].newObjects, ran[i].newObjects);
    // NEES / NIS round-trip bit for bit, NaN (undefined) as NaN.
    EXPECT_EQ(std::isnan(rec.steps[i].nees), std::isnan(ran[i].nees)) << i;
    if (!std::isnan(ran[i].nees)) {
      EXPECT_EQ(rec.steps[i].nees, ran[i].nees) << i;
    }
    EXPECT_EQ(std::isnan(rec.steps[i].nis), std::isnan(ran[i].nis)) << i;
    if (!std::isnan(ran[i].nis)) {
      EXPECT_EQ(rec.steps[i].nis, ran[i].nis) << i;
    }
    EXPECT_EQ(rec.steps[i].nis == rec.steps[i].nis, rec.steps[i].measured) << i;
    if (i > 0 && rec.steps[i].step > 0) {  // the chain is recomputable from the stored fields
      EXPECT_EQ(chainHash(rec.steps[i - 1].hash, rec.steps[i]), rec.steps[i].hash);
    }
  }
  EXPECT_NE(ran[0].hash, ran[151].hash);  // the two episodes have different seeds

  ReplayReport rep = replayCheck(rec);
  EXPECT_TRUE(rep.identical) << rep.divergence;
  EXPECT_EQ(rep.episodes, 2);
  EXPECT_EQ(rep.steps, 302);

  // A tampered step: the replay names the episode and the step.
  execSql(path, "UPDATE steps SET hash = '0000000000000001' WHERE episode = 1 AND step = 77;");
  rep = replayCheck(readRecording(path));
  EXPECT_FALSE(rep.identical);
  EXPECT_EQ(rep.steps, 151 + 77);
  EXPECT_NE(rep.divergence.find("episode 1, step 77"), std::string::npos) << rep.divergence;

  std::ostringstream csv;
  exportCsv(rec, csv);
  const std::string text = csv.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 303);  // header + one row per step
  EXPECT_EQ(text.rfind("episode,step,action,true_x", 0), 0u);
  EXPECT_NE(text.find(",collided,nees,nis,recovered\n"), std::string::npos);
  int withNees = 0;
  for (const StepRecord& r : rec.steps) withNees += !std::isnan(r.nees);
  EXPECT_GT(withNees, 100);  // the Full filter has a covariance once it has moved

  // A schema-1 recording (before NEES / NIS) still reads, with those undefined.
  execSql(path,
          "ALTER TABLE steps DROP COLUMN recovered; ALTER TABLE steps DROP COLUMN nis; "
          "ALTER TABLE steps DROP COLUMN nees; UPDATE meta SET value = '1' WHERE key = 'schema';");
  const Recording old = readRecording(path);
  ASSERT_EQ(old.steps.size(), ran.size());
  for (const StepRecord& r : old.steps) {
    EXPECT_TRUE(std::isnan(r.nees));
    EXPECT_TRUE(std::isnan(r.nis));
    EXPECT_FALSE(r.recovered);
  }
  fs::remove_all(d);
}

TEST(Recording, ATuningEventChangesTheRunOnlyFromItsStep) {
  if (!haveCatalog()) GTEST_SKIP() << "furniture catalogs missing: run scripts/setup.sh";
  const fs::path d = test::freshTempDir("rec_tuning");
  LoadedSession plain = smallSession(d, 120);
  LoadedSession tuned = plain;
  TuningEvent e;
  e.step = 60;
  e.tuning = initialTuning(plain.session);
  e.tuning.actuation.turnNoiseSdDeg = 8;  // much noisier turns from step 60 on
  tuned.session.tuning.push_back(e);
  const auto a = record(plain, (d / "a.sqlite").string());
  const auto b = record(tuned, (d / "b.sqlite").string());
  ASSERT_GT(a.size(), 100u);
  ASSERT_GT(b.size(), 100u);
  for (int i = 0; i < 60; ++i) EXPECT_EQ(a[i].hash, b[i].hash) << "step " << i;
  bool differs = false;
  for (std::size_t i = 60; i < std::min(a.size(), b.size()); ++i)
    differs = differs || a[i].truth.yaw() != b[i].truth.yaw();
  EXPECT_TRUE(differs);
  const Recording rb = readRecording((d / "b.sqlite").string());
  ASSERT_EQ(rb.session.tuning.size(), 1u);
  EXPECT_EQ(rb.session.tuning[0].step, 60);
  EXPECT_TRUE(replayCheck(rb).identical);

  // A live change on a SessionRun mid-episode equals the same change given as an event.
  SessionRun live(plain);
  live.beginEpisode(0);
  while (live.last().step < 59) live.step();
  live.setTuning(e.tuning);
  while (live.step()) {
  }
  EXPECT_EQ(live.last().hash, b.back().hash);
  ASSERT_EQ(live.session().tuning.size(), 1u);
  EXPECT_EQ(live.session().tuning[0].step, 60);
  fs::remove_all(d);
}

// The child of the SIGKILL test: records a long run into $TOPONAV_TEST_RECORD.
TEST(Recording, DISABLED_RecordUntilKilled) {
  const char* path = std::getenv("TOPONAV_TEST_RECORD");
  ASSERT_NE(path, nullptr);
  record(smallSession(fs::path(path).parent_path(), 100000), path);
}

TEST(Recording, SigkillDuringRecordingLeavesEveryCompleteStep) {
  if (!haveCatalog()) GTEST_SKIP() << "furniture catalogs missing: run scripts/setup.sh";
  const fs::path d = test::freshTempDir("rec_kill");
  const std::string path = (d / "killed.sqlite").string();
  const LoadedSession ls = smallSession(d, 100000);
  // A fresh process (this binary, running only the recorder below): forking this one could
  // inherit the rasterizer's threads' locks.
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    setenv("TOPONAV_TEST_RECORD", path.c_str(), 1);
    execl("/proc/self/exe", "test_recording", "--gtest_also_run_disabled_tests",
          "--gtest_filter=Recording.DISABLED_RecordUntilKilled", static_cast<char*>(nullptr));
    _exit(127);
  }
  // Kill once a good number of steps is in (read through SQLite while the child writes).
  std::size_t seen = 0;
  for (int i = 0; i < 600 && seen < 40; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    try {
      if (fs::exists(path)) seen = readRecording(path).steps.size();
    } catch (const LoadError&) {
      // the schema may be mid-creation: try again
    }
  }
  ASSERT_EQ(kill(child, SIGKILL), 0);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  ASSERT_GE(seen, 40u);

  const Recording rec = readRecording(path);
  ASSERT_GE(rec.steps.size(), seen);
  for (std::size_t i = 0; i < rec.steps.size(); ++i) {
    EXPECT_EQ(rec.steps[i].step, static_cast<int>(i));  // contiguous, none half-written
    if (i > 0) {
      EXPECT_EQ(chainHash(rec.steps[i - 1].hash, rec.steps[i]), rec.steps[i].hash);
    }
  }
  // What the killed run recorded is what a fresh run computes.
  SessionRun fresh(ls);
  fresh.beginEpisode(0);
  while (fresh.last().step < rec.steps.back().step) fresh.step();
  EXPECT_EQ(fresh.last().hash, rec.steps.back().hash);
  fs::remove_all(d);
}

TEST(Recording, RefusesToOverwriteAndRejectsForeignFiles) {
  const fs::path d = test::freshTempDir("rec_errors");
  const std::string path = (d / "x.sqlite").string();
  { RecordingWriter w(path, Session{}, (d / "s.json").string()); }
  try {
    RecordingWriter again(path, Session{}, (d / "s.json").string());
    ADD_FAILURE() << "overwrote a recording";
  } catch (const LoadError& e) {
    EXPECT_NE(std::string(e.what()).find("exists"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(readRecording(path).steps.empty());  // the first one is intact

  execSql((d / "other.db").string(), "CREATE TABLE t(a);");
  try {
    readRecording((d / "other.db").string());
    ADD_FAILURE() << "read a foreign database";
  } catch (const LoadError& e) {
    EXPECT_NE(std::string(e.what()).find("not a toponav recording"), std::string::npos) << e.what();
  }
  std::ofstream(d / "text.sqlite") << "hello";
  EXPECT_THROW(readRecording((d / "text.sqlite").string()), LoadError);
  fs::remove_all(d);
}

TEST(Recording, ReplayCheckFindsADeletedTailAndAnEditedFinalRecord) {
  if (!haveCatalog()) GTEST_SKIP() << "furniture catalogs missing: run scripts/setup.sh";
  const fs::path d = test::freshTempDir("rec_tail");
  const LoadedSession ls = smallSession(d, 60);
  const std::string path = (d / "run.sqlite").string();
  record(ls, path);
  ASSERT_TRUE(replayCheck(readRecording(path)).identical);

  // The episode ended at step 60: deleting its last steps is no longer "identical".
  execSql(path, "DELETE FROM steps WHERE episode = 0 AND step > 50;");
  ReplayReport rep = replayCheck(readRecording(path));
  EXPECT_FALSE(rep.identical);
  EXPECT_NE(rep.divergence.find("the recording ends at step 50, the episode ran to step 60"),
            std::string::npos)
      << rep.divergence;

  // A fresh recording whose final record was edited.
  fs::remove(path);
  record(ls, path);
  execSql(path, "UPDATE episodes SET record = json_set(record, '$.actions', 7) WHERE episode = 0;");
  rep = replayCheck(readRecording(path));
  EXPECT_FALSE(rep.identical);
  EXPECT_NE(rep.divergence.find("final record field actions recorded 7, replayed 60"),
            std::string::npos)
      << rep.divergence;

  // A run stopped mid-episode (no final record) is still identical up to where it stopped.
  fs::remove(path);
  record(ls, path);
  execSql(path, "DELETE FROM episodes; DELETE FROM steps WHERE step > 30;");
  rep = replayCheck(readRecording(path));
  EXPECT_TRUE(rep.identical) << rep.divergence;
  EXPECT_EQ(rep.steps, 31);
}

// An edited row whose integer does not fit its field used to wrap silently (2^32 + 1 read as
// episode 1); a schema of "2x" used to read as 2.
TEST(Recording, AnIntegerPastItsTypeIsRefusedNamingTheColumn) {
  if (!haveCatalog()) GTEST_SKIP() << "furniture catalogs missing: run scripts/setup.sh";
  const fs::path d = test::freshTempDir("rec_wrap");
  const LoadedSession ls = smallSession(d, 5);
  const std::string path = (d / "run.sqlite").string();
  record(ls, path);
  execSql(path, "UPDATE steps SET episode = 4294967297 WHERE step = 3;");
  try {
    readRecording(path);
    ADD_FAILURE() << "read episode 2^32 + 1";
  } catch (const LoadError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": steps.episode: expected an integer within "
                                                "-2147483648..2147483647, got 4294967297"),
              std::string::npos)
        << e.what();
  }
  fs::remove(path);
  record(ls, path);
  execSql(path, "UPDATE meta SET value = '2x' WHERE key = 'schema';");
  try {
    readRecording(path);
    ADD_FAILURE() << "read schema 2x";
  } catch (const LoadError& e) {
    EXPECT_NE(std::string(e.what()).find("meta.schema"), std::string::npos) << e.what();
  }
  fs::remove_all(d);
}
