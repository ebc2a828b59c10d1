// Runs the real executables as a user would.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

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
  std::filesystem::remove_all(dir);
}
