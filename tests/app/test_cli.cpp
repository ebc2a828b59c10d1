// Runs the real executables as a user would.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/common/pose2.h"

namespace {

struct Result {
  int code;
  std::string out;  // stdout + stderr
};

Result run(const std::string& cmd) {
  Result r{-1, {}};
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, p)) r.out.append(buf, n);
  const int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

const std::string kCli = TOPONAV_CLI;

}  // namespace

TEST(Cli, HelpListsSubcommands) {
  const Result r = run(kCli + " --help");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("info"), std::string::npos) << r.out;
}

TEST(Cli, VersionPrints) {
  const Result r = run(kCli + " --version");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("toponav 0."), std::string::npos) << r.out;
}

TEST(Cli, UnknownSubcommandIsNamed) {
  const Result r = run(kCli + " frobnicate");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("frobnicate"), std::string::npos) << r.out;
}

TEST(Cli, BadFlagIsNamed) {
  const Result r = run(kCli + " info --no-such-flag");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("--no-such-flag"), std::string::npos) << r.out;
}

TEST(Cli, NoSubcommandFails) {
  const Result r = run(kCli);
  EXPECT_NE(r.code, 0);
}

TEST(Workbench, OffscreenScreenshotIsWritten) {
  namespace fs = std::filesystem;
  const fs::path png = fs::temp_directory_path() / "toponav_wb_test.png";
  fs::remove(png);
  const Result r =
      run(std::string(TOPONAV_WORKBENCH) + " --offscreen --screenshot " + png.string());
  EXPECT_EQ(r.code, 0) << r.out;
  ASSERT_TRUE(fs::exists(png));
  EXPECT_GT(fs::file_size(png), 1000u);
  fs::remove(png);
}

TEST(Workbench, BadSessionPrintsTheErrorAndFailsOffscreen) {
  namespace fs = std::filesystem;
  const fs::path bad =
      fs::temp_directory_path() / ("toponav_wb_bad_session_" + std::to_string(getpid()) + ".json");
  std::ofstream(bad) << "{ \"schema\": 1, \"seed\": \"many\" }";
  const Result r = run(std::string(TOPONAV_WORKBENCH) + " --offscreen --session " + bad.string());
  EXPECT_NE(r.code, 0) << r.out;
  EXPECT_NE(r.out.find(bad.filename().string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("seed"), std::string::npos) << r.out;
  // With --screenshot too, and for a scene the session names that does not exist.
  std::ofstream(bad) << R"({"schema": 1, "sim": {"scene": "/no/such/home.sh3d"}})";
  const Result s = run(std::string(TOPONAV_WORKBENCH) + " --offscreen --session " + bad.string() +
                       " --screenshot " + (bad.string() + ".png"));
  EXPECT_NE(s.code, 0) << s.out;
  EXPECT_NE(s.out.find("/no/such/home.sh3d"), std::string::npos) << s.out;
  fs::remove(bad);
  fs::remove(bad.string() + ".png");  // the window image shows the error
}

TEST(Workbench, SessionScreenshotIsWritten) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("toponav_wb_session_" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "s.json") << R"({"schema": 1, "name": "CLI", "sim": {"render":
    {"width": 48, "height": 48}}, "runner": {"condition": "gt-pose"}, "seed": 3})";
  const Result r =
      run(std::string(TOPONAV_WORKBENCH) + " --offscreen --session " + (dir / "s.json").string() +
          " --steps 3 --screenshot " + (dir / "s.png").string());
  if (r.code != 0 && r.out.find("Sweet Home") != std::string::npos)
    GTEST_SKIP() << "Sweet Home 3D data missing";
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(dir / "s.png"));
  fs::remove_all(dir);
}

