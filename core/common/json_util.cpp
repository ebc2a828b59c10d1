#include "core/common/json_util.h"

#include <algorithm>
#include <cstdio>
#include <fstream>

#include "core/common/files.h"
#include "core/common/log.h"

namespace toponav {

namespace detail {
std::string jsonTypeName(const Json& j) {
  switch (j.type()) {
    case Json::value_t::null:
      return "null";
    case Json::value_t::object:
      return "an object";
    case Json::value_t::array:
      return "an array";
    case Json::value_t::string:
      return "a string";
    case Json::value_t::boolean:
      return "a boolean";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
      return "an integer";
    case Json::value_t::number_float:
      return "a number";
    default:
      return "an unsupported value";
  }
}
}  // namespace detail

JsonReader::JsonReader(const Json& obj, std::string path, JsonReadContext& ctx)
    : obj_(obj), path_(std::move(path)), ctx_(ctx) {}

void JsonReader::finish() {
  for (auto it = obj_.begin(); it != obj_.end(); ++it) {
    if (std::find(seen_.begin(), seen_.end(), it.key()) != seen_.end()) continue;
    std::string msg = filePrefix(ctx_.file) + join(it.key().c_str()) + ": unknown field, ignored";
    TOPONAV_LOG_WARN("{}", msg);
    ctx_.warnings.push_back(std::move(msg));
  }
}

void JsonReader::typeError(const JsonReadContext& ctx, const std::string& path,
                           const char* expected, const Json& got) {
  throw LoadError(ctx.file, path.empty() ? "<root>" : path,
                  std::string("expected ") + expected + ", got " + detail::jsonTypeName(got));
}

void JsonReader::rangeError(const JsonReadContext& ctx, const std::string& path, const Range& range,
                            const Json& got) {
  std::string problem = range.text();
  throw LoadError(
      ctx.file, path.empty() ? "<root>" : path,
      (problem.empty() ? std::string("must be a finite number") : problem) + ", got " + got.dump());
}

Json parseJson(const std::string& text, const std::string& file) {
  // A JSON value takes up to 16 times its text in memory: configs and records are kilobytes.
  if (text.size() > kMaxTextFileBytes)
    throw LoadError(file, "",
                    "JSON text of " + mebibytes(text.size()) + ", above the " +
                        mebibytes(kMaxTextFileBytes) + " limit; not parsed");
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    // Byte offset -> line and column for a human.
    std::size_t line = 1, col = 1;
    const std::size_t upto = std::min<std::size_t>(e.byte, text.size());
    for (std::size_t i = 0; i + 1 < upto; ++i) {
      if (text[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    std::string what = e.what();
    const auto pos = what.find("syntax error");
    throw LoadError(file, "line " + std::to_string(line) + ", column " + std::to_string(col),
                    "invalid JSON: " + (pos == std::string::npos ? what : what.substr(pos)));
  } catch (const Json::exception& e) {
    // e.g. out_of_range 406, "number overflow parsing '1e999'": no byte offset to report.
    std::string what = e.what();
    const auto pos = what.find("] ");
    throw LoadError(file, "",
                    "invalid JSON: " + (pos == std::string::npos ? what : what.substr(pos + 2)));
  }
}

Json readJsonFile(const std::string& path) { return parseJson(readTextFile(path), path); }

void writeJsonFile(const std::string& path, const Json& j) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw LoadError(path, "", "cannot write file");
    out << j.dump(2) << "\n";
    out.flush();
    if (!out) throw LoadError(path, "", "write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw LoadError(path, "", "cannot replace file");
  }
}

}  // namespace toponav
