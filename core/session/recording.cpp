#include "core/session/recording.h"

#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <ostream>

#include "core/common/check.h"
#include "core/common/parse_digits.h"

namespace toponav::session {

namespace fs = std::filesystem;

namespace {

// 2: nees, nis, recovered (schema 1 recordings read with NaN / false there).
constexpr int kRecordingSchema = 2;

const char* kCreate = R"(
CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE steps(episode INTEGER, step INTEGER, action TEXT,
  true_x REAL, true_z REAL, true_yaw REAL, est_x REAL, est_z REAL, est_yaw REAL,
  c00 REAL, c01 REAL, c02 REAL, c10 REAL, c11 REAL, c12 REAL, c20 REAL, c21 REAL, c22 REAL,
  measured INTEGER, accepted INTEGER, matches INTEGER, found TEXT, macro_target INTEGER,
  progress INTEGER, map_nodes INTEGER, map_objects INTEGER, new_objects TEXT,
  collided INTEGER, hash TEXT, nees REAL, nis REAL, recovered INTEGER,
  PRIMARY KEY(episode, step));
CREATE TABLE tuning(episode INTEGER, step INTEGER, tuning TEXT NOT NULL);
CREATE TABLE episodes(episode INTEGER PRIMARY KEY, record TEXT NOT NULL);
)";

/// A prepared statement, finalized on scope exit.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql, const std::string& file) : db_(db), file_(file) {
    if (sqlite3_prepare_v2(db, sql, -1, &st_, nullptr) != SQLITE_OK)
      throw LoadError(file_, "", std::string("SQLite: ") + sqlite3_errmsg(db));
  }
  ~Statement() { sqlite3_finalize(st_); }
  sqlite3_stmt* get() { return st_; }
  void bind(int i, double v) { sqlite3_bind_double(st_, i, v); }
  /// NULL for NaN (SQLite stores NaN as NULL anyway; this says so).
  void bindReal(int i, double v) {
    if (std::isnan(v))
      sqlite3_bind_null(st_, i);
    else
      sqlite3_bind_double(st_, i, v);
  }
  bool isNull(int c) { return sqlite3_column_type(st_, c) == SQLITE_NULL; }
  void bind(int i, long long v) { sqlite3_bind_int64(st_, i, v); }
  void bind(int i, const std::string& v) {
    sqlite3_bind_text(st_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
  }
  void run() {
    if (sqlite3_step(st_) != SQLITE_DONE)
      throw LoadError(file_, "", std::string("SQLite write failed: ") + sqlite3_errmsg(db_));
  }
  bool next() {
    const int rc = sqlite3_step(st_);
    if (rc == SQLITE_ROW) return true;
    if (rc != SQLITE_DONE)
      throw LoadError(file_, "", std::string("SQLite read failed: ") + sqlite3_errmsg(db_));
    return false;
  }
  double real(int c) { return sqlite3_column_double(st_, c); }
  long long integer(int c) { return sqlite3_column_int64(st_, c); }
  /// Column c as an I; a value that does not fit (an edited row) is a LoadError naming `field`.
  template <class I>
  I integerAs(int c, const char* field) {
    const long long v = integer(c);
    const auto lo = static_cast<long long>(std::numeric_limits<I>::min());
    const auto hi = static_cast<long long>(std::numeric_limits<I>::max());
    if (v < lo || v > hi)
      throw LoadError(file_, field,
                      "expected an integer within " + std::to_string(lo) + ".." +
                          std::to_string(hi) + ", got " + std::to_string(v));
    return static_cast<I>(v);
  }
  std::string text(int c) {
    const auto* t = sqlite3_column_text(st_, c);
    return t ? reinterpret_cast<const char*>(t) : "";
  }

 private:
  sqlite3* db_;
  std::string file_;
  sqlite3_stmt* st_ = nullptr;
};

/// Empty for NaN (pandas and Matlab read an empty field as missing).
std::string csvReal(double v) {
  if (std::isnan(v)) return "";
  std::ostringstream s;
  s << std::setprecision(9) << v;
  return s.str();
}

std::string hex(std::uint64_t h) {
  std::ostringstream s;
  s << std::hex << std::setw(16) << std::setfill('0') << h;
  return s.str();
}

std::uint64_t unhex(const std::string& s, const std::string& file) {
  try {
    std::size_t used = 0;
    const std::uint64_t v = std::stoull(s, &used, 16);
    if (used == s.size()) return v;
  } catch (const std::exception&) {
  }
  throw LoadError(file, "steps.hash", "expected 16 hex digits, got '" + s + "'");
}

}  // namespace

