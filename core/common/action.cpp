#include "core/common/action.h"

#include "core/common/check.h"

namespace toponav {

char actionChar(Action a) {
  switch (a) {
    case Action::MoveForward:
      return 'F';
    case Action::TurnLeft:
      return 'L';
    case Action::TurnRight:
      return 'R';
    case Action::Found:
      return 'D';
  }
  TOPONAV_ASSERT_MSG(false, "invalid Action value " << static_cast<int>(a));
}

bool actionFromChar(char c, Action& out) {
  switch (c) {
    case 'F':
      out = Action::MoveForward;
      return true;
    case 'L':
      out = Action::TurnLeft;
      return true;
    case 'R':
      out = Action::TurnRight;
      return true;
    case 'D':
      out = Action::Found;
      return true;
    default:
      return false;
  }
}

std::vector<Action> parseActions(const std::string& chars, const std::string& file) {
  std::vector<Action> out;
  out.reserve(chars.size());
  for (std::size_t i = 0; i < chars.size(); ++i) {
    Action a;
    if (!actionFromChar(chars[i], a)) {
      const unsigned char c = static_cast<unsigned char>(chars[i]);
      const std::string shown =
          (c >= 32 && c < 127) ? "'" + std::string(1, chars[i]) + "'" : "byte " + std::to_string(c);
      throw LoadError(file, "action " + std::to_string(i + 1),
                      "unknown action " + shown + ", expected one of F, L, R, D");
    }
    out.push_back(a);
  }
  return out;
}

std::string actionString(const std::vector<Action>& actions) {
  std::string s;
  s.reserve(actions.size());
  for (Action a : actions) s.push_back(actionChar(a));
  return s;
}

}  // namespace toponav
