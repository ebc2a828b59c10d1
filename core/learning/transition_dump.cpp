#include "core/learning/transition_dump.h"

#include <cstring>
#include <map>
#include <sstream>

#include "core/common/check.h"
#include "core/common/files.h"

namespace toponav::learning {

namespace {

constexpr char kMagic[] = "toponav-transitions 1\n";
constexpr std::size_t kMagicLen = sizeof(kMagic) - 1;
// Bounds a reader trusts (far above anything a run writes).
constexpr std::uint32_t kMaxPatchSide = 1024, kMaxObjects = 100000, kMaxPatches = 64,
                        kMaxTargets = 64, kMaxText = 1 << 20, kMaxUpdates = 1 << 16;

void putBytes(std::ofstream& o, const void* p, std::size_t n) {
  o.write(static_cast<const char*>(p), static_cast<std::streamsize>(n));
}
template <class T>
void putLe(std::ofstream& o, T v) {  // little-endian, whatever the host
  unsigned char b[sizeof(T)];
  std::uint64_t u = 0;
  std::memcpy(&u, &v, sizeof(T));
  for (std::size_t i = 0; i < sizeof(T); ++i) b[i] = static_cast<unsigned char>(u >> (8 * i));
  putBytes(o, b, sizeof(T));
}
void putText(std::ofstream& o, const std::string& s) {
  putLe<std::uint32_t>(o, static_cast<std::uint32_t>(s.size()));
  putBytes(o, s.data(), s.size());
}

/// Reads from the file's bytes, naming the place of any problem.
class Cursor {
 public:
  Cursor(const std::string& path, const std::string& bytes) : path_(path), b_(bytes) {}
  [[noreturn]] void fail(const std::string& what) const {
    throw LoadError(path_, where_ + "byte " + std::to_string(pos_), what);
  }
  void setWhere(const std::string& w) { where_ = w.empty() ? "" : w + ", "; }
  bool atEnd() const { return pos_ >= b_.size(); }
  std::size_t pos() const { return pos_; }
  const char* take(std::size_t n) {
    if (b_.size() - pos_ < n) fail("truncated: expected " + std::to_string(n) + " more bytes");
    const char* p = b_.data() + pos_;
    pos_ += n;
    return p;
  }
  template <class T>
  T le() {
    const unsigned char* p = reinterpret_cast<const unsigned char*>(take(sizeof(T)));
    std::uint64_t u = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) u |= std::uint64_t(p[i]) << (8 * i);
    T v;
    std::memcpy(&v, &u, sizeof(T));
    return v;
  }
  std::uint32_t count(std::uint32_t max, const char* what) {
    const auto n = le<std::uint32_t>();
    if (n > max)
      fail(std::string(what) + ": " + std::to_string(n) + " is above the bound " +
           std::to_string(max));
    return n;
  }
  std::string text() {
    const std::uint32_t n = count(kMaxText, "text length");
    return std::string(take(n), n);
  }

 private:
  std::string path_, where_;
  const std::string& b_;
  std::size_t pos_ = 0;
};

StatePtr readState(Cursor& c, const std::map<std::uint64_t, PatchPtr>& patches) {
  auto s = std::make_shared<DecisionState>();
  const std::uint32_t n = c.count(kMaxObjects, "objects");
  s->objects.resize(n);
  for (auto& o : s->objects) {
    o.id = c.le<std::uint32_t>();
    const std::uint32_t np = c.count(kMaxPatches, "patches of an object");
    for (std::uint32_t k = 0; k < np; ++k) {
      const auto key = c.le<std::uint64_t>();
      const auto it = patches.find(key);
      if (it == patches.end()) c.fail("patch " + std::to_string(key) + " used before defined");
      o.patches.push_back(it->second);
    }
  }
  const std::uint32_t g = c.count(kMaxTargets, "progress length");
  for (std::uint32_t k = 0; k < g; ++k) s->progress.push_back(c.le<float>());
  s->step = c.le<std::int32_t>();
  return s;
}

}  // namespace

TransitionDumpWriter::TransitionDumpWriter(const std::string& path, const Json& header)
    : path_(path), out_(path, std::ios::binary | std::ios::trunc) {
  if (!out_) throw LoadError(path, "", "cannot write");
  putBytes(out_, kMagic, kMagicLen);
  putText(out_, header.dump());
}

TransitionDumpWriter::~TransitionDumpWriter() {
  if (!closed_) {
    try {
      close();
    } catch (const LoadError&) {
      // Destructor: the caller that cared called close() itself.
    }
  }
}

void TransitionDumpWriter::writeState(const DecisionState& s) {
  for (const auto& o : s.objects)
    for (const auto& p : o.patches) {
      if (fileKey_.count(p->key)) continue;
      const std::uint64_t key = fileKey_.size() + 1;
      fileKey_[p->key] = key;
      putBytes(out_, "P", 1);
      putLe<std::uint64_t>(out_, key);
      putLe<std::uint32_t>(out_, static_cast<std::uint32_t>(p->size));
      putBytes(out_, p->rgb.data(), p->rgb.size());
    }
}

