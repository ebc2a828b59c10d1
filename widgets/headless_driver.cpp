#include "widgets/headless_driver.h"

#include <QRegularExpression>
#include <QTimer>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/common/json_util.h"
#include "widgets/episode_export.h"
#include "widgets/main_window.h"
#include "widgets/tuning.h"
#include "widgets/tuning_panel.h"

namespace toponav::widgets {

namespace {

std::string fieldList(const Json& flat) {
  std::string names;
  for (auto it = flat.begin(); it != flat.end(); ++it) {
    std::string k = it.key().substr(1);
    std::replace(k.begin(), k.end(), '/', '.');
    names += (names.empty() ? "" : ", ") + k;
  }
  return names;
}

}  // namespace

QString parseTuneItems(const QStringList& items, std::vector<TuneAt>& out) {
  const Json fields = toJson(Tuning{}).flatten();
  const QRegularExpression form(R"(^([A-Za-z][A-Za-z0-9_.]*)=([-+0-9.eE]+)@(\d+)$)");
  for (const QString& t : items) {
    const QRegularExpressionMatch m = form.match(t);
    bool ok = m.hasMatch();
    TuneAt x;
    if (ok) {
      x.path = "/" + m.captured(1).replace('.', '/').toStdString();
      x.value = m.captured(2).toDouble(&ok);
      if (ok) x.step = m.captured(3).toInt(&ok);
    }
    if (!ok)
      return QStringLiteral("--tune '%1': expected PATH=VALUE@STEP, e.g. ekf.gateChi2=20@150")
          .arg(t);
    if (!fields.contains(x.path))
      return QStringLiteral("--tune '%1': no tuning field '%2'; fields: %3")
          .arg(t, m.captured(1), QString::fromStdString(fieldList(fields)));
    out.push_back(x);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const TuneAt& a, const TuneAt& b) { return a.step < b.step; });
  return {};
}

HeadlessDriver::HeadlessDriver(MainWindow& window, Plan plan, QObject* parent)
    : QObject(parent), window_(window), plan_(std::move(plan)) {}

void HeadlessDriver::start() {
  connect(&window_, &MainWindow::snapshotShown, this, &HeadlessDriver::onSnapshot);
  connect(&window_, &MainWindow::errorShown, this, [this](const QString& m) {
    std::fprintf(stderr, "toponav-workbench: %s\n", m.toLocal8Bit().constData());
    finish(1);
  });
  QTimer::singleShot(plan_.timeoutMs, this, [this] {
    std::fprintf(stderr, "toponav-workbench: not done after %d s\n", plan_.timeoutMs / 1000);
    finish(1);
  });
}

bool HeadlessDriver::applyTune(const TuneAt& x) {
  Json j = toJson(window_.tuningPanel()->tuning());
  // Whole numbers as integers: integer fields (steps) accept no fraction.
  if (x.value == std::floor(x.value))
    j[Json::json_pointer(x.path)] = static_cast<long long>(x.value);
  else
    j[Json::json_pointer(x.path)] = x.value;
  Tuning t;
  JsonReadContext ctx{"--tune", {}};
  try {
    fromJson(j, t, ctx);
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "toponav-workbench: %s\n", ex.what());
    return false;
  }
  window_.setTuning(t);
  return true;
}

void HeadlessDriver::onSnapshot() {
  const auto s = window_.lastSnapshot();
  if (done_ || !s || (waitingFor_ >= 0 && s->step < waitingFor_ && !s->finished)) return;
  while (nextTune_ < plan_.tunes.size() && plan_.tunes[nextTune_].step <= s->step)
    if (!applyTune(plan_.tunes[nextTune_++])) return finish(2);
  const int target = nextTune_ < plan_.tunes.size()
                         ? std::min(plan_.tunes[nextTune_].step, plan_.steps)
                         : plan_.steps;
  if (s->step < target && !s->finished) {
    waitingFor_ = target;
    emit window_.stepManyRequested(target - s->step);
  } else {
    // Let the docks lay out and repaint before grabbing.
    QTimer::singleShot(200, this, [this] { finish(0); });
  }
}

void HeadlessDriver::finish(int code) {
  if (done_) return;
  done_ = true;
  rc_ = code;
  if (!plan_.screenshot.isEmpty()) {  // also after an error: the image shows it
    rc_ = window_.saveScreenshot(plan_.screenshot) ? code : 1;
    if (rc_ == 0) std::printf("wrote %s\n", plan_.screenshot.toLocal8Bit().constData());
  }
  if (rc_ == 0 && !plan_.exportDir.isEmpty()) {
    rc_ = window_.exportAllTo(plan_.exportDir) ? 0 : 1;
    if (rc_ == 0)
      std::printf("exported %lld files into %s\n", static_cast<long long>(exportFileNames().size()),
                  plan_.exportDir.toLocal8Bit().constData());
  }
  emit finished(rc_);
}

}  // namespace toponav::widgets