RecordingWriter::RecordingWriter(const std::string& path, const Session& session,
                                 const std::string& sessionFile)
    : path_(path) {
  if (fs::exists(path))
    throw LoadError(path, "", "recording exists already; choose another file or remove it");
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
      SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw LoadError(path, "", "cannot create recording: " + msg);
  }
  // WAL: every committed step survives a kill of this process; NORMAL skips the fsync per
  // commit (a power cut may lose the last steps, a crash does not).
  exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;");
  exec("BEGIN;");
  exec(kCreate);
  Statement st(db_, "INSERT INTO meta(key, value) VALUES(?, ?);", path_);
  const std::pair<std::string, std::string> rows[] = {
      {"format", "toponav recording"},
      {"schema", std::to_string(kRecordingSchema)},
      {"session", sessionToJson(session).dump()},
      {"session_file", sessionFile.empty()
                           ? std::string()
                           : fs::absolute(sessionFile).lexically_normal().string()}};
  for (const auto& [k, v] : rows) {
    sqlite3_reset(st.get());
    st.bind(1, k);
    st.bind(2, v);
    st.run();
  }
  exec("COMMIT;");
}

RecordingWriter::~RecordingWriter() { sqlite3_close(db_); }

void RecordingWriter::exec(const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    throw LoadError(path_, "", "SQLite: " + msg);
  }
}

void RecordingWriter::append(const StepRecord& r) {
  Statement st(
      db_,
      "INSERT INTO steps VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?);",
      path_);
  int i = 1;
  st.bind(i++, static_cast<long long>(r.episode));
  st.bind(i++, static_cast<long long>(r.step));
  st.bind(i++, std::string(1, r.action));
  for (const Pose2* p : {&r.truth, &r.estimate}) {
    st.bind(i++, p->x());
    st.bind(i++, p->z());
    st.bind(i++, p->yaw());
  }
  for (double c : r.covariance) st.bind(i++, c);
  st.bind(i++, static_cast<long long>(r.measured));
  st.bind(i++, static_cast<long long>(r.accepted));
  st.bind(i++, static_cast<long long>(r.matches));
  st.bind(i++, r.found);
  st.bind(i++, static_cast<long long>(r.macroTarget));
  st.bind(i++, static_cast<long long>(r.progress));
  st.bind(i++, static_cast<long long>(r.mapNodes));
  st.bind(i++, static_cast<long long>(r.mapObjects));
  st.bind(i++, r.newObjects);
  st.bind(i++, static_cast<long long>(r.collided));
  st.bind(i++, hex(r.hash));
  st.bindReal(i++, r.nees);
  st.bindReal(i++, r.nis);
  st.bind(i++, static_cast<long long>(r.recovered));
  st.run();  // autocommit: one transaction per step
}

void RecordingWriter::appendTuning(const TuningEvent& e) {
  Statement st(db_, "INSERT INTO tuning VALUES(?, ?, ?);", path_);
  st.bind(1, static_cast<long long>(e.episode));
  st.bind(2, static_cast<long long>(e.step));
  st.bind(3, toJson(e.tuning).dump());
  st.run();
}

void RecordingWriter::endEpisode(int episode, const Json& record) {
  Statement st(db_, "INSERT OR REPLACE INTO episodes VALUES(?, ?);", path_);
  st.bind(1, static_cast<long long>(episode));
  st.bind(2, record.dump());
  st.run();
}

