// Whole-file reads and the UTC stamp.
#include <gtest/gtest.h>

#include <ctime>
#include <fstream>
#include <regex>

#include "core/common/check.h"
#include "core/common/files.h"
#include "core/common/parse_digits.h"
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

// The 1 GB bound: a file above the limit is refused from its size, before it is read; a file
// whose size the system does not know (/proc, a pipe) is read in chunks up to the limit.
TEST(Files, LimitsAreCheckedBeforeAndWhileReading) {
  const auto d = test::freshTempDir("files_limit");
  const std::string path = (d / "big.json").string();
  { std::ofstream(path) << std::string(3000, 'x'); }
  std::string out = "kept";
  try {
    readFile(path, out, 2048);
    FAIL() << "no LoadError";
  } catch (const LoadError& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ": the file is 3000 bytes, above the 2048 bytes limit for it; not read");
  }
  EXPECT_EQ(out, "kept");
  ASSERT_TRUE(readFile(path, out, 3000));
  EXPECT_EQ(out.size(), 3000u);
  // /proc files report size 0: read whole under the limit, refused past it.
  ASSERT_TRUE(readFile("/proc/self/status", out));
  EXPECT_NE(out.find("VmRSS"), std::string::npos);
  EXPECT_THROW(readFile("/proc/self/status", out, 16), LoadError);
  EXPECT_TRUE(out.empty());
}

TEST(ParseDigits, TakesDigitsOnlyAndNoMoreThanFitAnInt) {
  EXPECT_EQ(parseDigits("0"), 0);
  EXPECT_EQ(parseDigits("007"), 7);
  EXPECT_EQ(parseDigits("999999999"), 999999999);
  EXPECT_EQ(parseDigits("1234567890"), std::nullopt);  // 10 digits may not fit
  EXPECT_EQ(parseDigits("12", 1), std::nullopt);
  for (const char* bad : {"", "-1", "+1", "2x", " 1", "1 ", "0x10", "1e3"}) {
    EXPECT_EQ(parseDigits(bad), std::nullopt) << bad;
    EXPECT_FALSE(isDigits(bad)) << bad;
  }
  EXPECT_TRUE(isDigits("12345678901234567890"));  // any length; only parseDigits bounds it
}
