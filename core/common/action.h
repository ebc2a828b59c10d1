#pragma once
// Elementary actions (paper §3.5): what the agent commands and the simulator executes. Lives in
// common/ because both the agent's stack (localization, control) and the simulator use it.

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "core/common/json_util.h"

namespace toponav {

enum class Action { MoveForward, TurnLeft, TurnRight, Found };

/// 'F', 'L', 'R', 'D' (D for "done": FOUND).
char actionChar(Action a);
/// Parses one action char; false for anything else.
bool actionFromChar(char c, Action& out);
/// Parses a string of action chars ("FFLRD"); LoadError naming the position of a bad char.
std::vector<Action> parseActions(const std::string& chars, const std::string& file = {});
std::string actionString(const std::vector<Action>& actions);

}  // namespace toponav

template <>
struct toponav::EnumNames<toponav::Action> {
  static constexpr std::array<std::pair<toponav::Action, const char*>, 4> table{
      {{toponav::Action::MoveForward, "forward"},
       {toponav::Action::TurnLeft, "left"},
       {toponav::Action::TurnRight, "right"},
       {toponav::Action::Found, "found"}}};
};
