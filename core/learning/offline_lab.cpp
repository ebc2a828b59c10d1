#include "core/learning/offline_lab.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/common/check.h"
#include "core/common/stopwatch.h"

namespace toponav::learning {

namespace {
double meanOf(const std::vector<double>& v, std::size_t from) {
  if (from >= v.size()) return std::numeric_limits<double>::quiet_NaN();
  double s = 0;
  for (std::size_t i = from; i < v.size(); ++i) s += v[i];
  return s / double(v.size() - from);
}
}  // namespace

OfflineVariant liveVariant(const TransitionDump& dump, const std::string& file) {
  const Json& h = dump.header;
  if (!h.contains("trainer") || !h["trainer"].is_object())
    throw LoadError(file, "header.trainer", "missing: not a dump written by toponav train");
  OfflineVariant v;
  JsonReadContext ctx{file, {}};
  if (h["trainer"].contains("dqn")) fromJson(h["trainer"]["dqn"], v.dqn, ctx, "header.trainer.dqn");
  if (h["trainer"].contains("updatesPerMacro"))
    fromJson(h["trainer"]["updatesPerMacro"], v.updatesPerMacro, ctx,
             "header.trainer.updatesPerMacro");
  if (h["trainer"].contains("relabel"))
    fromJson(h["trainer"]["relabel"], v.relabel, ctx, "header.trainer.relabel");
  return v;
}

int dumpEpisodes(const TransitionDump& dump) {
  int n = 0;
  for (const auto& r : dump.records) n = std::max(n, r.meta.episode + 1);
  return n;
}

RelabelSpec dumpRelabelSpec(const TransitionDump& dump, const std::string& file) {
  const Json& h = dump.header;
  if (!h.contains("rewards") || !h["rewards"].is_array())
    throw LoadError(file, "header.rewards", "missing (the dump predates relabelling)");
  RelabelSpec s;
  JsonReadContext ctx{file, {}};
  fromJson(h["rewards"], s.rewards, ctx, "header.rewards");
  if (h.contains("successRadius"))
    fromJson(h["successRadius"], s.successRadius, ctx, "header.successRadius");
  return s;
}

std::vector<double> learnMacro(DqnLearner& learner, const Transition& t, const TransitionMeta& meta,
                               const RelabelSpec* relabel, int updates, std::size_t& slot) {
  slot = learner.add(t);
  if (relabel)
    for (Transition& c : relabelled(t, meta, *relabel)) learner.add(std::move(c));
  std::vector<double> losses;
  for (int u = 0; u < updates; ++u) {
    const double loss = learner.trainStep();
    if (std::isnan(loss)) break;  // not warm yet
    losses.push_back(loss);
  }
  return losses;
}

std::vector<double> replayDump(const TransitionDump& dump, int episodes, int updatesPerMacro,
                               DqnLearner& learner, const RelabelSpec* relabel) {
  std::vector<double> losses;
  std::vector<std::size_t> slots;
  for (std::size_t i = 0; i < dump.records.size(); ++i) {
    const DumpedTransition& r = dump.records[i];
    if (r.meta.episode >= episodes) continue;
    if (r.meta.macro == 0) slots.clear();
    std::size_t slot = 0;
    const std::vector<double> l = learnMacro(learner, r.t, r.meta, relabel, updatesPerMacro, slot);
    losses.insert(losses.end(), l.begin(), l.end());
    slots.push_back(slot);
    if (r.t.done) assignReturns(learner.replay(), slots, learner.config().gamma);
  }
  return losses;
}

DecisionScore scoreDecisions(const QNetwork& net, const TransitionDump& dump, int from, int to) {
  DecisionScore s;
  for (const DumpedTransition& r : dump.records) {
    if (r.meta.episode < from || r.meta.episode >= to) continue;
    const DecisionState& st = *r.t.state;
    if (st.objects.empty()) continue;
    const std::vector<float> q = net.evaluate(st);
    const std::size_t best = std::size_t(std::max_element(q.begin(), q.end()) - q.begin());
    const std::uint32_t chosen = st.objects[best].id;
    const auto& ids = r.meta.targetIds;
    const int k = r.meta.progressIndex;
    const std::uint32_t current = k >= 0 && std::size_t(k) < ids.size() ? ids[std::size_t(k)] : 0;
    ++s.decisions;
    const bool offered = std::any_of(st.objects.begin(), st.objects.end(),
                                     [&](const ObjectState& o) { return o.id == current; });
    s.targetOffered += offered;
    s.targetTop += offered && chosen == current;
    s.otherTarget += chosen != current && std::find(ids.begin(), ids.end(), chosen) != ids.end();
  }
  return s;
}

OfflineResult runVariant(const TransitionDump& dump, OfflineVariant v, double heldOutFraction,
                         const std::string& file) {
  TOPONAV_ASSERT(heldOutFraction >= 0 && heldOutFraction < 1);
  const auto t0 = std::chrono::steady_clock::now();
  const int episodes = dumpEpisodes(dump);
  OfflineResult r;
  r.name = v.name;
  r.trainEpisodes = std::max(1, static_cast<int>(std::ceil(episodes * (1.0 - heldOutFraction))));
  r.trainEpisodes = std::min(r.trainEpisodes, episodes);
  r.heldEpisodes = episodes - r.trainEpisodes;
  if (dump.header.contains("numTargets") && dump.header["numTargets"].is_number_integer())
    v.dqn.network.numTargets = dump.header["numTargets"].get<int>();
  DqnLearner learner(v.dqn);
  RelabelSpec spec;
  if (v.relabel) spec = dumpRelabelSpec(dump, file);
  const std::vector<double> losses =
      replayDump(dump, r.trainEpisodes, v.updatesPerMacro, learner, v.relabel ? &spec : nullptr);
  for (const auto& d : dump.records) r.transitions += d.meta.episode < r.trainEpisodes;
  r.updates = static_cast<int>(losses.size());
  r.meanLoss = meanOf(losses, 0);
  r.lastLoss =
      meanOf(losses,
             losses.size() - std::min(losses.size(), std::max<std::size_t>(1, losses.size() / 10)));
  r.train = scoreDecisions(learner.online(), dump, 0, r.trainEpisodes);
  r.held = scoreDecisions(learner.online(), dump, r.trainEpisodes, episodes);
  r.seconds = secondsSince(t0);
  return r;
}

}  // namespace toponav::learning
