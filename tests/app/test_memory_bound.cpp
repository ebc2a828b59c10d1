// The 1 GB bound (issue: hardening): every command and the workbench, given inputs built to take
// memory (a model of 2 million triangles, 20 000 pieces of a 20 000-triangle model, a 40 MiB
// Home.xml, a 20 MiB session, a recording whose session is 20 MiB, a 300 MiB transition dump), end
// with an error or a normal run, never a signal, and peak below 1 GiB resident. Before the limits,
// the two homes took 13 GB and more than 23 GB.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "tests/assets/asset_test_util.h"
#include "tests/temp_dir.h"

namespace fs = std::filesystem;

namespace {

struct Outcome {
  bool signalled = false;
  int code = -1;
  long rssMiB = 0;
  std::string out;
};

/// Runs `cmd` through the shell in a child of its own, so that its rusage is its alone.
Outcome run(const std::string& cmd, const fs::path& log) {
  Outcome r;
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", (cmd + " >" + log.string() + " 2>&1").c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  r.signalled = WIFSIGNALED(status) || (WIFEXITED(status) && WEXITSTATUS(status) > 128);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.rssMiB = ru.ru_maxrss / 1024;
  std::ifstream in(log);
  r.out.assign(std::istreambuf_iterator<char>(in), {});
  return r;
}

const char* kRoom =
    "  <room name='A' floorColor='FF808080'>\n"
    "    <point x='5' y='5'/><point x='795' y='5'/><point x='795' y='395'/>"
    "<point x='5' y='395'/>\n  </room>\n";

std::string homeXml(const std::string& pieces) {
  return "<?xml version='1.0'?>\n<home version='5500' name='Mem' wallHeight='250.0'>\n" + pieces +
         kRoom + "</home>\n";
}

std::string piece(int i, const std::string& model) {
  return "  <pieceOfFurniture name='P" + std::to_string(i) + "' catalogId='t#p' model='" + model +
         "' x='" + std::to_string(40 + (i % 70) * 10) + "' y='" +
         std::to_string(40 + (i / 70 % 30) * 10) + "' width='20' depth='20' height='20'/>\n";
}

/// An OBJ of `faces` random triangles over `vertices` random vertices (deflates only ~3:1, so the
/// zip bomb check does not refuse it).
std::string randomObj(int vertices, int faces, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> coord(0, 999), index(1, vertices);
  std::string s;
  s.reserve(std::size_t(faces) * 20 + std::size_t(vertices) * 14);
  for (int i = 0; i < vertices; ++i)
    s += "v " + std::to_string(coord(rng)) + " " + std::to_string(coord(rng)) + " " +
         std::to_string(coord(rng)) + "\n";
  for (int i = 0; i < faces; ++i)
    s += "f " + std::to_string(index(rng)) + " " + std::to_string(index(rng)) + " " +
         std::to_string(index(rng)) + "\n";
  return s;
}

class MemoryBound : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = toponav::test::freshTempDir("memory_bound");
    using toponav::assets::testing::writeZip;
    writeZip(path("bigmodel.sh3d"), {{"Home.xml", homeXml(piece(0, "big.obj"))},
                                     {"big.obj", randomObj(1000, 2000000, 1)}});
    std::string pieces;
    for (int i = 0; i < 20000; ++i) pieces += piece(i, "m.obj");
    writeZip(path("many.sh3d"),
             {{"Home.xml", homeXml(pieces)}, {"m.obj", randomObj(3000, 20000, 2)}});
    {
      std::ofstream xml(path("Home.xml"));
      xml << homeXml("");
      xml << std::string(40u << 20, ' ');  // 40 MiB of padding after the home
    }
    std::ofstream(path("huge.json"))
        << "{\"schema\": 1, \"name\": \"" << std::string(20u << 20, 'x') << "\"}";
    std::ofstream(path("many.json"))
        << "{\"schema\": 1, \"sim\": {\"scene\": \"" << path("many.sh3d")
        << "\", \"render\": {\"width\": 64, \"height\": 64}}, \"runner\": {\"stepBudget\": 30},"
           " \"policy\": \"oracle\", \"episodes\": 1}";
    {
      sqlite3* db = nullptr;
      sqlite3_open(path("huge.sqlite").c_str(), &db);
      sqlite3_exec(db,
                   ("CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);"
                    "INSERT INTO meta VALUES('format', 'toponav recording'), ('schema', '2'),"
                    "('session', '{\"schema\": 1, \"name\": \"" +
                    std::string(20u << 20, 'x') + "\"}');")
                       .c_str(),
                   nullptr, nullptr, nullptr);
      sqlite3_close(db);
    }
    std::ofstream(path("huge.bin")) << "toponav transitions";
    fs::resize_file(path("huge.bin"), 300u << 20);  // sparse: takes no disk
  }
  static std::string path(const std::string& name) { return (dir_ / name).string(); }

  /// Runs `args` with the CLI (or `exe`), expecting an end without a signal and < 1 GiB.
  static Outcome check(const std::string& args, const std::string& exe = TOPONAV_CLI) {
    const Outcome r =
        run("LP_NUM_THREADS=1 QT_QPA_PLATFORM=offscreen " + exe + " " + args, dir_ / "log.txt");
    EXPECT_FALSE(r.signalled) << args << "\n" << r.out;
    EXPECT_LT(r.rssMiB, 1024) << args << ": " << r.rssMiB << " MiB resident\n" << r.out;
    std::cout << r.rssMiB << " MiB, exit " << r.code << ": " << args.substr(0, 60) << "\n";
    return r;
  }
  static fs::path dir_;
};
fs::path MemoryBound::dir_;

}  // namespace

