// The report figures render offscreen to non-empty PNG and PDF files from constructed results,
// and refuse (without crashing) when there is nothing to draw.
#include <gtest/gtest.h>

#include <QImage>
#include <filesystem>
#include <utility>

#include "tests/temp_dir.h"
#include "widgets/report_figures.h"

using namespace toponav;
using namespace toponav::experiment;
namespace fs = std::filesystem;

namespace {

std::vector<CellResult> constructed() {
  std::vector<CellResult> out;
  int i = 0;
  for (Condition c : {Condition::GtPose, Condition::Full, Condition::RandomMacro})
    for (TaskType t : {TaskType::One, TaskType::ThreeTerminal}) {
      CellResult r;
      r.cell.condition = c;
      r.cell.task = t;
      for (int e = 0; e < 6; ++e) {
        EpisodeRecord rec;
        rec.success = (e + i) % 3 != 0;
        rec.genuine = rec.success && e % 2 == 0;
        rec.actions = 200 * (e + 1) * (i + 1);
        r.episodes.push_back(rec);
      }
      ++i;
      out.push_back(r);
    }
  return out;
}

// One folder per test: ctest runs the test cases of this file in parallel processes.
fs::path outDir(const char* test) { return test::freshTempDir(std::string("figures_") + test); }

void expectFiles(const fs::path& base) {
  for (const char* ext : {".png", ".pdf"}) {
    const fs::path p = base.string() + ext;
    ASSERT_TRUE(fs::exists(p)) << p;
    EXPECT_GT(fs::file_size(p), 1000u) << p;
  }
  QImage img(QString::fromStdString(base.string() + ".png"));
  ASSERT_FALSE(img.isNull());
  // Something was drawn: not a single colour.
  const QRgb first = img.pixel(0, 0);
  bool varied = false;
  for (int y = 0; y < img.height() && !varied; y += 7)
    for (int x = 0; x < img.width() && !varied; x += 7) varied = img.pixel(x, y) != first;
  EXPECT_TRUE(varied);
}

}  // namespace

TEST(ReportFigures, SuccessAndActionsFiguresRender) {
  widgets::ensureGuiApplication();
  const fs::path d = outDir("bars");
  const auto cells = constructed();
  QString error;
  EXPECT_TRUE(widgets::saveSuccessFigure(tabulate(cells),
                                         QString::fromStdString((d / "success").string()), &error))
      << error.toStdString();
  expectFiles(d / "success");
  EXPECT_TRUE(
      widgets::saveActionsFigure(cells, QString::fromStdString((d / "actions").string()), &error))
      << error.toStdString();
  expectFiles(d / "actions");
  EXPECT_FALSE(
      widgets::saveSuccessFigure({}, QString::fromStdString((d / "none").string()), &error));
  EXPECT_FALSE(error.isEmpty());
  EXPECT_FALSE(fs::exists(d / "none.png"));
}

TEST(ReportFigures, EpisodeFigureRenders) {
  widgets::ensureGuiApplication();
  const fs::path d = outDir("episode");
  EpisodeTrace t;
  t.rgbWidth = t.rgbHeight = 32;
  for (int i = 0; i < 32 * 32; ++i) t.rgb.insert(t.rgb.end(), {std::uint8_t(i % 256), 90, 200});
  t.planWidth = 40;
  t.planHeight = 30;
  t.plan.assign(40 * 30, 255);
  for (int x = 0; x < 40; ++x) t.plan[x] = 0;
  t.planOriginX = -1;
  t.planOriginZ = -1;
  t.planCellSize = 0.1;
  for (int s = 0; s < 50; ++s) {
    t.trueWorld.emplace_back(0.04 * s, 0.02 * s, 0.0);
    t.estWorld.emplace_back(0.045 * s, 0.02 * s + 0.01 * s, 0.01 * s);
    t.posError.push_back(0.01 * s);
    t.yawErrorDeg.push_back(0.5 * s - 5);
  }
  t.targets.push_back({2.0, 1.0});
  QString error;
  EXPECT_TRUE(
      widgets::saveEpisodeFigure(t, QString::fromStdString((d / "episode").string()), &error))
      << error.toStdString();
  expectFiles(d / "episode");
  EpisodeTrace empty;
  EXPECT_FALSE(
      widgets::saveEpisodeFigure(empty, QString::fromStdString((d / "e").string()), &error));
}