TEST(Workbench, TuneArgumentsAreCheckedAndApplied) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("toponav_wb_tune_" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "s.json") << R"({"schema": 1, "name": "CLI", "sim": {"render":
    {"width": 48, "height": 48}}, "runner": {"condition": "full"}, "seed": 3})";
  const std::string base = std::string(TOPONAV_WORKBENCH) + " --offscreen --session " +
                           (dir / "s.json").string() + " --steps 4 --screenshot " +
                           (dir / "s.png").string();
  const Result syntax = run(base + " --tune ekf.gateChi2=20");
  EXPECT_EQ(syntax.code, 2) << syntax.out;
  EXPECT_NE(syntax.out.find("expected PATH=VALUE@STEP"), std::string::npos) << syntax.out;
  const Result unknown = run(base + " --tune ekf.noSuchField=1@2");
  EXPECT_EQ(unknown.code, 2) << unknown.out;
  EXPECT_NE(unknown.out.find("no tuning field 'ekf.noSuchField'"), std::string::npos)
      << unknown.out;
  EXPECT_NE(unknown.out.find("ekf.gateChi2"), std::string::npos) << unknown.out;  // the list
  EXPECT_FALSE(fs::exists(dir / "s.png"));
  // A field name with a digit (the documented example) is accepted and the run completes.
  const Result ok = run(base + " --tune ekf.gateChi2=20@2");
  if (ok.code != 0 && ok.out.find("Sweet Home") != std::string::npos)
    GTEST_SKIP() << "Sweet Home 3D data missing";
  EXPECT_EQ(ok.code, 0) << ok.out;
  EXPECT_TRUE(fs::exists(dir / "s.png"));
  fs::remove_all(dir);
}

TEST(Cli, EpisodeRejectsAnUnknownPolicyByName) {
  const Result r = run(kCli + " episode --policy nosuchthing --budget 5 --size 32 --out " +
                       (std::filesystem::temp_directory_path() / "toponav_cli_ep_bad").string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("nosuchthing"), std::string::npos) << r.out;
}

TEST(Cli, EpisodeWritesOneRecordPerEpisode) {
  const auto dir = std::filesystem::temp_directory_path() / "toponav_cli_ep";
  std::filesystem::remove_all(dir);
  const Result info = run(kCli + " info");
  const auto at = info.out.find("Sweet Home 3D:");
  const std::string data = at == std::string::npos ? "" : info.out.substr(at + 14);
  const std::string folder =
      data.substr(data.find_first_not_of(' '), data.find('\n') - data.find_first_not_of(' '));
  if (!std::filesystem::exists(std::filesystem::path(folder) / "furniture"))
    GTEST_SKIP() << "Sweet Home 3D data missing: run scripts/setup.sh";
  const Result r = run(kCli + " episode --episodes 2 --budget 40 --size 48 --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream lines(dir / "episodes.jsonl");
  int n = 0;
  for (std::string line; std::getline(lines, line);) {
    ++n;
    EXPECT_NE(line.find("\"actions\":40"), std::string::npos) << line;  // budget used up
  }
  EXPECT_EQ(n, 2);
  EXPECT_TRUE(std::filesystem::exists(dir / "summary.txt"));
  EXPECT_NE(r.out.find("genuine"), std::string::npos) << r.out;
  // No episode succeeded: the medians over successes are "-", not nan.
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
  std::filesystem::remove_all(dir);
}

namespace {
bool haveData() {
  const Result info = run(kCli + " info");
  const auto at = info.out.find("Sweet Home 3D:");
  if (at == std::string::npos) return false;
  const std::string data = info.out.substr(at + 14);
  const auto b = data.find_first_not_of(' ');
  return std::filesystem::exists(std::filesystem::path(data.substr(b, data.find('\n') - b)) /
                                 "furniture");
}
}  // namespace

TEST(Cli, DriveRetracesAnEpisodeOfItsTaskFromTheSameStart) {
  if (!haveData()) GTEST_SKIP() << "Sweet Home 3D data missing: run scripts/setup.sh";
  const auto dir = std::filesystem::temp_directory_path() / "toponav_cli_drive";
  std::filesystem::remove_all(dir);
  const std::string ep = (dir / "ep").string(), dr = (dir / "drive").string();
  const Result e = run(kCli + " episode --seed 7 --budget 60 --size 48 --trace --out " + ep);
  ASSERT_EQ(e.code, 0) << e.out;
  // The trace: actions, and true poses in the start frame.
  std::ifstream trace(dir / "ep" / "trace-7.csv");
  std::string line, actions;
  std::getline(trace, line);
  std::vector<std::array<double, 2>> truth;
  for (; std::getline(trace, line);) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
    ASSERT_GT(f.size(), 7u) << line;
    actions += f[1];
    truth.push_back({std::stod(f[6]), std::stod(f[7])});
  }
  ASSERT_GT(truth.size(), 10u);  // 60 unless the episode succeeds sooner
  const Result d =
      run(kCli + " drive --seed 7 --size 48 --no-frames --actions " + actions + " --out " + dr);
  ASSERT_EQ(d.code, 0) << d.out;
  const auto spec = nlohmann::json::parse(std::ifstream(dir / "drive" / "episode.json"));
  EXPECT_EQ(spec["targets"].size(), 1u);  // task 1, as the episode's
  const toponav::Pose2 start(spec["startX"], spec["startZ"], spec["startYaw"]);
  std::ifstream poses(dir / "drive" / "poses.csv");
  std::getline(poses, line);
  std::getline(poses, line);  // step 0, the start
  for (std::size_t k = 0; k < truth.size() && std::getline(poses, line); ++k) {
    double x = 0, z = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%*d,%*c,%lf,%lf", &x, &z), 2) << line;
    const toponav::Vec2 local = start.inverseTransform({x, z});
    EXPECT_NEAR(local.x, truth[k][0], 1e-3) << "step " << k + 1;
    EXPECT_NEAR(local.z, truth[k][1], 1e-3) << "step " << k + 1;
  }
  // Three targets are placed first for a 3-target task, and the start is drawn after them.
  const Result d3 = run(kCli +
                        " drive --seed 7 --size 48 --no-frames --task 3-immediate "
                        "--actions F --out " +
                        dr);
  ASSERT_EQ(d3.code, 0) << d3.out;
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(dir / "drive" / "episode.json"))["targets"].size(),
            3u);
  EXPECT_NE(run(kCli + " drive --task 4 --actions F --out " + dr).code, 0);
  std::filesystem::remove_all(dir);
}

