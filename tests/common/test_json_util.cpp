#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/common/json_util.h"

namespace demo {

enum class Mode { Fast, Careful };

struct Inner {
  double radius = 0.1;  ///< metres
  int count = 3;
};
template <class V>
void describe(V& v, Inner& c) {
  v("radius", c.radius);
  v("count", c.count);
}

struct Outer {
  std::string name = "home";
  bool enabled = true;
  Mode mode = Mode::Careful;
  std::vector<double> weights = {1.0, 2.0};
  Inner inner;
};
template <class V>
void describe(V& v, Outer& c) {
  v("name", c.name);
  v("enabled", c.enabled);
  v("mode", c.mode);
  v("weights", c.weights);
  v("inner", c.inner);
}

struct Ranged {
  double radius = 0.1;  ///< metres
  double gamma = 0.9;   ///< (0, 1]
  int levels = 8;       ///< 1..32
  std::uint64_t seed = 7;
  std::vector<int> channels = {4, 8};  ///< each >= 1
  Inner inner;                         ///< no declared ranges
};
template <class V>
void describe(V& v, Ranged& c) {
  v("radius", c.radius, toponav::Range::above(0));
  v("gamma", c.gamma, toponav::Range::aboveUpTo(0, 1));
  v("levels", c.levels, toponav::Range::within(1, 32));
  v("seed", c.seed);
  v("channels", c.channels, toponav::Range::atLeast(1));
  v("inner", c.inner);
}

}  // namespace demo

template <>
struct toponav::EnumNames<demo::Mode> {
  static constexpr std::array<std::pair<demo::Mode, const char*>, 2> table{
      {{demo::Mode::Fast, "fast"}, {demo::Mode::Careful, "careful"}}};
};

using namespace toponav;

TEST(JsonUtil, RoundTrip) {
  demo::Outer a;
  a.name = "studio";
  a.enabled = false;
  a.mode = demo::Mode::Fast;
  a.weights = {0.5};
  a.inner.radius = 0.25;
  a.inner.count = 9;
  const Json j = toJson(a);
  EXPECT_EQ(j["mode"], "fast");
  demo::Outer b;
  JsonReadContext ctx;
  fromJson(j, b, ctx);
  EXPECT_EQ(toJson(b), j);
  EXPECT_TRUE(ctx.warnings.empty());
}

TEST(JsonUtil, MissingFieldsKeepDefaultsUnknownFieldsWarn) {
  JsonReadContext ctx{"cfg.json", {}};
  demo::Outer b;
  fromJson(Json::parse(R"({"inner": {"count": 4, "colour": 1}, "extra": true})"), b, ctx);
  EXPECT_EQ(b.inner.count, 4);
  EXPECT_DOUBLE_EQ(b.inner.radius, 0.1);
  EXPECT_EQ(b.name, "home");
  ASSERT_EQ(ctx.warnings.size(), 2u);
  EXPECT_NE(ctx.warnings[0].find("inner.colour"), std::string::npos);
  EXPECT_NE(ctx.warnings[1].find("extra"), std::string::npos);
}

TEST(JsonUtil, WrongTypeNamesFieldPath) {
  JsonReadContext ctx{"cfg.json", {}};
  demo::Outer b;
  try {
    fromJson(Json::parse(R"({"inner": {"radius": "big"}})"), b, ctx, "sim");
    FAIL() << "expected LoadError";
  } catch (const LoadError& e) {
    EXPECT_EQ(e.file(), "cfg.json");
    EXPECT_EQ(e.where(), "sim.inner.radius");
    EXPECT_NE(std::string(e.what()).find("expected a number, got a string"), std::string::npos);
  }
  EXPECT_THROW(fromJson(Json::parse(R"({"weights": [1, "x"]})"), b, ctx), LoadError);
  EXPECT_THROW(fromJson(Json::parse(R"({"inner": {"count": 1.5}})"), b, ctx), LoadError);
  try {
    fromJson(Json::parse(R"({"mode": "reckless"})"), b, ctx);
    FAIL();
  } catch (const LoadError& e) {
    EXPECT_NE(std::string(e.what()).find("fast, careful"), std::string::npos);
  }
}

TEST(JsonUtil, SyntaxErrorGivesLineAndColumn) {
  try {
    parseJson("{\n  \"a\": 1,\n  \"b\" 2\n}", "bad.json");
    FAIL();
  } catch (const LoadError& e) {
    EXPECT_EQ(e.file(), "bad.json");
    EXPECT_EQ(e.where().rfind("line 3", 0), 0u) << e.what();
  }
}

TEST(JsonUtil, AtomicWriteLeavesOldFileOnFailureAndReplacesOnSuccess) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "toponav_json_test";
  fs::create_directories(dir);
  const std::string f = (dir / "a.json").string();
  writeJsonFile(f, Json{{"v", 1}});
  EXPECT_EQ(readJsonFile(f)["v"], 1);
  writeJsonFile(f, Json{{"v", 2}});
  EXPECT_EQ(readJsonFile(f)["v"], 2);
  EXPECT_FALSE(fs::exists(f + ".tmp"));
  EXPECT_THROW(writeJsonFile((dir / "no" / "such" / "b.json").string(), Json{}), LoadError);
  EXPECT_EQ(readJsonFile(f)["v"], 2);
  EXPECT_THROW(readJsonFile((dir / "missing.json").string()), LoadError);
  fs::remove_all(dir);
}

