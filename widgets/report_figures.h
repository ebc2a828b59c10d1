#pragma once
// The experiment's figures, drawn offscreen with QCustomPlot and written as PNG and PDF (paper
// Fig. 2 and 3): (a) success per condition and task type, two-toned bars (light = success,
// solid = genuine success) with Wilson 95 % intervals; (b) elementary actions per successful
// episode (box plots, log scale); (c) one episode: onboard view, bird's-eye map with the true
// (solid) and estimated (dashed) path, position drift and heading error over the steps; and (d)
// a training run's learning curve.

#include <QString>
#include <vector>

#include "core/experiment/episode_trace.h"
#include "core/experiment/results_table.h"
#include "core/experiment/trainer.h"

namespace toponav::widgets {

/// Makes sure a QApplication exists (offscreen platform when there is no display); call from
/// the main thread before drawing. Kept for the process lifetime.
void ensureGuiApplication();

/// Each writes BASE.png and BASE.pdf; false (with *error set) if a file cannot be written or
/// there is nothing to draw.
bool saveSuccessFigure(const std::vector<experiment::TableRow>& rows, const QString& base,
                       QString* error = nullptr);
bool saveActionsFigure(const std::vector<experiment::CellResult>& cells, const QString& base,
                       QString* error = nullptr);
bool saveEpisodeFigure(const experiment::EpisodeTrace& trace, const QString& base,
                       QString* error = nullptr);
/// (d) a learning curve: training success and genuine success per `window` episodes with the
/// greedy evaluations, and the median elementary actions per window (log scale).
bool saveLearningCurveFigure(const std::vector<experiment::TrainRow>& rows, int window,
                             const QString& title, const QString& base, QString* error = nullptr);

}  // namespace toponav::widgets