TEST(Cli, EpisodeAndSessionDumpTheExploredFloorAtItsTraceStepsAndTheScriptDrawsIt) {
  if (!haveData()) GTEST_SKIP() << "Sweet Home 3D data missing: run scripts/setup.sh";
  const auto dir = std::filesystem::temp_directory_path() / "toponav_cli_dump";
  std::filesystem::remove_all(dir);
  const Result r =
      run(kCli + " episode --budget 45 --size 48 --trace --dump-explored 20 --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::vector<nlohmann::json> dumps;
  std::ifstream in(dir / "explored-0.jsonl");
  for (std::string line; std::getline(in, line);) dumps.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(dumps.size(), 3u);  // steps 20 and 40, and the budget's end
  EXPECT_EQ(dumps[0]["step"], 20);
  EXPECT_EQ(dumps[1]["step"], 40);
  EXPECT_EQ(dumps[2]["step"], 45);
  // Each dump's poses are the trace's row of that step (printed to 5 digits).
  std::ifstream trace(dir / "trace-0.csv");
  std::string row;
  std::getline(trace, row);  // header
  for (int step = 1; step <= 20; ++step) std::getline(trace, row);
  double at[12];
  ASSERT_EQ(std::sscanf(row.c_str(), "%lf,%*c,%*[^,],%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &at[0],
                        &at[1], &at[2], &at[3], &at[4], &at[5], &at[6], &at[7], &at[8], &at[9]),
            10)
      << row;
  EXPECT_EQ(at[0], 20);
  EXPECT_NEAR(dumps[0]["true"][0].get<double>(), at[4], 1e-3);
  EXPECT_NEAR(dumps[0]["true"][1].get<double>(), at[5], 1e-3);
  EXPECT_NEAR(dumps[0]["estimate"][0].get<double>(), at[7], 1e-3);
  EXPECT_NEAR(dumps[0]["estimate"][1].get<double>(), at[8], 1e-3);
  // The look-around of the first steps has drawn floor, and the estimate stands on what it reaches.
  EXPECT_GT(dumps[0]["grid"]["free"].size(), 10u);
  EXPECT_EQ(dumps[0]["targets"].size(), 1u);  // task 1
  EXPECT_FALSE(dumps[0]["grid"]["reachable"].empty());
  // A session's episodes write both too, one trace row per step.
  const auto session = dir / "s.json";
  std::ofstream(session) << R"({"schema": 1, "sim": {"render": {"width": 48, "height": 48}},
      "runner": {"stepBudget": 25}, "policy": "oracle", "seed": 3, "episodes": 1})";
  const Result s = run(kCli + " episode --session " + session.string() +
                       " --trace --dump-explored 10 --out " + (dir / "s").string());
  ASSERT_EQ(s.code, 0) << s.out;
  std::ifstream sessionTrace(dir / "s" / "trace-3.csv");
  int rows = -1;  // the header
  for (std::string line; std::getline(sessionTrace, line);) ++rows;
  EXPECT_EQ(rows, 25);
  std::ifstream sessionDump(dir / "s" / "explored-3.jsonl");
  std::vector<int> steps;
  for (std::string line; std::getline(sessionDump, line);)
    steps.push_back(nlohmann::json::parse(line)["step"]);
  EXPECT_EQ(steps, (std::vector<int>{10, 20, 25}));
  // The script draws two panels of equal width, a 4-pixel gap between them.
  if (std::system("python3 --version > /dev/null 2>&1") != 0) GTEST_SKIP() << "no python3";
  const auto png = dir / "floor.png";
  const Result d =
      run(std::string("python3 ") + TOPONAV_SCRIPTS + "/explored_png.py " + png.string() + " " +
          (dir / "explored-0.jsonl").string() + ":20 " + (dir / "explored-0.jsonl").string());
  ASSERT_EQ(d.code, 0) << d.out;
  const cv::Mat img = cv::imread(png.string());
  ASSERT_FALSE(img.empty());
  EXPECT_EQ((img.cols - 4) % 2, 0);
  const cv::Vec3b gap = img.at<cv::Vec3b>(img.rows / 2, (img.cols - 4) / 2 + 1);
  EXPECT_EQ(gap, cv::Vec3b(255, 255, 255));
  int green = 0;  // the estimate's 6 × 6 cell per panel, BGR; the true pose covers 2 × 2 of it
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) green += img.at<cv::Vec3b>(y, x) == cv::Vec3b(0, 220, 0);
  EXPECT_GE(green, 2 * 32);
  std::filesystem::remove_all(dir);
}

