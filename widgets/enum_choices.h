#pragma once
// An enum's names (its EnumNames table, in table order) as a QStringList: the one list every
// combo box and option help of the workbench takes its choices from.

#include <QString>
#include <QStringList>
#include <string>

#include "core/common/json_util.h"

namespace toponav::widgets {

template <class E>
QStringList enumChoices() {
  QStringList out;
  for (const std::string& n : enumNames<E>()) out << QString::fromStdString(n);
  return out;
}

}  // namespace toponav::widgets