namespace {
std::string loadError(const std::string& text) {
  demo::Ranged r;
  JsonReadContext ctx;
  ctx.file = "x.json";
  try {
    fromJson(Json::parse(text), r, ctx, "cfg");
  } catch (const LoadError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(JsonUtil, DeclaredRangesAreCheckedOnReadWithFileAndPath) {
  EXPECT_EQ(loadError(R"({"radius": 0.5, "gamma": 1, "levels": 32, "channels": [1]})"), "");
  EXPECT_EQ(loadError(R"({"radius": 0})"), "x.json: cfg.radius: must be > 0, got 0");
  EXPECT_EQ(loadError(R"({"radius": -1.5})"), "x.json: cfg.radius: must be > 0, got -1.5");
  EXPECT_EQ(loadError(R"({"gamma": 0})"), "x.json: cfg.gamma: must be in (0, 1], got 0");
  EXPECT_EQ(loadError(R"({"gamma": 5})"), "x.json: cfg.gamma: must be in (0, 1], got 5");
  EXPECT_EQ(loadError(R"({"levels": 0})"), "x.json: cfg.levels: must be within 1..32, got 0");
  EXPECT_EQ(loadError(R"({"channels": [3, 0]})"), "x.json: cfg.channels[1]: must be >= 1, got 0");
}

TEST(JsonUtil, IntegersNeverNarrowSilently) {
  // 2^32 + 1 would wrap to 1 in a 32-bit int.
  EXPECT_NE(loadError(R"({"levels": 4294967297})").find("cfg.levels: must be within"),
            std::string::npos);
  EXPECT_NE(loadError(R"({"inner": {"count": 4294967297}})").find("cfg.inner.count"),
            std::string::npos);
  EXPECT_NE(loadError(R"({"inner": {"count": -4294967297}})").find("cfg.inner.count"),
            std::string::npos);
  EXPECT_EQ(loadError(R"({"inner": {"count": 2147483647}})"), "");
  EXPECT_EQ(loadError(R"({"seed": 18446744073709551615})"), "");
  EXPECT_NE(loadError(R"({"seed": -1})").find("non-negative"), std::string::npos);
}

TEST(JsonUtil, CheckRangesFindsBadValuesBuiltInCode) {
  demo::Ranged r;
  EXPECT_NO_THROW(checkRanges(r, "cfg"));
  r.levels = 33;
  try {
    checkRanges(r, "cfg");
    ADD_FAILURE() << "levels 33 passed";
  } catch (const LoadError& e) {
    EXPECT_EQ(e.where(), "cfg.levels");
  }
  r = demo::Ranged{};
  r.inner.radius = std::nan("");  // no declared range, but never NaN
  try {
    checkRanges(r, "cfg");
    ADD_FAILURE() << "NaN passed";
  } catch (const LoadError& e) {
    EXPECT_EQ(std::string(e.what()), "cfg.inner.radius: must be a finite number, got NaN");
  }
  r = demo::Ranged{};
  r.radius = std::numeric_limits<double>::infinity();
  EXPECT_THROW(checkRanges(r), LoadError);
}

TEST(JsonUtil, NumericFieldsListsEveryNumberWithItsRange) {
  const auto fields = numericFields(demo::Ranged{}, "cfg");
  std::vector<std::string> paths;
  for (const auto& f : fields) paths.push_back(f.path);
  EXPECT_EQ(paths,
            (std::vector<std::string>{"cfg.radius", "cfg.gamma", "cfg.levels", "cfg.seed",
                                      "cfg.channels[]", "cfg.inner.radius", "cfg.inner.count"}));
  EXPECT_TRUE(fields[0].declared);
  EXPECT_FALSE(fields[0].range.contains(0.0));
  EXPECT_TRUE(fields[0].range.contains(1e-9));
  EXPECT_TRUE(fields[2].integer);
  EXPECT_FALSE(fields[3].declared);
  EXPECT_TRUE(fields[4].integer);
  EXPECT_FALSE(fields[4].range.contains(0.0));
  EXPECT_FALSE(fields[5].declared);
}

TEST(JsonUtil, RangeTextAndBoundaries) {
  EXPECT_EQ(Range::atLeast(0).text(), "must be >= 0");
  EXPECT_EQ(Range::atLeastBelow(0, 1).text(), "must be in [0, 1)");
  EXPECT_TRUE(Range::atLeastBelow(0, 1).contains(0.0));
  EXPECT_FALSE(Range::atLeastBelow(0, 1).contains(1.0));
  EXPECT_FALSE(Range{}.contains(std::nan("")));
  EXPECT_TRUE(Range{}.contains(-1e300));
}

TEST(JsonUtil, ANumberOverflowIsALoadErrorNotALibraryException) {
  // Found by fuzz_config_json (fuzz/regressions/config_json/number_overflow.json).
  try {
    parseJson(R"({"radius": 9999999e999999997195})", "big.json");
    ADD_FAILURE() << "no error";
  } catch (const LoadError& e) {
    EXPECT_EQ(std::string(e.what()),
              "big.json: invalid JSON: number overflow parsing '9999999e999999997195'");
  }
}