TEST(Cli, SessionRecordsAndReplayChecksIt) {
  if (!haveData()) GTEST_SKIP() << "Sweet Home 3D data missing: run scripts/setup.sh";
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "toponav_cli_session";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "s.json") << R"({"schema": 1, "name": "cli", "policy": "random",
    "sim": {"render": {"width": 48, "height": 48}}, "runner": {"stepBudget": 60},
    "seed": 5, "episodes": 2})";
  const std::string rec = (dir / "r.sqlite").string();
  Result r = run(kCli + " episode --session " + (dir / "s.json").string() + " --record " + rec +
                 " --out " + (dir / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("session cli: 2 episodes"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir / "out/episodes.jsonl"));

  r = run(kCli + " replay " + rec + " --check --csv " + (dir / "r.csv").string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("replay identical: 2 episodes, 122 steps"), std::string::npos) << r.out;
  std::ifstream csv(dir / "r.csv");
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 123);

  // A recording never gets overwritten; --session excludes the per-episode options.
  r = run(kCli + " episode --session " + (dir / "s.json").string() + " --record " + rec);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("exists"), std::string::npos) << r.out;
  r = run(kCli + " episode --session " + (dir / "s.json").string() + " --scene Studio");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("--scene"), std::string::npos) << r.out;

  // A session file naming the recording replays it; a tampered step makes replay exit 1.
  std::ofstream(dir / "s2.json") << R"({"schema": 1, "recording": "r.sqlite"})";
  r = run(kCli + " replay " + (dir / "s2.json").string() + " --check");
  EXPECT_EQ(r.code, 0) << r.out;
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(rec.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(
      sqlite3_exec(db, "UPDATE steps SET true_x = true_x + 1 WHERE episode = 0 AND step = 30;",
                   nullptr, nullptr, nullptr),
      SQLITE_OK);
  sqlite3_close(db);
  r = run(kCli + " replay " + rec + " --check");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("DIVERGED after 30 identical steps: episode 0, step 30"), std::string::npos)
      << r.out;
  fs::remove_all(dir);
}

