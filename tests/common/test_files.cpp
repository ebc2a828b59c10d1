// Whole-file reads and the UTC stamp.
#include <gtest/gtest.h>

#include <ctime>
#include <fstream>
#include <regex>

#include "core/common/check.h"
#include "core/common/files.h"
#include "tests/temp_dir.h"

using namespace toponav;

TEST(Files, ReadsBytesExactly) {
  const auto d = test::freshTempDir("files_read");
  const std::string bytes("a\0b\r\nc", 6);
  { std::ofstream((d / "x.bin").string(), std::ios::binary) << bytes; }
  std::string out = "old";
  ASSERT_TRUE(readFile((d / "x.bin").string(), out));
  EXPECT_EQ(out, bytes);
  EXPECT_EQ(readTextFile((d / "x.bin").string()), bytes);
  std::filesystem::remove_all(d);
}

TEST(Files, MissingFileIsNamed) {
  const std::string missing = (test::freshTempDir("files_missing") / "none.json").string();
  std::string out = "kept";
  EXPECT_FALSE(readFile(missing, out));
  EXPECT_EQ(out, "kept");
  try {
    readTextFile(missing, "session file");
    FAIL() << "no LoadError";
  } catch (const LoadError& e) {
    EXPECT_EQ(e.file(), missing);
    EXPECT_EQ(std::string(e.what()), missing + ": cannot open session file");
  }
}

TEST(Files, UtcNowIsIso8601AndCurrent) {
  const std::time_t before = std::time(nullptr);
  const std::string s = utcNow();
  ASSERT_TRUE(std::regex_match(s, std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)"))) << s;
  std::tm tm{};
  ASSERT_NE(strptime(s.c_str(), "%Y-%m-%dT%H:%M:%SZ", &tm), nullptr);
  const std::time_t parsed = timegm(&tm);
  EXPECT_LE(std::abs(static_cast<double>(parsed - before)), 2.0);
}