TEST_F(MemoryBound, HomesBuiltToTakeMemoryLoadWithinTheBound) {
  const std::string out = " --out " + path("out");
  Outcome r = check("render --scene " + path("bigmodel.sh3d") + " --pose 2,2,0 --size 64" + out);
  EXPECT_NE(r.out.find("2000000 triangles, above the limit of 500000 for one model"),
            std::string::npos)
      << r.out;
  r = check("render --scene " + path("many.sh3d") + " --pose 2,2,0 --size 64" + out);
  EXPECT_NE(r.out.find("19975 pieces skipped"), std::string::npos) << r.out;
  r = check("render --scene " + path("Home.xml") + " --pose 2,2,0 --size 64" + out);
  EXPECT_NE(r.out.find("above the 32 MiB limit"), std::string::npos) << r.out;
  EXPECT_EQ(0,
            check("drive --scene " + path("many.sh3d") + " --actions FFLF --size 64" + out).code);
  EXPECT_EQ(0, check("episode --scene " + path("many.sh3d") +
                     " --size 32 --budget 30 --policy oracle" + out)
                   .code);
  EXPECT_EQ(0, check("localize --scene " + path("many.sh3d") + " --size 32 --steps 30" + out).code);
  EXPECT_EQ(
      0, check("train --scene " + path("many.sh3d") + " --size 32 --budget 30 --episodes 1" + out)
             .code);
  EXPECT_EQ(0, check("tune --scene " + path("many.sh3d") +
                     " --size 32 --budget 30 --seeds 1..1 --params ekf.forwardSd" + out)
                   .code);
  EXPECT_EQ(0, check("bench sim --scene " + path("many.sh3d") + " --sizes 64 --repeats 1").code);
  EXPECT_EQ(0, check("--offscreen --session " + path("many.json") + " --steps 5 --screenshot " +
                         path("wb.png"),
                     TOPONAV_WORKBENCH)
                   .code);
}

TEST_F(MemoryBound, OversizedFilesAreRefusedBeforeTheyAreRead) {
  const std::string out = " --out " + path("out2");
  Outcome r = check("episode --session " + path("huge.json"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find(path("huge.json") + ": the file is 20 MiB, above the 16 MiB limit"),
            std::string::npos)
      << r.out;
  r = check("experiment --config " + path("huge.json") + out);
  EXPECT_NE(r.out.find("above the 16 MiB limit"), std::string::npos) << r.out;
  r = check("replay " + path("huge.sqlite") + " --check");
  EXPECT_NE(r.out.find("above the 16 MiB limit"), std::string::npos) << r.out;
  r = check("relearn --dump " + path("huge.bin") + out);
  EXPECT_NE(r.out.find("above the 256 MiB limit"), std::string::npos) << r.out;
  r = check("figure learning-curve " + path("huge.json"));
  EXPECT_NE(r.out.find("above the 16 MiB limit"), std::string::npos) << r.out;
  r = check("--offscreen --session " + path("huge.json"), TOPONAV_WORKBENCH);
  EXPECT_NE(r.out.find("above the 16 MiB limit"), std::string::npos) << r.out;
}

// Training's memory is its replay: with the bound at 1 MiB (about 44 transitions of the default
// apartment at 64², reached in the fifth episode), the oldest go once it binds, and the run ends
// normally.
TEST_F(MemoryBound, TrainingStopsGrowingAtTheReplayMemoryBound) {
  std::ofstream(path("replay1.json")) << "{\"dqn\": {\"replayMemoryMiB\": 1}}";
  const Outcome r = check("train --size 64 --budget 1500 --episodes 6 --config " +
                          path("replay1.json") + " --out " + path("out3"));
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("trainer.dqn.replayMemoryMiB: the replay holds"), std::string::npos)
      << r.out;
}
