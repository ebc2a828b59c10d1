// toponav relearn: retrains the DQN from a transition dump (toponav train --dump) with no
// rendering, once per variant of the learner, and scores each on decision states.
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "app/commands.h"
#include "core/common/check.h"
#include "core/common/json_util.h"
#include "core/learning/offline_lab.h"

namespace toponav::app {

namespace fs = std::filesystem;

namespace {

struct RelearnOpts {
  std::string dump, variants, out;
  double heldOut = 0.2;
  bool partial = false;
};

/// The variants file: {"variants": [{"name": …, "dqn": {…}, "updatesPerMacro": …}, …]}; each
/// entry's fields override the live run's learner.
std::vector<learning::OfflineVariant> readVariants(const std::string& path,
                                                   const learning::OfflineVariant& live) {
  std::vector<learning::OfflineVariant> out{live};
  if (path.empty()) return out;
  const Json j = readJsonFile(path);
  if (!j.contains("variants") || !j["variants"].is_array())
    throw LoadError(path, "variants", "expected an array of variants");
  JsonReadContext ctx{path, {}};
  for (std::size_t i = 0; i < j["variants"].size(); ++i) {
    learning::OfflineVariant v = live;
    v.name = "variant " + std::to_string(i + 1);
    fromJson(j["variants"][i], v, ctx, "variants[" + std::to_string(i) + "]");
    out.push_back(v);
  }
  for (const auto& w : ctx.warnings) std::cerr << "relearn: warning: " << w << "\n";
  return out;
}

std::string pct(double f) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << 100.0 * f << " %";
  return s.str();
}

void writeTable(std::ostream& os, const std::vector<learning::OfflineResult>& rs) {
  os << "| variant | transitions | updates | loss (mean / last tenth) | target top when offered "
        "(train / held) | other step's target (train / held) | seconds |\n"
     << "|---|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& r : rs)
    os << "| " << r.name << " | " << r.transitions << " | " << r.updates << " | " << std::fixed
       << std::setprecision(4) << r.meanLoss << " / " << r.lastLoss << " | "
       << pct(r.train.topShare()) << " / " << pct(r.held.topShare()) << " | "
       << pct(r.train.otherShare()) << " / " << pct(r.held.otherShare()) << " | "
       << std::setprecision(0) << r.seconds << " |\n";
}

}  // namespace

Command addRelearn(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "relearn", "Retrain the DQN from a transition dump (no rendering); score each variant");
  auto o = std::make_shared<RelearnOpts>();
  sub->add_option("--dump", o->dump, "transitions.bin written by toponav train --dump")->required();
  sub->add_option("--variants", o->variants,
                  "JSON {\"variants\": [{\"name\", \"dqn\": {...}, \"updatesPerMacro\"}, ...]}; "
                  "the live run's learner is always the first row");
  addRanged(sub, "--held-out", o->heldOut, "fraction of the episodes scored but not trained on",
            0.0, 0.9);
  sub->add_flag("--partial", o->partial,
                "read a dump still being written: its complete records (else: truncated)");
  sub->add_option("--out", o->out, "directory for relearn.md and relearn.json");
  return {sub, [o] {
            const learning::TransitionDump dump = learning::readTransitionDump(o->dump, o->partial);
            const auto variants = readVariants(o->variants, learning::liveVariant(dump, o->dump));
            std::cerr << "relearn: " << dump.records.size() << " transitions in "
                      << learning::dumpEpisodes(dump) << " episodes, " << variants.size()
                      << " variants\n";
            std::vector<learning::OfflineResult> results;
            Json all = Json::array();
            for (const auto& v : variants) {
              std::cerr << "relearn: " << v.name << " ..." << std::flush;
              results.push_back(learning::runVariant(dump, v, o->heldOut, o->dump));
              const auto& r = results.back();
              std::cerr << " " << std::fixed << std::setprecision(0) << r.seconds << " s\n";
              Json j;
              j["variant"] = toJson(v);
              j["updates"] = r.updates;
              j["meanLoss"] = r.meanLoss;
              j["lastLoss"] = r.lastLoss;
              j["trainTop"] = r.train.topShare();
              j["heldTop"] = r.held.topShare();
              j["trainOther"] = r.train.otherShare();
              j["heldOther"] = r.held.otherShare();
              j["heldDecisions"] = r.held.decisions;
              j["heldOffered"] = r.held.targetOffered;
              all.push_back(j);
            }
            writeTable(std::cout, results);
            if (!o->out.empty()) {
              std::error_code ec;
              fs::create_directories(o->out, ec);
              if (ec) throw LoadError(o->out, "", "cannot create directory: " + ec.message());
              std::ofstream md(fs::path(o->out) / "relearn.md");
              writeTable(md, results);
              writeJsonFile((fs::path(o->out) / "relearn.json").string(), all);
            }
            return 0;
          }};
}

}  // namespace toponav::app
