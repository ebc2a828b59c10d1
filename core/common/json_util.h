#pragma once
// JSON for config structs. A config struct lists its fields once, in a `describe` function
//
//   template <class V> void describe(V& v, AgentConfig& c) {
//     v("radius", c.radius);   // metres
//     v("height", c.height);
//   }
//
// and gets toJson / fromJson for free: writing emits every field; reading keeps the default of a
// missing field, warns about an unknown field and rejects a wrong type with a LoadError naming
// the field's path ("agent.radius: expected a number, got a string"). Enums are written as
// names through an EnumNames<E> specialisation. A numeric field may declare its valid values as
// a third argument, `v("radius", c.radius, Range::above(0))` (core/common/range.h): reading
// checks it, checkRanges() checks a struct built in code, numericFields() lists every field.

#include <array>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/common/check.h"
#include "core/common/range.h"

namespace toponav {

using Json = nlohmann::json;

/// Specialise with `static constexpr std::array<std::pair<E, const char*>, N> table`.
template <class E>
struct EnumNames;

template <class E>
const char* enumName(E e) {
  for (const auto& [v, n] : EnumNames<E>::table)
    if (v == e) return n;
  return "?";
}

/// Every name of E, in table order (for choice lists).
template <class E>
std::vector<std::string> enumNames() {
  std::vector<std::string> out;
  for (const auto& [v, n] : EnumNames<E>::table) out.emplace_back(n);
  return out;
}

/// Parses an enum name; throws LoadError listing the accepted names.
template <class E>
E enumFromName(const std::string& name, const std::string& file = {},
               const std::string& where = {}) {
  std::string accepted;
  for (const auto& [v, n] : EnumNames<E>::table) {
    if (name == n) return v;
    accepted += (accepted.empty() ? "" : ", ") + std::string(n);
  }
  throw LoadError(file, where, "unknown value '" + name + "', expected one of: " + accepted);
}

namespace detail {
template <class T, class = void>
struct Describable : std::false_type {};
struct NullVisitor {
  template <class U>
  void operator()(const char*, U&) {}
  template <class U>
  void operator()(const char*, U&, const Range&) {}
};
template <class T>
struct Describable<
    T, std::void_t<decltype(describe(std::declval<NullVisitor&>(), std::declval<T&>()))>>
    : std::true_type {};
template <class T, class = void>
struct IsEnumNamed : std::false_type {};
template <class T>
struct IsEnumNamed<T, std::void_t<decltype(EnumNames<T>::table)>> : std::true_type {};
template <class T>
struct IsVector : std::false_type {};
template <class T>
struct IsVector<std::vector<T>> : std::true_type {};
template <class T>
constexpr bool kIsNumber = std::is_arithmetic_v<T> && !std::is_same_v<T, bool>;
std::string jsonTypeName(const Json& j);
/// An integer JSON value fits the integer type T.
template <class T>
bool fitsIn(const Json& j) {
  using U = unsigned long long;
  if (j.is_number_unsigned()) return j.get<U>() <= static_cast<U>(std::numeric_limits<T>::max());
  const long long x = j.get<long long>();
  if (x < 0) return x >= static_cast<long long>(std::numeric_limits<T>::min());
  return static_cast<U>(x) <= static_cast<U>(std::numeric_limits<T>::max());
}
/// Throws LoadError(file, path, "must be …, got …") unless every number in `v` is in `r`.
template <class T>
void checkInRange(const T& v, const Range& r, const std::string& file, const std::string& path) {
  if constexpr (kIsNumber<T>) {
    if (!r.contains(static_cast<double>(v)))
      throw LoadError(file, path, rangeProblem(r, static_cast<double>(v)));
  } else if constexpr (IsVector<T>::value) {
    for (std::size_t i = 0; i < v.size(); ++i)
      checkInRange(v[i], r, file, path + "[" + std::to_string(i) + "]");
  } else {
    static_assert(sizeof(T) == 0, "a Range applies to numbers and vectors of numbers");
  }
}
}  // namespace detail

/// Where reading happens: file name (for messages) and the collected warnings.
struct JsonReadContext {
  std::string file;
  std::vector<std::string> warnings;
};

class JsonWriter {
 public:
  explicit JsonWriter(Json& out) : out_(out) {}
  template <class T>
  void operator()(const char* key, const T& value) {
    out_[key] = write(value);
  }
  template <class T>
  void operator()(const char* key, const T& value, const Range&) {
    out_[key] = write(value);
  }
  template <class T>
  static Json write(const T& v) {
    if constexpr (detail::Describable<T>::value) {
      Json j = Json::object();
      JsonWriter w(j);
      describe(w, const_cast<T&>(v));
      return j;
    } else if constexpr (detail::IsEnumNamed<T>::value) {
      return enumName(v);
    } else if constexpr (detail::IsVector<T>::value) {
      Json a = Json::array();
      for (const auto& e : v) a.push_back(write(e));
      return a;
    } else {
      return Json(v);
    }
  }

