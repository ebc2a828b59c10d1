// Bytes as a recording file → readRecording (SQLite, meta, the embedded session, tuning events,
// step rows, final records) and the CSV export: a LoadError is fine, anything else is not.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "core/common/check.h"
#include "core/session/recording.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/toponav_fuzz_rec_" + std::to_string(getpid()) + ".sqlite";
  // SQLite may leave a journal or WAL beside the file; a stale one would leak into the next input.
  for (const char* tail : {"", "-wal", "-shm", "-journal"}) std::remove((path + tail).c_str());
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const toponav::session::Recording rec = toponav::session::readRecording(path);
    std::ostringstream csv;
    toponav::session::exportCsv(rec, csv);
  } catch (const toponav::LoadError&) {
  }
  return 0;
}
