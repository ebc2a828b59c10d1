#pragma once
// Error policy (DESIGN.md, convention 6):
//  - TOPONAV_ASSERT for programmer bugs: aborts with file:line and the condition.
//  - LoadError (via loadError) for bad files and configs: names the file, the line or field,
//    and what was expected. Callers at the top (CLI, worker bridge) turn it into a message.
//  - A rejected runtime request returns false and logs; it does not throw.

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>

namespace toponav {

/// "file: " to start a message about `file`, or nothing for text that came from no file (an
/// option, a string): a made-up name would only send the user looking for it.
inline std::string filePrefix(const std::string& file) { return file.empty() ? file : file + ": "; }

/// A file or config could not be read. what() is complete: "<file>: <where>: <problem>" (the
/// file left out when there is none).
class LoadError : public std::runtime_error {
 public:
  LoadError(std::string file, std::string where, const std::string& problem)
      : std::runtime_error(compose(file, where, problem)),
        file_(std::move(file)),
        where_(std::move(where)) {}
  const std::string& file() const { return file_; }
  /// Line ("line 12"), element or field path ("agent.radius").
  const std::string& where() const { return where_; }

 private:
  static std::string compose(const std::string& f, const std::string& w, const std::string& p) {
    return filePrefix(f) + (w.empty() ? w : w + ": ") + p;
  }
  std::string file_, where_;
};

[[noreturn]] inline void assertFail(const char* cond, const char* file, int line,
                                    const std::string& msg) {
  std::fprintf(stderr, "toponav: internal error at %s:%d: assertion '%s' failed%s%s\n", file, line,
               cond, msg.empty() ? "" : ": ", msg.c_str());
  std::abort();
}

}  // namespace toponav

#define TOPONAV_ASSERT(cond)                                                      \
  do {                                                                            \
    if (!(cond)) ::toponav::assertFail(#cond, __FILE__, __LINE__, std::string()); \
  } while (0)

#define TOPONAV_ASSERT_MSG(cond, streamed)                                 \
  do {                                                                     \
    if (!(cond)) {                                                         \
      std::ostringstream toponav_os_;                                      \
      toponav_os_ << streamed;                                             \
      ::toponav::assertFail(#cond, __FILE__, __LINE__, toponav_os_.str()); \
    }                                                                      \
  } while (0)
