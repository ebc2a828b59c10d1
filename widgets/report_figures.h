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
/// Where the single-episode figure put its map panel (tests): the figure's size, the panel's
/// plot area in pixels and the metres its axes span.
struct EpisodeFigureLayout {
  int width = 0, height = 0;
  int mapWidthPx = 0, mapHeightPx = 0;
  double mapX0 = 0, mapX1 = 0, mapZ0 = 0, mapZ1 = 0;
};
/// The map panel's plot area is this wide at least and at most (a very long or deep home).
constexpr int kMinMapPanelWidth = 120;
constexpr int kMaxMapPanelWidth = 1400;
bool saveEpisodeFigure(const experiment::EpisodeTrace& trace, const QString& base,
                       QString* error = nullptr, EpisodeFigureLayout* layout = nullptr);
/// (d) a learning curve: training success and genuine success per `window` episodes with the
/// greedy evaluations, and the median elementary actions per window (log scale).
bool saveLearningCurveFigure(const std::vector<experiment::TrainRow>& rows, int window,
                             const QString& title, const QString& base, QString* error = nullptr);

}  // namespace toponav::widgets
