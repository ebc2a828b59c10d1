#include "core/learning/checkpoint.h"

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/common/check.h"
#include "core/common/files.h"
#include "core/common/version.h"
#include "core/learning/torch_q_network.h"

namespace toponav::learning {

namespace fs = std::filesystem;

namespace {

constexpr const char* kFormat = "toponav-dqn-checkpoint";
constexpr int kFormatVersion = 1;
constexpr const char* kJsonName = "policy.json";
constexpr const char* kWeightsName = "policy.pt";

std::string shapeText(const std::vector<std::int64_t>& s) {
  std::ostringstream os;
  os << "[";
  for (std::size_t i = 0; i < s.size(); ++i) os << (i ? "×" : "") << s[i];
  os << "]";
  return os.str();
}

/// The fields in which two network configs differ, for the error message.
std::string configDiff(const QNetworkConfig& want, const QNetworkConfig& got) {
  const Json a = toJson(want), b = toJson(got);
  std::string out;
  for (auto it = a.begin(); it != a.end(); ++it)
    if (!b.contains(it.key()) || b[it.key()] != it.value())
      out += (out.empty() ? "" : ", ") + it.key() + " " +
             (b.contains(it.key()) ? b[it.key()].dump() : "missing") + " (network has " +
             it.value().dump() + ")";
  return out;
}

/// DIR, DIR/policy.json or DIR/policy.pt → (json path, weights path).
std::pair<std::string, std::string> resolve(const std::string& path) {
  fs::path p(path);
  if (fs::is_directory(p)) return {(p / kJsonName).string(), (p / kWeightsName).string()};
  if (p.extension() == ".pt") return {fs::path(p).replace_extension(".json").string(), path};
  return {path, fs::path(p).replace_extension(".pt").string()};
}

}  // namespace

std::string weightsHash(const QNetwork& net) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const void* data, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  };
  for (const auto& p : net.parameters()) {
    mix(p.name.data(), p.name.size());
    mix(p.shape.data(), p.shape.size() * sizeof(std::int64_t));
    mix(p.values.data(), p.values.size() * sizeof(float));
  }
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

void saveCheckpoint(const std::string& dir, const QNetwork& net, const CheckpointInfo& info,
                    const Json& training) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw LoadError(dir, "", "cannot create directory: " + ec.message());
  const fs::path weights = fs::path(dir) / kWeightsName;
  const fs::path tmp = fs::path(dir) / (std::string(kWeightsName) + ".tmp");
  try {
    torch::save(net.impl().net, tmp.string());
  } catch (const std::exception& e) {
    throw LoadError(tmp.string(), "", std::string("cannot write weights: ") + e.what());
  }
  fs::rename(tmp, weights, ec);
  if (ec) throw LoadError(weights.string(), "", "cannot write: " + ec.message());
  CheckpointInfo stamped = info;
  if (stamped.created.empty()) stamped.created = utcNow();
  if (stamped.version.empty()) stamped.version = kVersion;
  Json j;
  j["format"] = kFormat;
  j["formatVersion"] = kFormatVersion;
  j["weights"] = kWeightsName;
  j["network"] = toJson(net.config());
  j["parameterCount"] = net.parameterCount();
  j["weightsHash"] = weightsHash(net);
  j["provenance"] = toJson(stamped);
  j["training"] = training;
  writeJsonFile((fs::path(dir) / kJsonName).string(), j);
}

