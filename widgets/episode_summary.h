#pragma once
// The Episode dock's text for one snapshot: run, step, progress, true and estimated pose, error
// and σ, the step's measurement, RMSE so far, map size. Apart from MainWindow so that it can be
// tested (and reused) without a window.

#include <QString>

#include "widgets/snapshot.h"

namespace toponav::widgets {

QString episodeSummaryHtml(const FrameSnapshot& s);

}  // namespace toponav::widgets
