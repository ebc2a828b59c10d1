#include "core/experiment/retired_fields.h"

#include <functional>

#include "core/common/check.h"

namespace toponav::experiment {

namespace {

struct Retired {
  const char* path;    ///< below the file's root
  const char* source;  ///< the field the run uses instead
  std::function<Json(const sim::SimConfig&, localization::PoseCondition)> used;
};

const std::vector<Retired>& retired() {
  using C = localization::PoseCondition;
  using S = sim::SimConfig;
  static const std::vector<Retired> list = {
      {"runner.localizer.condition", "runner.condition",
       [](const S&, C c) { return Json(enumName(c)); }},
      {"runner.localizer.forwardStep", "sim.actuation.forwardStep",
       [](const S& s, C) { return Json(s.actuation.forwardStep); }},
      {"runner.localizer.turnDeg", "sim.actuation.turnDeg",
       [](const S& s, C) { return Json(s.actuation.turnDeg); }},
      {"runner.localizer.cameraHeight", "sim.agent.cameraHeight",
       [](const S& s, C) { return Json(s.agent.cameraHeight); }},
      {"runner.map.forwardStep", "sim.actuation.forwardStep",
       [](const S& s, C) { return Json(s.actuation.forwardStep); }},
      {"runner.map.turnDeg", "sim.actuation.turnDeg",
       [](const S& s, C) { return Json(s.actuation.turnDeg); }},
      {"runner.map.cameraHeight", "sim.agent.cameraHeight",
       [](const S& s, C) { return Json(s.agent.cameraHeight); }},
      {"runner.map.freeSpace.cameraHeight", "sim.agent.cameraHeight",
       [](const S& s, C) { return Json(s.agent.cameraHeight); }},
      {"runner.map.freeSpace.agentRadius", "sim.agent.radius",
       [](const S& s, C) { return Json(s.agent.radius); }},
      {"runner.controller.turnDeg", "sim.actuation.turnDeg",
       [](const S& s, C) { return Json(s.actuation.turnDeg); }},
      {"sim.navGrid.agentRadius", "sim.agent.radius",
       [](const S& s, C) { return Json(s.agent.radius); }},
      {"sim.navGrid.agentHeight", "sim.agent.height",
       [](const S& s, C) { return Json(s.agent.height); }},
  };
  return list;
}

/// The object holding the last part of `path`, or null where a part is missing or no object.
Json* parentOf(Json& root, const std::string& path, std::string& leaf) {
  Json* at = &root;
  std::size_t from = 0;
  for (std::size_t dot; (dot = path.find('.', from)) != std::string::npos; from = dot + 1) {
    if (!at->is_object()) return nullptr;
    auto it = at->find(path.substr(from, dot - from));
    if (it == at->end()) return nullptr;
    at = &*it;
  }
  leaf = path.substr(from);
  return at->is_object() ? at : nullptr;
}

bool same(const Json& a, const Json& b) {
  if (a.is_number() && b.is_number()) return a.get<double>() == b.get<double>();
  return a == b;
}

}  // namespace

std::vector<RetiredField> takeRetiredFields(Json& root) {
  std::vector<RetiredField> out;
  for (const Retired& r : retired()) {
    std::string leaf;
    Json* parent = parentOf(root, r.path, leaf);
    if (!parent) continue;
    auto it = parent->find(leaf);
    if (it == parent->end()) continue;
    out.push_back({r.path, *it});
    parent->erase(it);
  }
  return out;
}

std::vector<std::string> retiredFieldWarnings(const std::vector<RetiredField>& removed,
                                              const sim::SimConfig& sim,
                                              localization::PoseCondition condition,
                                              const std::string& file) {
  std::vector<std::string> out;
  for (const RetiredField& f : removed)
    for (const Retired& r : retired()) {
      if (f.path != r.path) continue;
      const Json used = r.used(sim, condition);
      if (!same(f.value, used))
        out.push_back(filePrefix(file) + f.path + ": " + f.value.dump() +
                      " is no longer read; the run uses " + r.source + " (" + used.dump() + ")");
    }
  return out;
}

}  // namespace toponav::experiment