TEST(Cli, ReplayNamesAFileThatIsNoRecording) {
  const auto path = std::filesystem::temp_directory_path() / "toponav_cli_norec.sqlite";
  std::ofstream(path) << "not a database";
  const Result r = run(kCli + " replay " + path.string() + " --check");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find(path.string()), std::string::npos) << r.out;
  std::filesystem::remove(path);
}

TEST(Cli, FigureDrawsALearningCurveAndNamesABadLine) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("toponav_cli_figure_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // A committed training run: 400 episodes.
  Result r = run(kCli + " figure learning-curve sessions/policies/gt-pose-2immediate --out " +
                 (dir / "curve").string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("400 episodes, windows of 50"), std::string::npos) << r.out;
  for (const char* ext : {".png", ".pdf"})
    EXPECT_GT(fs::file_size(dir / ("curve" + std::string(ext))), 1000u);
  {
    std::ifstream in("sessions/policies/gt-pose-2immediate/learning_curve.csv");
    std::ofstream out(dir / "learning_curve.csv");
    std::string line;
    std::getline(in, line);
    out << line << "\n1,2000000,1,0,2,5442,44,0.3,,0,20.7,,\n2,2000001,yes,0,2,5,4,0.3,,0,1,,\n";
  }
  r = run(kCli + " figure learning-curve " + dir.string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find((dir / "learning_curve.csv").string() +
                       ": line 3, column success: expected a number, got 'yes'"),
            std::string::npos)
      << r.out;
  EXPECT_FALSE(fs::exists(dir / "learning_curve.png"));
  fs::remove_all(dir);
}

TEST(Cli, BenchEpisodeCountsTrianglesAndNamesABadRenderField) {
  namespace fs = std::filesystem;
  const fs::path bad =
      fs::temp_directory_path() / ("toponav_cli_render_" + std::to_string(getpid()) + ".json");
  std::ofstream(bad) << R"({"lodPixelError": -1})";
  Result r = run(kCli + " bench episode --episodes 1 --budget 20 --size 32 --conditions gt-pose" +
                 " --render-config " + bad.string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find(bad.string() + ": render.lodPixelError: must be within 0..100, got -1"),
            std::string::npos)
      << r.out;
  fs::remove(bad);
  r = run(kCli + " bench episode --episodes 1 --budget 20 --size 32 --conditions gt-pose");
  if (r.code != 0 && r.out.find("Sweet Home") != std::string::npos)
    GTEST_SKIP() << "Sweet Home 3D data missing";
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("tris/frame"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("\nfull "), std::string::npos) << r.out;  // only the condition asked for
  // The gt-pose row ends with a positive triangle count.
  const auto row = r.out.find("\ngt-pose");
  ASSERT_NE(row, std::string::npos) << r.out;
  const std::string line = r.out.substr(row + 1, r.out.find('\n', row + 1) - row - 1);
  EXPECT_GT(std::stod(line.substr(line.find_last_of(' ') + 1)), 0.0) << line;
}