namespace {

struct Header {
  QNetworkConfig network;
  CheckpointInfo info;
  Json training;
  std::string hash;
};

Header readHeader(const std::string& jsonPath) {
  const Json j = readJsonFile(jsonPath);
  if (!j.is_object()) throw LoadError(jsonPath, "", "expected a JSON object");
  if (!j.contains("format") || j["format"] != kFormat)
    throw LoadError(jsonPath, "format",
                    std::string("not a toponav policy checkpoint (expected \"") + kFormat + "\")");
  if (!j.contains("formatVersion") || !j["formatVersion"].is_number_integer() ||
      j["formatVersion"].get<int>() != kFormatVersion)
    throw LoadError(
        jsonPath, "formatVersion",
        "unsupported version (this build reads " + std::to_string(kFormatVersion) + ")");
  for (const char* key : {"network", "provenance", "weightsHash"})
    if (!j.contains(key)) throw LoadError(jsonPath, key, "missing");
  Header h;
  // An unknown network field means an architecture this build cannot make: refuse it. Extra
  // provenance fields are harmless.
  const Json known = toJson(QNetworkConfig{});
  if (j["network"].is_object())
    for (auto it = j["network"].begin(); it != j["network"].end(); ++it)
      if (!known.contains(it.key()))
        throw LoadError(jsonPath, "network." + it.key(),
                        "unknown network field: the checkpoint needs a network this build "
                        "cannot make");
  JsonReadContext ctx{jsonPath, {}};
  fromJson(j["network"], h.network, ctx, "network");
  fromJson(j["provenance"], h.info, ctx, "provenance");
  if (h.network.numTargets <= 0 || h.network.patchSize <= 0 || h.network.featureSize <= 0 ||
      h.network.hiddenSize < 0 || h.network.convChannels.empty())
    throw LoadError(jsonPath, "network", "invalid network shape " + j["network"].dump());
  for (int c : h.network.convChannels)
    if (c <= 0) throw LoadError(jsonPath, "network.convChannels", "channels must be positive");
  if (!j["weightsHash"].is_string()) throw LoadError(jsonPath, "weightsHash", "expected a string");
  h.hash = j["weightsHash"].get<std::string>();
  h.training = j.value("training", Json::object());
  return h;
}

/// Reads the weights file into a fresh module of `config` and checks every tensor's shape.
void readWeights(const std::string& weightsPath, QNetwork& net) {
  if (!fs::exists(weightsPath)) throw LoadError(weightsPath, "", "missing weights file");
  QNetModule fresh(net.config());
  std::vector<std::pair<std::string, std::vector<std::int64_t>>> expected;
  for (const auto& p : fresh->named_parameters(true))
    expected.emplace_back(p.key(), p.value().sizes().vec());
  try {
    torch::load(fresh, weightsPath);
  } catch (const std::exception& e) {
    std::string what = e.what();
    what = what.substr(0, what.find('\n'));
    throw LoadError(weightsPath, "",
                    "cannot read the weights (corrupt or not a LibTorch "
                    "archive of this network): " +
                        what);
  }
  auto loaded = fresh->named_parameters(true);
  for (const auto& [name, shape] : expected) {
    const torch::Tensor* t = loaded.find(name);
    if (!t || t->sizes().vec() != shape)
      throw LoadError(weightsPath, name,
                      "shape " + (t ? shapeText(t->sizes().vec()) : std::string("missing")) +
                          ", the network expects " + shapeText(shape));
  }
  torch::NoGradGuard noGrad;
  auto dst = net.impl().net->named_parameters(true);
  for (auto& item : dst) item.value().copy_(*loaded.find(item.key()));
}

}  // namespace

CheckpointInfo loadCheckpointInto(const std::string& path, QNetwork& net) {
  const auto [jsonPath, weightsPath] = resolve(path);
  const Header h = readHeader(jsonPath);
  if (h.network != net.config())
    throw LoadError(
        jsonPath, "network",
        "checkpoint is for another network shape: " + configDiff(net.config(), h.network));
  readWeights(weightsPath, net);
  if (weightsHash(net) != h.hash)
    throw LoadError(weightsPath, "",
                    "weights do not match the hash recorded in " + jsonPath +
                        " (corrupt, or from another checkpoint)");
  return h.info;
}

Checkpoint loadCheckpoint(const std::string& path) {
  const auto [jsonPath, weightsPath] = resolve(path);
  const Header h = readHeader(jsonPath);
  Checkpoint c;
  c.net = std::make_unique<QNetwork>(h.network);
  c.info = loadCheckpointInto(path, *c.net);
  c.training = h.training;
  c.json = jsonPath;
  return c;
}

}  // namespace toponav::learning
