// Sessions on the command line: `toponav episode --session FILE` runs a session's episodes (and
// records them with --record), `toponav replay FILE` checks a recording against a fresh
// re-simulation (--check) and exports it (--csv).
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "core/common/check.h"
#include "core/experiment/metrics.h"
#include "core/experiment/results_table.h"
#include "core/session/recording.h"
#include "core/session/session.h"
#include "core/session/session_run.h"

namespace toponav::app {

namespace fs = std::filesystem;

int runSessionEpisodes(const std::string& file, const std::string& out, const std::string& record,
                       bool trace, int dumpExplored) {
  if (trace && out.empty()) throw LoadError("", "--trace", "needs --out");
  if (dumpExplored > 0 && out.empty()) throw LoadError("", "--dump-explored", "needs --out");
  const session::LoadedSession ls = session::loadSession(file);
  for (const auto& w : ls.warnings) std::cerr << "warning: " << w << "\n";
  std::ofstream lines;
  if (!out.empty()) {
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec) throw LoadError(out, "", "cannot create directory: " + ec.message());
    lines.open(fs::path(out) / "episodes.jsonl");
    if (!lines) throw LoadError((fs::path(out) / "episodes.jsonl").string(), "", "cannot write");
  }
  session::SessionRun run(ls);
  std::unique_ptr<session::RecordingWriter> writer;
  if (!record.empty()) {
    writer = std::make_unique<session::RecordingWriter>(record, ls.session, file);
    for (const auto& e : ls.session.tuning) writer->appendTuning(e);
  }
  std::vector<experiment::EpisodeRecord> records;
  for (int i = 0; i < ls.session.episodes; ++i) {
    run.beginEpisode(i);
    if (writer) writer->append(run.last());
    EpisodeOutputs outputs(out, run.episodeSeed(), trace, dumpExplored);
    while (run.step()) {
      if (writer) writer->append(run.last());
      outputs.step(run.runner());
    }
    outputs.end(run.runner());
    const auto& r = run.runner().record();
    if (writer) writer->endEpisode(i, toJson(r));
    if (lines.is_open()) lines << toJson(r).dump() << '\n' << std::flush;
    records.push_back(r);
    std::cerr << "episode " << (i + 1) << "/" << ls.session.episodes << " seed " << r.seed << ": "
              << (r.genuine   ? "genuine"
                  : r.success ? "success"
                              : "failure")
              << ", " << r.actions << " actions, " << r.macros << " macros, hash " << std::hex
              << run.last().hash << std::dec << "\n";
  }
  const auto s = experiment::summarize(records);
  std::cout << std::fixed << std::setprecision(2) << "session "
            << (ls.session.name.empty() ? fs::path(file).stem().string() : ls.session.name) << ": "
            << s.episodes << " episodes, success " << 100 * s.successRate << " %, genuine "
            << 100 * s.genuineRate << " %, actions (median) "
            << experiment::fixedText(s.actionsMedian, 2) << ", pos RMSE " << s.posRmseMedian
            << " m, yaw RMSE " << s.yawRmseMedian << " deg\n";
  if (writer) std::cout << "recorded " << writer->path() << "\n";
  return 0;
}

Command addReplay(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "replay", "Check a recording against a fresh re-simulation, or export it as CSV");
  struct Opts {
    std::string file, csv;
    bool check = false;
  };
  auto o = std::make_shared<Opts>();
  sub->add_option("file", o->file,
                  "a recording (written by episode --session ... --record), or a session file "
                  "whose \"recording\" names one")
      ->required();
  sub->add_flag("--check", o->check,
                "re-simulate and compare every step's hash; exit 1 on divergence");
  sub->add_option("--csv", o->csv, "write one CSV row per recorded step to this file");
  return {sub, [o] {
            std::string path = o->file;
            if (fs::path(path).extension() == ".json") {
              const session::LoadedSession ls = session::loadSession(path);
              if (ls.session.recording.empty())
                throw LoadError(path, "recording", "this session names no recording");
              path = session::resolveSessionPath(path, ls.session.recording);
            }
            const session::Recording rec = session::readRecording(path);
            for (const auto& w : rec.warnings) std::cerr << "warning: " << w << "\n";
            std::cout << "recording " << path << ": " << rec.steps.size() << " steps, "
                      << rec.episodeRecords.size() << " finished episodes, "
                      << rec.session.tuning.size() << " tuning events\n";
            if (!o->csv.empty()) {
              std::ofstream csv(o->csv);
              if (!csv) throw LoadError(o->csv, "", "cannot write");
              session::exportCsv(rec, csv);
              std::cout << "wrote " << o->csv << "\n";
            }
            if (!o->check) return 0;
            const session::ReplayReport rep = session::replayCheck(rec);
            if (!rep.identical) {
              std::cout << "replay DIVERGED after " << rep.steps
                        << " identical steps: " << rep.divergence << "\n";
              return 1;
            }
            std::cout << "replay identical: " << rep.episodes << " episodes, " << rep.steps
                      << " steps\n";
            return 0;
          }};
}

}  // namespace toponav::app