TEST(Cli, TuneWritesTrialsAndASessionWithTheBestValues) {
  namespace fs = std::filesystem;
  const fs::path out = fs::temp_directory_path() / ("toponav_tune_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const Result r = run(kCli +
                       " tune --condition full --seeds 1000..1000 --params ekf.forwardSd,ekf.turnSd"
                       " --evaluations 3 --size 64 --budget 300 --out " +
                       out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("tune 3/3"), std::string::npos) << r.out;
  std::ifstream csv(out / "trials.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header, "trial,ekf.forwardSd,ekf.turnSd,pos_rmse,nees_in_band,feasible,objective");
  int rows = 0;
  double firstObjective = 0, bestObjective = 1e300;
  while (std::getline(csv, line)) {
    const double objective = std::stod(line.substr(line.rfind(',') + 1));
    if (rows++ == 0) {
      firstObjective = objective;
      // The search starts at the defaults.
      EXPECT_EQ(line.rfind("1,0.01,0.01745", 0), 0u) << line;
    }
    bestObjective = std::min(bestObjective, objective);
  }
  EXPECT_EQ(rows, 3);
  EXPECT_LE(bestObjective, firstObjective);
  EXPECT_TRUE(fs::exists(out / "trials.md"));
  ASSERT_TRUE(fs::exists(out / "tuned_session.json"));
  // The session runs (it is a valid session file).
  const Result again = run(kCli + " episode --session " + (out / "tuned_session.json").string());
  EXPECT_EQ(again.code, 0) << again.out;
  // Bad parameters are named.
  const Result bad = run(kCli + " tune --params ekf.nope --out " + out.string());
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.out.find("not a tunable number"), std::string::npos) << bad.out;
  const Result both = run(kCli +
                          " tune --scene Studio --scenes Studio,2BedroomApartment"
                          " --params ekf.forwardSd --out " +
                          out.string());
  EXPECT_NE(both.code, 0);
  EXPECT_NE(both.out.find("--scenes"), std::string::npos) << both.out;
  // Several cells: each gets its RMSE and share columns, named home/task.
  const fs::path cells = out / "cells";
  const Result multi = run(kCli +
                           " tune --condition full --seeds 1000..1000 --tasks 1,2-immediate"
                           " --params ekf.forwardSd --evaluations 1 --size 64 --budget 100 --out " +
                           cells.string());
  ASSERT_EQ(multi.code, 0) << multi.out;
  std::ifstream cellsCsv(cells / "trials.csv");
  std::getline(cellsCsv, header);
  EXPECT_EQ(header,
            "trial,ekf.forwardSd,pos_rmse,nees_in_band,feasible,objective,"
            "pos_rmse[2BedroomApartment/1],nees_in_band[2BedroomApartment/1],"
            "pos_rmse[2BedroomApartment/2-immediate],nees_in_band[2BedroomApartment/2-immediate]");
  // Validation: the best trials and the start re-measured on seeds of their own.
  const fs::path val = out / "validated";
  const Result validated =
      run(kCli +
          " tune --condition full --seeds 1000..1000 --validate-seeds 1001..1002"
          " --validate-top 1 --params ekf.forwardSd --evaluations 2 --size 64"
          " --budget 100 --out " +
          val.string());
  ASSERT_EQ(validated.code, 0) << validated.out;
  EXPECT_NE(validated.out.find("validate 1/2"), std::string::npos) << validated.out;
  EXPECT_NE(validated.out.find("on 2 seeds of their own"), std::string::npos) << validated.out;
  std::ifstream valCsv(val / "validation.csv");
  std::getline(valCsv, header);
  EXPECT_EQ(header, "trial,ekf.forwardSd,pos_rmse,nees_in_band,feasible,objective");
  int valRows = 0;
  while (std::getline(valCsv, line)) ++valRows;
  EXPECT_GE(valRows, 1);
  EXPECT_LE(valRows, 2);
  const Result overlap = run(kCli +
                             " tune --condition full --seeds 1000..1001 --validate-seeds 1001..1002"
                             " --params ekf.forwardSd --out " +
                             val.string());
  EXPECT_NE(overlap.code, 0);
  EXPECT_NE(overlap.out.find("--validate-seeds"), std::string::npos) << overlap.out;
  fs::remove_all(out);
}

