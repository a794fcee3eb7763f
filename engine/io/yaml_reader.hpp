#pragma once
// A small typed-access layer over yaml-cpp 0.7 for the scene loader. Every value carries the
// file it came from and its key path ("bed.falling.count", "interactions[1].kn"), so every
// failure reads `file:line: key.path: expected ..., got ...` (lines 1-based; yaml-cpp's
// Mark().line is 0-based). Failures throw ErrorException, which the loader turns into an
// Error value at the API boundary; nothing here returns a silent default for a bad value.
//
// Lengths: a key whose value is a length may be written `<key>` in metres or `<key>_mm` in
// millimetres (converted by shifting the written decimal exponent by -3 and rounding once, so
// `d_mm: 1.8` gives exactly the double of `d: 1.8e-3`); giving both is an "inconsistent units"
// error.
#include <array>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "dem/error.hpp"
#include "dem/math.hpp"

namespace dem::io {

// An accepted numeric interval with its unit, for checks and for the message that says what
// was expected ("a number > 0 (N/m)", "a number in (0, 1]").
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool loOpen = false, hiOpen = false;
  std::string unit;  // shown in messages; empty for dimensionless values

  static Range any(std::string unit = {}) { return {.unit = std::move(unit)}; }
  static Range positive(std::string unit = {}) {
    return {.lo = 0.0, .loOpen = true, .unit = std::move(unit)};
  }
  static Range nonNegative(std::string unit = {}) { return {.lo = 0.0, .unit = std::move(unit)}; }
  static Range atLeast(double v, std::string unit = {}) { return {.lo = v, .unit = std::move(unit)}; }
  // [lo, hi] with either end open on request
  static Range between(double lo, double hi, bool loOpen = false, bool hiOpen = false,
                       std::string unit = {}) {
    return {lo, hi, loOpen, hiOpen, std::move(unit)};
  }
  // NaN is never inside; infinities only where an end is infinite and closed (never, in
  // practice: every value must be finite).
  bool contains(double v) const;
  // "> 0", ">= 0", "in (0, 1]", or "" for any finite number
  std::string describe() const;
};

class YamlMap;

// One node with its origin. Cheap to copy (yaml-cpp nodes are handles).
class YamlValue {
 public:
  YamlValue(YAML::Node node, std::shared_ptr<const std::string> file, std::string path);
  YamlValue(const YamlValue&) = default;
  // Rebinds the handle. (YAML::Node's own operator= writes into the node it refers to, which
  // would overwrite part of the document.)
  YamlValue& operator=(const YamlValue& o) {
    node_.reset(o.node_);
    file_ = o.file_;
    path_ = o.path_;
    return *this;
  }

  const YAML::Node& node() const { return node_; }
  const std::string& path() const { return path_; }
  const std::string& file() const { return *file_; }
  // 1-based line of the node, or 0 when yaml-cpp has no mark for it
  int line() const;

  bool isMap() const { return node_.IsMap(); }
  bool isList() const { return node_.IsSequence(); }
  bool isScalar() const { return node_.IsScalar(); }

  // Typed conversions of this value. `divisor` converts the written number to SI (1 for SI,
  // 1000 for a `_mm` key, done exactly on the decimal text); the range applies to the
  // converted value and is reported in the written unit.
  double asDouble(const Range& r = {}) const;
  double asScaled(double divisor, const Range& r) const;
  int64_t asInt(const Range& r = {}) const;
  bool asBool() const;
  std::string asString() const;
  Vec3 asVec3(double divisor = 1.0, const std::string& unit = {}) const;
  // A list [from, to] of two lengths >= 0 with from < to, divided by `divisor` (asScaled).
  std::array<double, 2> asLengthRange(double divisor) const;
  // Elements of a list, each with path "key[i]"; an error unless the value is a list with
  // at least minSize elements.
  std::vector<YamlValue> asList(std::size_t minSize = 0, const std::string& what = "a list") const;
  YamlMap asMap() const;

  // "file:line: path: " for messages
  std::string where() const;
  // A short description of what the node holds, for "got ...": 'abc', a map, a list of 2, null
  std::string describe() const;
  // Throws "file:line: path: expected <expected>, got <describe()>"
  [[noreturn]] void failExpected(const std::string& expected) const;
  // Throws "file:line: path: <message>"
  [[noreturn]] void fail(const std::string& message) const;

  // A child value (used by YamlMap and lists)
  YamlValue child(const YAML::Node& n, const std::string& pathPart, bool index) const;

 private:
  YAML::Node node_;
  std::shared_ptr<const std::string> file_;
  std::string path_;
};

// A map value with typed getters by key. Required getters fail at the map's line when the key
// is missing; `opt...` getters return nullopt; getters with a default take it only when the
// key is absent (a present but bad value is always an error).
class YamlMap {
 public:
  explicit YamlMap(YamlValue v);  // fails unless v is a map

  const YamlValue& value() const { return v_; }

  // Every key of the map must be in `allowed` (each at most once); otherwise fails naming
  // the unknown key, its line, the closest allowed key and the full list.
  void allowKeys(std::initializer_list<const char*> allowed) const;
  // Fails with "not supported yet" if the key is present.
  void rejectKey(const char* key, const std::string& why) const;

  bool has(const std::string& key) const;
  std::optional<YamlValue> find(const std::string& key) const;
  // Fails "missing required key" (naming what was expected) when absent.
  YamlValue require(const std::string& key, const std::string& expected) const;
  // The one key of `keys` present; fails if none or several are.
  std::string exactlyOne(std::initializer_list<const char*> keys) const;

  double number(const std::string& key, const Range& r) const;
  std::optional<double> optNumber(const std::string& key, const Range& r) const;
  double number(const std::string& key, double def, const Range& r) const;
  int64_t integer(const std::string& key, const Range& r) const;
  int64_t integer(const std::string& key, int64_t def, const Range& r) const;
  bool boolean(const std::string& key) const;
  std::string string(const std::string& key) const;
  std::optional<std::string> optString(const std::string& key) const;
  Vec3 vec3(const std::string& key, const std::string& unit) const;
  std::optional<Vec3> optVec3(const std::string& key, const std::string& unit) const;

  // Lengths: `key` in metres or `key_mm` in millimetres, never both.
  // findLength returns the node and sets divisor to 1 or 1000.
  std::optional<YamlValue> findLength(const std::string& key, double& divisor) const;
  double length(const std::string& key, const Range& r) const;
  std::optional<double> optLength(const std::string& key, const Range& r) const;
  Vec3 lengthVec3(const std::string& key) const;
  std::optional<Vec3> optLengthVec3(const std::string& key) const;

  [[noreturn]] void fail(const std::string& message) const { v_.fail(message); }

 private:
  YamlValue v_;
};

// Parses YAML text; a syntax error fails as "file:line: YAML syntax error: ...".
YamlValue parseYaml(const std::string& text, const std::string& file);

// Levenshtein distance, for "did you mean" hints.
std::size_t editDistance(const std::string& a, const std::string& b);

}  // namespace dem::io
