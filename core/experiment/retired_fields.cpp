#include "core/experiment/retired_fields.h"

#include <string_view>

#include "core/common/check.h"

namespace toponav::experiment {

namespace {

// The target counts: the task (runner.task, or each cell's task) sets them.
constexpr const char* kTaskSource = "runner.task";

struct Retired {
  const char* path;    ///< below the file's root
  const char* source;  ///< the field the run uses instead
};

const Retired kRetired[] = {
    {"runner.localizer.condition", "runner.condition"},
    {"runner.localizer.forwardStep", "sim.actuation.forwardStep"},
    {"runner.localizer.turnDeg", "sim.actuation.turnDeg"},
    {"runner.localizer.cameraHeight", "sim.agent.cameraHeight"},
    {"runner.map.forwardStep", "sim.actuation.forwardStep"},
    {"runner.map.turnDeg", "sim.actuation.turnDeg"},
    {"runner.map.cameraHeight", "sim.agent.cameraHeight"},
    {"runner.map.freeSpace.cameraHeight", "sim.agent.cameraHeight"},
    {"runner.map.freeSpace.agentRadius", "sim.agent.radius"},
    {"runner.controller.turnDeg", "sim.actuation.turnDeg"},
    {"sim.navGrid.agentRadius", "sim.agent.radius"},
    {"sim.navGrid.agentHeight", "sim.agent.height"},
    {"runner.targets.numTargets", kTaskSource},
    {"training.dqn.network.numTargets", kTaskSource},
    {"trainer.dqn.network.numTargets", kTaskSource},  // an experiment config's trainer
};

/// "a.b.c" as a JSON pointer "/a/b/c".
Json::json_pointer pointer(const std::string& path) {
  std::string p = "/" + path;
  for (char& c : p)
    if (c == '.') c = '/';
  return Json::json_pointer(p);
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
  for (const Retired& r : kRetired) {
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

Json withoutRetiredFields(Json root) {
  takeRetiredFields(root);
  return root;
}

std::vector<std::string> retiredFieldWarnings(const std::vector<RetiredField>& removed,
                                              const sim::SimConfig& sim,
                                              localization::PoseCondition condition,
                                              std::optional<TaskType> task,
                                              const std::string& file) {
  std::vector<std::string> out;
  const std::string prefix = filePrefix(file);
  // What the run uses, where the retired copies' sources stand in a session.
  const Json used = {{"sim", toJson(sim)}, {"runner", {{"condition", enumName(condition)}}}};
  for (const RetiredField& f : removed)
    for (const Retired& r : kRetired) {
      if (f.path != r.path) continue;
      if (std::string_view(r.source) ==
          kTaskSource) {  // older files wrote the default 1 whatever the task
        const int count = task ? numTargets(*task) : 1;
        if (!same(f.value, Json(count)) && !same(f.value, Json(1)))
          out.push_back(prefix + f.path + ": " + f.value.dump() + " is no longer read; " +
                        (task ? std::string("the run uses runner.task (") + enumName(*task) + ", " +
                                    std::to_string(count) + " target(s))"
                              : std::string("each cell's task sets the target count")));
        continue;
      }
      const Json& value = used.at(pointer(r.source));
      if (!same(f.value, value))
        out.push_back(prefix + f.path + ": " + f.value.dump() +
                      " is no longer read; the run uses " + r.source + " (" + value.dump() + ")");
    }
  return out;
}

}  // namespace toponav::experiment
