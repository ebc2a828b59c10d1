#include <gtest/gtest.h>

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