 private:
  Json& out_;
};

class JsonReader {
 public:
  JsonReader(const Json& obj, std::string path, JsonReadContext& ctx);
  template <class T>
  void operator()(const char* key, T& value) {
    seen_.emplace_back(key);
    auto it = obj_.find(key);
    if (it == obj_.end()) return;  // missing: keep the default
    read(*it, join(key), value, ctx_);
  }
  template <class T>
  void operator()(const char* key, T& value, const Range& range) {
    seen_.emplace_back(key);
    auto it = obj_.find(key);
    if (it == obj_.end()) return;
    read(*it, join(key), value, ctx_);
    detail::checkInRange(value, range, ctx_.file, join(key));
  }
  /// Warns about keys that no field consumed.
  void finish();

  template <class T>
  static void read(const Json& j, const std::string& path, T& v, JsonReadContext& ctx) {
    if constexpr (detail::Describable<T>::value) {
      if (!j.is_object()) typeError(ctx, path, "an object", j);
      JsonReader r(j, path, ctx);
      describe(r, v);
      r.finish();
    } else if constexpr (detail::IsEnumNamed<T>::value) {
      if (!j.is_string()) typeError(ctx, path, "a string", j);
      v = enumFromName<T>(j.get<std::string>(), ctx.file, path);
    } else if constexpr (detail::IsVector<T>::value) {
      if (!j.is_array()) typeError(ctx, path, "an array", j);
      T out;
      out.resize(j.size());
      for (std::size_t i = 0; i < j.size(); ++i)
        read(j[i], path + "[" + std::to_string(i) + "]", out[i], ctx);
      v = std::move(out);
    } else if constexpr (std::is_same_v<T, bool>) {
      if (!j.is_boolean()) typeError(ctx, path, "true or false", j);
      v = j.get<bool>();
    } else if constexpr (std::is_integral_v<T>) {
      if (!j.is_number_integer()) typeError(ctx, path, "an integer", j);
      if (std::is_unsigned_v<T> && j.is_number_integer() && !j.is_number_unsigned() &&
          j.get<long long>() < 0)
        typeError(ctx, path, "a non-negative integer", j);
      // No silent narrowing: 2^32 + 1 must not become 1.
      const bool fits = detail::fitsIn<T>(j);
      if (!fits) rangeError(ctx, path, integerRange<T>(), j);
      v = j.get<T>();
    } else if constexpr (std::is_floating_point_v<T>) {
      if (!j.is_number()) typeError(ctx, path, "a number", j);
      v = j.get<T>();
      if (!std::isfinite(v)) rangeError(ctx, path, Range{}, j);
    } else if constexpr (std::is_same_v<T, std::string>) {
      if (!j.is_string()) typeError(ctx, path, "a string", j);
      v = j.get<std::string>();
    } else {
      static_assert(sizeof(T) == 0, "no JSON reader for this field type");
    }
  }
  [[noreturn]] static void typeError(const JsonReadContext& ctx, const std::string& path,
                                     const char* expected, const Json& got);
  [[noreturn]] static void rangeError(const JsonReadContext& ctx, const std::string& path,
                                      const Range& range, const Json& got);
  template <class T>
  static Range integerRange() {
    return Range::within(static_cast<double>(std::numeric_limits<T>::min()),
                         static_cast<double>(std::numeric_limits<T>::max()));
  }

