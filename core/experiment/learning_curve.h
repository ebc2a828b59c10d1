#pragma once
// The learning curve a training run writes (learning_curve.csv, one TrainRow per episode), read
// back and summarised in windows of episodes for the learning-curve figure and the docs' tables.

#include <string>
#include <vector>

#include "core/experiment/trainer.h"

namespace toponav::experiment {

/// The CSV's first line, as the trainer writes it.
const char* learningCurveHeader();

/// Reads learning_curve.csv. LoadError naming the file, the line and the column for a wrong
/// header, a missing field or a value that is not a number. Empty loss = NaN, empty evaluation
/// fields = -1 (no evaluation after that episode), as the trainer writes them.
std::vector<TrainRow> readLearningCurve(const std::string& path);

/// Consecutive training episodes summarised (the last window may be shorter).
struct CurveWindow {
  int firstEpisode = 0, lastEpisode = 0;  ///< 1-based, inclusive
  double success = 0, genuine = 0;        ///< fractions of the window's training episodes
  double medianActions = 0;               ///< over all of the window's episodes
  double temperature = 0;                 ///< of the window's last episode
};
/// Windows of `window` episodes (>= 1) in row order.
std::vector<CurveWindow> curveWindows(const std::vector<TrainRow>& rows, int window);

}  // namespace toponav::experiment