TEST(Workbench, StepsWithoutAScreenshotAndBadValuesAreNamed) {
  const std::string wb = std::string(TOPONAV_WORKBENCH) + " --offscreen";
  // Used to run forever: nothing ends a headless run without an image to write.
  const Result steps = run(wb + " --steps 10");
  EXPECT_EQ(steps.code, 2) << steps.out;
  EXPECT_NE(steps.out.find("--steps needs --screenshot"), std::string::npos) << steps.out;
  const Result tune = run(wb + " --tune ekf.gateChi2=20@2");
  EXPECT_EQ(tune.code, 2) << tune.out;
  EXPECT_NE(tune.out.find("--tune needs --screenshot"), std::string::npos) << tune.out;
  // A bad value names its option and the expected range, not the whole usage text.
  const Result size = run(wb + " --size 5 --screenshot x.png");
  EXPECT_EQ(size.code, 2) << size.out;
  EXPECT_NE(size.out.find("--size '5': expected pixels, 16 .. 2048"), std::string::npos)
      << size.out;
  EXPECT_EQ(size.out.find("Usage:"), std::string::npos) << size.out;
}

// `localize --look-around N` turns left in place N times before its random route, as an
// episode's start does; without it the route walks from the first step.
TEST(Cli, LocalizeLooksAroundFirstWhenAsked) {
  if (!haveData()) GTEST_SKIP() << "Sweet Home 3D data missing: run scripts/setup.sh";
  const auto dir = std::filesystem::temp_directory_path() / "toponav_cli_localize";
  auto actions = [&](const std::string& extra) {
    std::filesystem::remove_all(dir);
    const Result r = run(kCli + " localize --steps 45 --size 32 --out " + dir.string() + extra);
    EXPECT_EQ(r.code, 0) << r.out;
    std::ifstream csv(dir / "steps.csv");
    std::string line, out;
    std::getline(csv, line);  // header
    while (std::getline(csv, line)) out += line.substr(line.find(',') + 1, 1);
    return out;
  };
  const std::string with = actions(" --look-around 36");
  ASSERT_EQ(with.size(), 46u);  // step 0 and 45 actions
  EXPECT_EQ(with.substr(1, 36), std::string(36, 'L'));
  EXPECT_NE(with.substr(37).find('F'), std::string::npos);
  const std::string without = actions("");
  EXPECT_NE(without.substr(1, 36).find('F'), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(Cli, TabulateNeverReplacesATableWithAnEmptyOne) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("toponav_cli_tabulate_" + std::to_string(getpid()));
  fs::remove_all(dir);
  // Writes experiment.json and starts no cell.
  run(kCli + " experiment --preset quick --max-cells 0 --no-figures --out " + dir.string());
  ASSERT_TRUE(fs::exists(dir / "experiment.json"));
  const std::string table = "cell,condition\na,full\nb,full\n";
  std::ofstream(dir / "results.csv") << table;
  std::ofstream(dir / "table.md") << "the old table\n";
  const Result r = run(kCli + " experiment --tabulate --no-figures --out " + dir.string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("no finished cell to tabulate; nothing was written"), std::string::npos)
      << r.out;
  std::ifstream in(dir / "results.csv");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), table);
  std::ifstream md(dir / "table.md");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(md), {}), "the old table\n");
  fs::remove_all(dir);
}

TEST(Cli, ANegativeSeedIsRefusedNotWrapped) {
  // CLI11 alone reads "-1" into an unsigned seed as 2^64 - 1.
  Result r = run(kCli + " episode --seed -1 --episodes 1 --budget 5 --size 32 --out /nonexistent");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("--seed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("expected a non-negative integer, got '-1'"), std::string::npos) << r.out;
  r = run(kCli + " tune --condition full --seeds 5..-1 --params ekf.forwardSd --out /nonexistent");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("--seeds"), std::string::npos) << r.out;
}
