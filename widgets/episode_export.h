#pragma once
// What the workbench shows, kept as files (docs/workbench.md, "Export"): each dock as PNG and
// PDF, the episode so far as CSV and as the paper's single-episode figure. The window keeps the
// episode's steps in an EpisodeHistory, accumulated from the snapshots' samples.

#include <QImage>
#include <QString>
#include <QStringList>
#include <vector>

#include "core/experiment/episode_trace.h"
#include "widgets/snapshot.h"

class QCustomPlot;
class QWidget;

namespace toponav::widgets {

class MainWindow;
class MapView;

/// Every step of the shown episode (step 0 first), from the snapshots' samples; a snapshot of
/// another episode starts it afresh.
class EpisodeHistory {
 public:
  void add(const FrameSnapshot& s);
  const std::vector<StepSample>& steps() const { return steps_; }

 private:
  int episode_ = -1;
  std::vector<StepSample> steps_;
};

/// A header and one row per step: poses in the world frame (metres, degrees), the errors in the
/// start-aligned frame, the filter's σ, the measurement and its gate decision, NEES and NIS
/// (empty where undefined).
QString episodeCsv(const std::vector<StepSample>& steps);
/// Writes it to `path` atomically; false with *error set naming the file if it cannot.
bool saveEpisodeCsv(const std::vector<StepSample>& steps, const QString& path, QString* error);

/// The single-episode figure's data (widgets/report_figures) from the newest snapshot and the
/// history: its frame, floor plan and targets, and the paths and errors of every step.
experiment::EpisodeTrace traceOf(const FrameSnapshot& s, const std::vector<StepSample>& steps);

/// Each writes PNG or PDF by the suffix of `path` (".png" / ".pdf"); false with *error set
/// naming the file if it cannot. A widget's PNG is its on-screen pixels, its PDF is vector.
bool saveImage(const QImage& image, const QString& path, QString* error);
bool saveWidget(QWidget& widget, const QString& path, QString* error);
bool savePlot(QCustomPlot& plot, const QString& path, QString* error);
/// The map as a figure: the view's width, the legend above the plan at the plan's aspect.
bool saveMap(const MapView& map, const QString& path, QString* error);

/// The files exportAll writes into a folder, in order.
QStringList exportFileNames();
/// Writes every dock and the episode into `dir` (created if missing): onboard, map, each drift
/// row, the summary figure (episode.png / .pdf) and episode.csv. False with *error set if there
/// is no episode yet or a file cannot be written; `written` lists what was written.
bool exportAll(MainWindow& window, const QString& dir, QStringList* written, QString* error);

}  // namespace toponav::widgets