// The map panel is shaped like the home and spans it with equal metres per pixel both ways
// (it used to squeeze an 8 m deep home into a 27 m tall axis).
TEST(ReportFigures, EpisodeMapPanelFitsTheHomeWithEqualAxes) {
  widgets::ensureGuiApplication();
  const fs::path d = outDir("episode_fit");
  for (const auto& [cols, rows] :
       {std::pair{40, 30}, std::pair{80, 30}, std::pair{120, 20}, std::pair{20, 60}}) {
    EpisodeTrace t;
    t.rgbWidth = t.rgbHeight = 16;
    t.rgb.assign(16 * 16 * 3, 128);
    t.planWidth = cols;
    t.planHeight = rows;
    t.plan.assign(std::size_t(cols) * rows, 255);
    t.planOriginX = 2;
    t.planOriginZ = -3;
    t.planCellSize = 0.1;
    for (int s = 0; s < 10; ++s) {
      t.trueWorld.emplace_back(2.5 + 0.1 * s, -2.5, 0.0);
      t.estWorld.emplace_back(2.5 + 0.1 * s, -2.4, 0.0);
      t.posError.push_back(0.1);
      t.yawErrorDeg.push_back(0);
    }
    widgets::EpisodeFigureLayout l;
    QString error;
    ASSERT_TRUE(widgets::saveEpisodeFigure(
        t, QString::fromStdString((d / ("e" + std::to_string(cols))).string()), &error, &l))
        << error.toStdString();
    const double w = 0.1 * cols, h = 0.1 * rows;
    const double spanX = l.mapX1 - l.mapX0, spanZ = l.mapZ1 - l.mapZ0;
    SCOPED_TRACE(std::to_string(cols) + "x" + std::to_string(rows));
    EXPECT_NEAR(spanX / l.mapWidthPx, spanZ / l.mapHeightPx, 0.01 * spanX / l.mapWidthPx);
    EXPECT_GE(spanX, w - 1e-9);
    EXPECT_GE(spanZ, h - 1e-9);
    // The home fills the panel: the longer-than-needed axis is at most a few percent longer
    // (pixel rounding), unless the panel width hit its bounds.
    const double wanted = l.mapHeightPx * w / h;
    const bool bounded = wanted < widgets::kMinMapPanelWidth || wanted > widgets::kMaxMapPanelWidth;
    if (!bounded) {
      EXPECT_LE(spanX, 1.05 * w);
      EXPECT_LE(spanZ, 1.05 * h);
    }
    EXPECT_LE(l.mapX0, 2 + 1e-9);
    EXPECT_GE(l.mapX1, 2 + w - 1e-9);
  }
}

TEST(ReportFigures, LearningCurveFigureRenders) {
  widgets::ensureGuiApplication();
  const fs::path d = outDir("curve");
  std::vector<TrainRow> rows;
  for (int e = 1; e <= 40; ++e) {
    TrainRow r;
    r.episode = e;
    r.success = e % 4 != 0;
    r.genuine = r.success && e > 20;
    r.actions = 4000 / e + 50;
    r.temperature = 0.3 / e;
    if (e % 10 == 0) r.evalSuccess = 1.0, r.evalGenuine = e / 40.0;
    rows.push_back(r);
  }
  QString error;
  ASSERT_TRUE(widgets::saveLearningCurveFigure(
      rows, 5, "constructed run", QString::fromStdString((d / "curve").string()), &error))
      << error.toStdString();
  expectFiles(d / "curve");
  EXPECT_FALSE(widgets::saveLearningCurveFigure(
      {}, 5, "empty", QString::fromStdString((d / "none").string()), &error));
  EXPECT_TRUE(error.contains("nothing to draw")) << error.toStdString();
  EXPECT_FALSE(fs::exists(d / "none.png"));
}
