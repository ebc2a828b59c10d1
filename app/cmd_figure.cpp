// toponav figure learning-curve: draws a training run's learning_curve.csv as PNG + PDF.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "core/experiment/learning_curve.h"
#include "widgets/report_figures.h"

namespace toponav::app {

namespace fs = std::filesystem;

int learningCurveFigure(const std::string& csv, int window, const std::string& title,
                        const std::string& base) {
  const auto rows = experiment::readLearningCurve(csv);
  if (window < 1) window = std::max(1, std::min(50, static_cast<int>(rows.size()) / 8));
  widgets::ensureGuiApplication();
  QString error;
  if (!widgets::saveLearningCurveFigure(rows, window, QString::fromStdString(title),
                                        QString::fromStdString(base), &error)) {
    std::cerr << "toponav: " << csv << ": " << error.toStdString() << "\n";
    return 1;
  }
  std::cout << "wrote " << base << ".png and .pdf (" << rows.size() << " episodes, windows of "
            << window << ")\n";
  return 0;
}

Command addFigure(CLI::App& app) {
  auto* sub = app.add_subcommand("figure", "Figures from saved results (PNG + PDF)");
  sub->require_subcommand(1);
  auto* curve = sub->add_subcommand(
      "learning-curve", "A training run's learning curve: success, genuine success, actions");
  auto path = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto title = std::make_shared<std::string>();
  auto window = std::make_shared<int>(0);
  curve->add_option("path", *path, "learning_curve.csv or the training output directory")
      ->required();
  curve->add_option("--out", *out, "output base name (default: next to the CSV)");
  curve->add_option("--title", *title, "figure title (default: the directory's name)");
  curve->add_option("--window", *window, "episodes per point (default: episodes / 8, at most 50)")
      ->check(CLI::Range(1, 100000));
  return {sub, [=] {
            fs::path csv = *path;
            if (fs::is_directory(csv)) csv /= "learning_curve.csv";
            const std::string base =
                out->empty() ? (csv.parent_path() / "learning_curve").string() : *out;
            const std::string t =
                title->empty() ? fs::absolute(csv).parent_path().filename().string() : *title;
            return learningCurveFigure(csv.string(), *window, t, base);
          }};
}

}  // namespace toponav::app
