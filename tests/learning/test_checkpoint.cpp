// Checkpoints: save → load gives identical outputs; a corrupt file, a mismatched shape or a
// foreign JSON gives a LoadError naming the file, never a crash.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/common/check.h"
#include "core/learning/checkpoint.h"
#include "tests/learning/learning_test_util.h"

using namespace toponav;
using namespace toponav::learning;
using namespace toponav::learning::testing;
namespace fs = std::filesystem;

namespace {

QNetworkConfig smallConfig(int numTargets = 2) {
  QNetworkConfig c;
  c.numTargets = numTargets;
  c.patchSize = 16;
  c.convChannels = {8, 16};
  c.featureSize = 12;
  c.hiddenSize = 8;
  return c;
}

class CheckpointTest : public ::testing::Test {
 protected:
  void SetUp() override {
    setTorchThreads(1);
    dir_ = fs::temp_directory_path() /
           ("toponav-ckpt-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  CheckpointInfo info() const {
    CheckpointInfo i;
    i.scenes = {"2BedroomApartment"};
    i.task = "1";
    i.condition = "gt-pose";
    i.seed = 4;
    i.episodes = 12;
    return i;
  }
  /// Expects a LoadError whose message contains `needle`.
  template <class F>
  void expectLoadError(F&& f, const std::string& needle) {
    try {
      f();
      ADD_FAILURE() << "no LoadError";
    } catch (const LoadError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  }
  fs::path dir_;
};

}  // namespace

TEST_F(CheckpointTest, SaveLoadGivesIdenticalOutputsAndProvenance) {
  QNetwork net(smallConfig(), 21);
  Json training = {{"episodes", 12}};
  saveCheckpoint(dir_.string(), net, info(), training);
  ASSERT_TRUE(fs::exists(dir_ / "policy.pt"));
  ASSERT_TRUE(fs::exists(dir_ / "policy.json"));
  RandomStream rng(6);
  DecisionState s;
  s.progress = {0, 1};
  for (std::uint32_t i = 0; i < 5; ++i) s.objects.push_back(noiseObject(i, 1 + i % 3, 16, rng));
  for (const std::string& path :
       {dir_.string(), (dir_ / "policy.json").string(), (dir_ / "policy.pt").string()}) {
    Checkpoint c = loadCheckpoint(path);
    ASSERT_TRUE(c.net);
    EXPECT_TRUE(c.net->config() == net.config());
    EXPECT_EQ(c.net->evaluate(s), net.evaluate(s));
    EXPECT_EQ(weightsHash(*c.net), weightsHash(net));
    EXPECT_EQ(c.info.scenes, info().scenes);
    EXPECT_EQ(c.info.condition, "gt-pose");
    EXPECT_EQ(c.info.episodes, 12);
    EXPECT_FALSE(c.info.created.empty());
    EXPECT_EQ(c.training, training);
  }
  // Into an existing network of the same shape (other weights): identical afterwards.
  QNetwork other(smallConfig(), 99);
  ASSERT_NE(other.evaluate(s), net.evaluate(s));
  loadCheckpointInto(dir_.string(), other);
  EXPECT_EQ(other.evaluate(s), net.evaluate(s));
}

TEST_F(CheckpointTest, AnotherShapeIsRefusedWithTheMismatch) {
  QNetwork net(smallConfig(2), 1);
  saveCheckpoint(dir_.string(), net, info());
  QNetwork three(smallConfig(3), 1);
  expectLoadError([&] { loadCheckpointInto(dir_.string(), three); }, "numTargets");
  QNetworkConfig wider = smallConfig(2);
  wider.featureSize = 20;
  QNetwork w(wider, 1);
  expectLoadError([&] { loadCheckpointInto(dir_.string(), w); }, "featureSize");
}

TEST_F(CheckpointTest, WeightsOfAnotherShapeBehindAnEditedJsonAreRefused) {
  // policy.json claims one shape, policy.pt holds another: the tensor check names the layer.
  QNetwork small(smallConfig(2), 1);
  saveCheckpoint(dir_.string(), small, info());
  const fs::path otherDir = dir_ / "other";
  QNetworkConfig wider = smallConfig(2);
  wider.featureSize = 20;
  QNetwork w(wider, 1);
  saveCheckpoint(otherDir.string(), w, info());
  fs::copy_file(otherDir / "policy.pt", dir_ / "policy.pt", fs::copy_options::overwrite_existing);
  expectLoadError([&] { loadCheckpoint(dir_.string()); }, "the network expects");
}

TEST_F(CheckpointTest, WeightsOfTheSameShapeFromAnotherRunFailTheHash) {
  QNetwork a(smallConfig(), 1), b(smallConfig(), 2);
  saveCheckpoint(dir_.string(), a, info());
  saveCheckpoint((dir_ / "b").string(), b, info());
  fs::copy_file(dir_ / "b" / "policy.pt", dir_ / "policy.pt", fs::copy_options::overwrite_existing);
  expectLoadError([&] { loadCheckpoint(dir_.string()); }, "hash");
}

TEST_F(CheckpointTest, CorruptOrMissingFilesGiveLoadErrors) {
  QNetwork net(smallConfig(), 1);
  saveCheckpoint(dir_.string(), net, info());
  const fs::path pt = dir_ / "policy.pt", js = dir_ / "policy.json";
  // Truncated weights.
  const auto size = fs::file_size(pt);
  fs::resize_file(pt, size / 2);
  expectLoadError([&] { loadCheckpoint(dir_.string()); }, "policy.pt");
  // Garbage weights.
  {
    std::ofstream f(pt, std::ios::binary | std::ios::trunc);
    for (int i = 0; i < 4096; ++i) f.put(static_cast<char>(i * 7919));
  }
  expectLoadError([&] { loadCheckpoint(dir_.string()); }, "policy.pt");
  // Missing weights.
  fs::remove(pt);
  expectLoadError([&] { loadCheckpoint(dir_.string()); }, "missing weights");
  // JSON that is not JSON, or not a checkpoint.
  saveCheckpoint(dir_.string(), net, info());
  { std::ofstream(js) << "{ \"format\": "; }
  expectLoadError([&] { loadCheckpoint(dir_.string()); }, "policy.json");
  { std::ofstream(js) << "{\"format\": \"something-else\"}"; }
  expectLoadError([&] { loadCheckpoint(dir_.string()); }, "not a toponav policy checkpoint");
  // A network field this build does not know.
  saveCheckpoint(dir_.string(), net, info());
  Json j = readJsonFile(js.string());
  j["network"]["attention"] = true;
  writeJsonFile(js.string(), j);
  expectLoadError([&] { loadCheckpoint(dir_.string()); }, "attention");
  // Nothing there at all.
  expectLoadError([&] { loadCheckpoint((dir_ / "nowhere").string()); }, "nowhere");
}

TEST(CheckpointInfo, JsonRoundTrip) {
  CheckpointInfo i;
  i.scenes = {"a", "b"};
  i.task = "2-immediate";
  i.condition = "full";
  i.seed = 123456789012345ull;
  i.episodes = 7;
  i.trainSeconds = 12.5;
  i.evalSuccess = 0.75;
  i.created = "2026-01-01T00:00:00Z";
  JsonReadContext ctx;
  CheckpointInfo back;
  fromJson(toJson(i), back, ctx);
  EXPECT_EQ(toJson(back), toJson(i));
  EXPECT_TRUE(ctx.warnings.empty());
}