void TransitionDumpWriter::add(const Transition& t, const TransitionMeta& m) {
  TOPONAV_ASSERT(!closed_ && t.state);
  writeState(*t.state);
  if (t.next) writeState(*t.next);
  putBytes(out_, "T", 1);
  auto state = [&](const DecisionState& s) {
    putLe<std::uint32_t>(out_, static_cast<std::uint32_t>(s.objects.size()));
    for (const auto& o : s.objects) {
      putLe<std::uint32_t>(out_, o.id);
      putLe<std::uint32_t>(out_, static_cast<std::uint32_t>(o.patches.size()));
      for (const auto& p : o.patches) putLe<std::uint64_t>(out_, fileKey_.at(p->key));
    }
    putLe<std::uint32_t>(out_, static_cast<std::uint32_t>(s.progress.size()));
    for (float g : s.progress) putLe<float>(out_, g);
    putLe<std::int32_t>(out_, s.step);
  };
  state(*t.state);
  putLe<std::int32_t>(out_, t.action);
  putLe<double>(out_, t.reward);
  putLe<std::uint8_t>(out_, t.done ? 1 : 0);
  putLe<std::int32_t>(out_, t.duration);
  putLe<std::uint8_t>(out_, t.next ? 1 : 0);
  if (t.next) state(*t.next);
  putLe<std::int32_t>(out_, m.episode);
  putLe<std::int32_t>(out_, m.macro);
  putLe<std::int32_t>(out_, m.progressIndex);
  putLe<std::uint32_t>(out_, static_cast<std::uint32_t>(m.targetIds.size()));
  for (auto id : m.targetIds) putLe<std::uint32_t>(out_, id);
  putText(out_, m.cause);
  putLe<std::uint32_t>(out_, static_cast<std::uint32_t>(m.targetDistances.size()));
  for (double d : m.targetDistances) putLe<double>(out_, d);
  putLe<std::uint32_t>(out_, static_cast<std::uint32_t>(m.losses.size()));
  for (double l : m.losses) putLe<double>(out_, l);
  ++count_;
}

void TransitionDumpWriter::close() {
  if (closed_) return;
  closed_ = true;
  putBytes(out_, "E", 1);
  putLe<std::uint64_t>(out_, count_);
  out_.close();
  if (!out_) throw LoadError(path_, "", "write failed");
}

TransitionDump readTransitionDump(const std::string& path, bool partial) {
  std::string bytes;
  if (!readFile(path, bytes)) throw LoadError(path, "", "cannot open transition dump");
  Cursor c(path, bytes);
  if (bytes.compare(0, kMagicLen, kMagic) != 0) c.fail("not a toponav transition dump");
  c.take(kMagicLen);
  TransitionDump d;
  const std::string head = c.text();
  try {
    d.header = Json::parse(head);
  } catch (const Json::parse_error& e) {
    c.fail(std::string("header: ") + e.what());
  }
  std::map<std::uint64_t, PatchPtr> patches;
  bool ended = false;
  auto readOne = [&]() {
    const char kind = *c.take(1);
    if (kind == 'P') {
      const auto key = c.le<std::uint64_t>();
      const std::uint32_t side = c.le<std::uint32_t>();
      if (side == 0 || side > kMaxPatchSide) c.fail("patch side " + std::to_string(side));
      const std::size_t n = std::size_t(side) * side * 3;
      const char* p = c.take(n);
      if (patches.count(key)) c.fail("patch " + std::to_string(key) + " defined twice");
      const auto* u = reinterpret_cast<const std::uint8_t*>(p);
      patches[key] = makePatch(std::vector<std::uint8_t>(u, u + n), static_cast<int>(side));
    } else if (kind == 'T') {
      DumpedTransition r;
      r.t.state = readState(c, patches);
      r.t.action = c.le<std::int32_t>();
      if (r.t.action < 0 || std::size_t(r.t.action) >= r.t.state->objects.size())
        c.fail("action " + std::to_string(r.t.action) + " is not an object of the state");
      r.t.reward = c.le<double>();
      r.t.done = c.le<std::uint8_t>() != 0;
      r.t.duration = c.le<std::int32_t>();
      if (c.le<std::uint8_t>()) r.t.next = readState(c, patches);
      r.meta.episode = c.le<std::int32_t>();
      r.meta.macro = c.le<std::int32_t>();
      r.meta.progressIndex = c.le<std::int32_t>();
      const std::uint32_t nt = c.count(kMaxTargets, "targets");
      for (std::uint32_t k = 0; k < nt; ++k) r.meta.targetIds.push_back(c.le<std::uint32_t>());
      r.meta.cause = c.text();
      const std::uint32_t nd = c.count(kMaxTargets, "target distances");
      for (std::uint32_t k = 0; k < nd; ++k) r.meta.targetDistances.push_back(c.le<double>());
      const std::uint32_t nl = c.count(kMaxUpdates, "updates");
      for (std::uint32_t k = 0; k < nl; ++k) r.meta.losses.push_back(c.le<double>());
      d.records.push_back(std::move(r));
    } else if (kind == 'E') {
      const auto n = c.le<std::uint64_t>();
      if (n != d.records.size())
        c.fail("end record counts " + std::to_string(n) + " transitions, the file holds " +
               std::to_string(d.records.size()));
      ended = true;
      if (!c.atEnd()) c.fail("bytes after the end record");
    } else {
      c.fail(std::string("unknown record type '") + kind + "'");
    }
  };
  while (!c.atEnd()) {
    c.setWhere("record " + std::to_string(d.records.size()));
    if (!partial) {
      readOne();
      continue;
    }
    try {  // a record adds to the dump only once it was read whole
      readOne();
    } catch (const LoadError& e) {
      if (std::string(e.what()).find("truncated") == std::string::npos) throw;
      return d;
    }
  }
  if (!ended && !partial) {
    c.setWhere("");
    c.fail("no end record: the run that wrote it did not finish (truncated)");
  }
  return d;
}

}  // namespace toponav::learning