 private:
  std::string join(const char* key) const { return path_.empty() ? key : path_ + "." + key; }
  const Json& obj_;
  std::string path_;
  JsonReadContext& ctx_;
  std::vector<std::string> seen_;
};

template <class T>
Json toJson(const T& cfg) {
  return JsonWriter::write(cfg);
}

/// Reads `j` over the defaults in `cfg`. Throws LoadError on a wrong type; unknown keys go to
/// ctx.warnings. `path` prefixes field names in messages (e.g. "sim").
template <class T>
void fromJson(const Json& j, T& cfg, JsonReadContext& ctx, const std::string& path = {}) {
  JsonReader::read(j, path, cfg, ctx);
}

/// Checks every declared Range in `cfg` (built in code: CLI options, live tuning, tests).
/// Throws LoadError(file, "path.field", "must be …, got …") at the first value outside.
class RangeChecker {
 public:
  RangeChecker(std::string path, std::string file)
      : path_(std::move(path)), file_(std::move(file)) {}
  template <class T>
  void operator()(const char* key, const T& value) {
    check(value, join(key));
  }
  template <class T>
  void operator()(const char* key, const T& value, const Range& range) {
    detail::checkInRange(value, range, file_, join(key));
    check(value, join(key));
  }
  template <class T>
  void check(const T& v, const std::string& path) {
    if constexpr (detail::Describable<T>::value) {
      RangeChecker inner(path, file_);
      describe(inner, const_cast<T&>(v));
    } else if constexpr (detail::IsVector<T>::value) {
      for (std::size_t i = 0; i < v.size(); ++i) check(v[i], path + "[" + std::to_string(i) + "]");
    } else if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(v)) throw LoadError(file_, path, rangeProblem(Range{}, v));
    }
  }

 private:
  std::string join(const char* key) const { return path_.empty() ? key : path_ + "." + key; }
  std::string path_, file_;
};

template <class T>
void checkRanges(const T& cfg, const std::string& path = {}, const std::string& file = {}) {
  RangeChecker(path, file).check(cfg, path);
}

/// One numeric field of a config struct (vectors of numbers list their elements' range once).
struct NumericField {
  std::string path;  ///< "agent.radius"; vector elements as "convChannels[]"
  Range range;       ///< the declared range; the whole line if none is declared
  bool declared = false;
  bool integer = false;
};

class NumericFieldLister {
 public:
  NumericFieldLister(std::string path, std::vector<NumericField>& out)
      : path_(std::move(path)), out_(out) {}
  template <class T>
  void operator()(const char* key, const T& value) {
    add(value, join(key), Range{}, false);
  }
  template <class T>
  void operator()(const char* key, const T& value, const Range& range) {
    add(value, join(key), range, true);
  }
  template <class T>
  void add(const T& v, const std::string& path, const Range& range, bool declared) {
    if constexpr (detail::Describable<T>::value) {
      NumericFieldLister inner(path, out_);
      describe(inner, const_cast<T&>(v));
    } else if constexpr (detail::IsVector<T>::value) {
      using E = typename T::value_type;
      if constexpr (detail::kIsNumber<E>) {
        out_.push_back({path + "[]", range, declared, std::is_integral_v<E>});
      } else {
        for (std::size_t i = 0; i < v.size(); ++i)
          add(v[i], path + "[" + std::to_string(i) + "]", range, declared);
      }
    } else if constexpr (detail::kIsNumber<T>) {
      out_.push_back({path, range, declared, std::is_integral_v<T>});
    }
  }

 private:
  std::string join(const char* key) const { return path_.empty() ? key : path_ + "." + key; }
  std::string path_;
  std::vector<NumericField>& out_;
};

/// Every numeric field reachable from `cfg` (vectors of structs by their current elements).
template <class T>
std::vector<NumericField> numericFields(const T& cfg, const std::string& path = {}) {
  std::vector<NumericField> out;
  NumericFieldLister(path, out).add(cfg, path, Range{}, false);
  return out;
}

/// Parses JSON text; a syntax error becomes a LoadError with the line and column.
Json parseJson(const std::string& text, const std::string& file);
/// Reads and parses a JSON file; LoadError if it cannot be opened or parsed.
Json readJsonFile(const std::string& path);
/// Writes atomically (temporary file + rename), so a crash never leaves a half-written file.
void writeJsonFile(const std::string& path, const Json& j);

}  // namespace toponav