namespace {

/// The meta table's schema number, after checking that this is a recording at all.
int readSchema(const Json& meta, const std::string& path) {
  if (meta.value("format", "") != "toponav recording")
    throw LoadError(path, "meta.format", "not a toponav recording");
  const std::string text = meta.value("schema", "0");
  const int schema = parseDigits(text, 3).value_or(0);
  if (schema < 1 || schema > kRecordingSchema)
    throw LoadError(path, "meta.schema",
                    "recording schema " + meta.value("schema", "?") +
                        " is not one this toponav reads (" + std::to_string(kRecordingSchema) +
                        ")");
  return schema;
}

/// One row of the steps table, columns in the order writeStep binds them.
StepRecord readStep(Statement& st, int schema, const std::string& path) {
  StepRecord r;
  int c = 0;
  r.episode = st.integerAs<int>(c++, "steps.episode");
  r.step = st.integerAs<int>(c++, "steps.step");
  const std::string a = st.text(c++);
  r.action = a.empty() ? '-' : a[0];
  for (Pose2* p : {&r.truth, &r.estimate}) {
    const double x = st.real(c++), z = st.real(c++), yaw = st.real(c++);
    *p = Pose2(x, z, yaw);
  }
  for (double& v : r.covariance) v = st.real(c++);
  r.measured = st.integer(c++) != 0;
  r.accepted = st.integer(c++) != 0;
  r.matches = st.integerAs<int>(c++, "steps.matches");
  r.found = st.text(c++);
  r.macroTarget = st.integerAs<std::uint32_t>(c++, "steps.macro_target");
  r.progress = st.integerAs<int>(c++, "steps.progress");
  r.mapNodes = st.integerAs<int>(c++, "steps.map_nodes");
  r.mapObjects = st.integerAs<int>(c++, "steps.map_objects");
  r.newObjects = st.text(c++);
  r.collided = st.integer(c++) != 0;
  r.hash = unhex(st.text(c++), path);
  if (schema >= 2) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    r.nees = st.isNull(c) ? nan : st.real(c);
    ++c;
    r.nis = st.isNull(c) ? nan : st.real(c);
    ++c;
    r.recovered = st.integer(c++) != 0;
  }
  return r;
}

}  // namespace

Recording readRecording(const std::string& path) {
  if (!fs::exists(path)) throw LoadError(path, "", "recording not found");
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) {
    const std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw LoadError(path, "", "cannot open recording: " + msg);
  }
  struct Closer {
    sqlite3* db;
    ~Closer() { sqlite3_close(db); }
  } closer{db};
  Recording rec;
  rec.path = path;
  Json meta = Json::object();
  try {
    Statement st(db, "SELECT key, value FROM meta;", path);
    while (st.next()) meta[st.text(0)] = st.text(1);
  } catch (const LoadError&) {
    throw LoadError(path, "", "not a toponav recording (no meta table)");
  }
  const int schema = readSchema(meta, path);
  rec.sessionFile = meta.value("session_file", "");
  LoadedSession s = parseSession(meta.value("session", ""), rec.sessionFile);
  rec.session = std::move(s.session);
  rec.warnings = std::move(s.warnings);
  rec.session.tuning.clear();  // the table holds the events as the run made them
  {
    Statement st(db, "SELECT episode, step, tuning FROM tuning ORDER BY rowid;", path);
    while (st.next()) {
      TuningEvent e;
      e.episode = st.integerAs<int>(0, "tuning.episode");
      e.step = st.integerAs<int>(1, "tuning.step");
      JsonReadContext ctx;
      ctx.file = path;
      fromJson(parseJson(st.text(2), path), e.tuning, ctx, "tuning");
      rec.session.tuning.push_back(e);
    }
  }
  {
    Statement st(db, "SELECT * FROM steps ORDER BY episode, step;", path);
    while (st.next()) rec.steps.push_back(readStep(st, schema, path));
  }
  {
    Statement st(db, "SELECT episode, record FROM episodes ORDER BY episode;", path);
    while (st.next()) {
      rec.endedEpisodes.push_back(st.integerAs<int>(0, "episodes.episode"));
      rec.episodeRecords.push_back(parseJson(st.text(1), path));
    }
  }
  return rec;
}

void exportCsv(const Recording& rec, std::ostream& out) {
  out << "episode,step,action,true_x,true_z,true_yaw_deg,est_x,est_z,est_yaw_deg,var_x,var_z,"
         "var_yaw,measured,accepted,matches,found,macro_target,progress,map_nodes,map_objects,"
         "new_objects,collided,nees,nis,recovered\n"
      << std::setprecision(9);
  for (const StepRecord& r : rec.steps) {
    out << r.episode << ',' << r.step << ',' << r.action << ',' << r.truth.x() << ',' << r.truth.z()
        << ',' << rad2deg(r.truth.yaw()) << ',' << r.estimate.x() << ',' << r.estimate.z() << ','
        << rad2deg(r.estimate.yaw()) << ',' << r.covariance[0] << ',' << r.covariance[4] << ','
        << r.covariance[8] << ',' << r.measured << ',' << r.accepted << ',' << r.matches << ','
        << r.found << ',' << r.macroTarget << ',' << r.progress << ',' << r.mapNodes << ','
        << r.mapObjects << ",\"" << r.newObjects << "\"," << r.collided << ',' << csvReal(r.nees)
        << ',' << csvReal(r.nis) << ',' << r.recovered << '\n';
  }
}

}  // namespace toponav::session
