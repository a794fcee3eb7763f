#include "io/yaml_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

namespace dem::io {

namespace {

// shortest round-trip text of a double, for messages
std::string fmt(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

// The written decimal times 10^-3, rounded once: "1.8" -> the double of "1.8e-3", so a value
// in mm gives exactly the double that the same length written in metres gives (v / 1000 would
// round twice and differ in the last bit for about a quarter of short decimals).
bool millimetresToMetres(const std::string& text, double& out) {
  std::string t = text;
  if (!t.empty() && t[0] == '+') t.erase(0, 1);
  const auto e = t.find_first_of("eE");
  std::string mant = t.substr(0, e);
  long long ex = 0;
  if (e != std::string::npos) {
    const std::string es = t.substr(e + 1);
    const char* b = es.data() + (!es.empty() && es[0] == '+');
    const auto r = std::from_chars(b, es.data() + es.size(), ex);
    if (r.ec != std::errc() || r.ptr != es.data() + es.size()) return false;
  }
  const std::string shifted = mant + "e" + std::to_string(ex - 3);
  const auto r = std::from_chars(shifted.data(), shifted.data() + shifted.size(), out);
  return r.ec == std::errc() && r.ptr == shifted.data() + shifted.size() && std::isfinite(out);
}

std::string withUnit(const std::string& what, const std::string& unit) {
  return unit.empty() ? what : what + " (" + unit + ")";
}

}  // namespace

// ---------------------------------------------------------------- Range

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  const bool aboveLo = loOpen ? v > lo : v >= lo;
  const bool belowHi = hiOpen ? v < hi : v <= hi;
  return aboveLo && belowHi;
}

std::string Range::describe() const {
  const bool hasLo = std::isfinite(lo), hasHi = std::isfinite(hi);
  if (hasLo && hasHi)
    return std::string("in ") + (loOpen ? "(" : "[") + fmt(lo) + ", " + fmt(hi) +
           (hiOpen ? ")" : "]");
  if (hasLo) return (loOpen ? "> " : ">= ") + fmt(lo);
  if (hasHi) return (hiOpen ? "< " : "<= ") + fmt(hi);
  return "";
}

// ---------------------------------------------------------------- YamlValue

YamlValue::YamlValue(YAML::Node node, std::shared_ptr<const std::string> file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

int YamlValue::line() const {
  const YAML::Mark m = node_.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

std::string YamlValue::where() const {
  std::string w = *file_;
  if (const int l = line(); l > 0) w += ":" + std::to_string(l);
  w += ": ";
  if (!path_.empty()) w += path_ + ": ";
  return w;
}

std::string YamlValue::describe() const {
  switch (node_.Type()) {
    case YAML::NodeType::Null: return "nothing (null)";
    case YAML::NodeType::Scalar: return "'" + node_.Scalar() + "'";
    case YAML::NodeType::Sequence: {
      // short lists of plain values are shown as written: [0.05, 0, 0.04]
      bool plain = node_.size() <= 8;
      for (std::size_t i = 0; plain && i < node_.size(); ++i) plain = node_[i].IsScalar();
      if (!plain) return "a list of " + std::to_string(node_.size());
      std::string s = "[";
      for (std::size_t i = 0; i < node_.size(); ++i) s += (i ? ", " : "") + node_[i].Scalar();
      return s + "]";
    }
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Undefined: break;
  }
  return "nothing";
}

void YamlValue::failExpected(const std::string& expected) const {
  throw ErrorException(where() + "expected " + expected + ", got " + describe());
}

void YamlValue::fail(const std::string& message) const { throw ErrorException(where() + message); }

YamlValue YamlValue::child(const YAML::Node& n, const std::string& part, bool index) const {
  std::string p = index ? path_ + "[" + part + "]" : (path_.empty() ? part : path_ + "." + part);
  return YamlValue(n, file_, std::move(p));
}

double YamlValue::asDouble(const Range& r) const { return asScaled(1.0, r); }

double YamlValue::asScaled(double divisor, const Range& r) const {
  const std::string unit = divisor == 1.0 ? r.unit : (r.unit == "m" ? "mm" : r.unit);
  const std::string rs = r.describe();
  const std::string expected = withUnit(rs.empty() ? "a number" : "a number " + rs, unit);
  double v = 0.0;
  if (!node_.IsScalar() || !YAML::convert<double>::decode(node_, v)) failExpected(expected);
  double si = v / divisor;
  if (divisor == 1000.0 && !millimetresToMetres(node_.Scalar(), si)) si = v / divisor;
  // the range is stated in the written unit, so check the written number against it
  Range written = r;
  if (divisor != 1.0) {
    written.lo = r.lo * divisor;
    written.hi = r.hi * divisor;
  }
  if (!written.contains(v)) failExpected(withUnit("a number " + written.describe(), unit));
  return si;
}

int64_t YamlValue::asInt(const Range& r) const {
  const std::string rs = r.describe();
  const std::string expected = withUnit(rs.empty() ? "an integer" : "an integer " + rs, r.unit);
  long long v = 0;
  if (!node_.IsScalar() || !YAML::convert<long long>::decode(node_, v)) failExpected(expected);
  if (!r.contains(double(v))) failExpected(expected);
  return int64_t(v);
}

bool YamlValue::asBool() const {
  bool b = false;
  if (!node_.IsScalar() || !YAML::convert<bool>::decode(node_, b)) failExpected("true or false");
  return b;
}

std::string YamlValue::asString() const {
  if (!node_.IsScalar() || node_.Scalar().empty()) failExpected("a non-empty string");
  return node_.Scalar();
}

Vec3 YamlValue::asVec3(double divisor, const std::string& unit) const {
  const std::string u = divisor == 1.0 ? unit : "mm";
  const std::string expected = withUnit("a list of 3 numbers [x, y, z]", u);
  if (!node_.IsSequence() || node_.size() != 3) failExpected(expected);
  Vec3 out;
  for (std::size_t i = 0; i < 3; ++i)
    out[int(i)] = child(node_[i], std::to_string(i), true).asScaled(divisor, Range::any(u));
  return out;
}

std::vector<YamlValue> YamlValue::asList(std::size_t minSize, const std::string& what) const {
  if (!node_.IsSequence() || node_.size() < minSize) failExpected(what);
  std::vector<YamlValue> out;
  out.reserve(node_.size());
  for (std::size_t i = 0; i < node_.size(); ++i)
    out.push_back(child(node_[i], std::to_string(i), true));
  return out;
}

YamlMap YamlValue::asMap() const { return YamlMap(*this); }

// ---------------------------------------------------------------- YamlMap

YamlMap::YamlMap(YamlValue v) : v_(std::move(v)) {
  if (!v_.isMap()) v_.failExpected("a map of keys");
}

void YamlMap::allowKeys(std::initializer_list<const char*> allowed) const {
  std::vector<std::string> seen;
  for (auto it = v_.node().begin(); it != v_.node().end(); ++it) {
    if (!it->first.IsScalar()) v_.child(it->first, "<key>", false).failExpected("a plain key name");
    const std::string k = it->first.Scalar();
    const YamlValue at = v_.child(it->first, k, false);
    if (std::find(seen.begin(), seen.end(), k) != seen.end())
      at.fail("duplicate key (each key may appear once)");
    seen.push_back(k);
    if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return k == a; }) !=
        allowed.end())
      continue;
    // unknown: name the closest allowed key when it is a likely typo
    std::string list, best;
    std::size_t bestD = 1000;
    for (const char* a : allowed) {
      list += (list.empty() ? "" : ", ") + std::string(a);
      const std::size_t d = editDistance(k, a);
      if (d < bestD) bestD = d, best = a;
    }
    std::string hint;
    if (!best.empty() && bestD <= std::max<std::size_t>(1, std::min(k.size(), best.size()) / 2))
      hint = " (did you mean '" + best + "'?)";
    at.fail("unknown key" + hint + "; expected one of: " + list);
  }
}

void YamlMap::rejectKey(const char* key, const std::string& why) const {
  if (auto n = find(key)) n->fail(why);
}

bool YamlMap::has(const std::string& key) const { return find(key).has_value(); }

std::optional<YamlValue> YamlMap::find(const std::string& key) const {
  // const access: a non-const operator[] would insert the key
  const YAML::Node& n = v_.node();
  const YAML::Node c = n[key];
  if (!c.IsDefined()) return std::nullopt;
  return v_.child(c, key, false);
}

YamlValue YamlMap::require(const std::string& key, const std::string& expected) const {
  if (auto v = find(key)) return *v;
  const std::string p = v_.path().empty() ? key : v_.path() + "." + key;
  std::string w = v_.file();
  if (const int l = v_.line(); l > 0) w += ":" + std::to_string(l);
  throw ErrorException(w + ": " + p + ": missing required key, expected " + expected);
}

std::string YamlMap::exactlyOne(std::initializer_list<const char*> keys) const {
  std::string found, list;
  for (const char* k : keys) list += (list.empty() ? "" : ", ") + std::string(k);
  for (const char* k : keys) {
    if (!has(k)) continue;
    if (!found.empty())
      find(k)->fail("expected exactly one of: " + list + ", got both '" + found + "' and '" + k +
                    "'");
    found = k;
  }
  if (found.empty()) fail("expected exactly one of: " + list + ", got none of them");
  return found;
}

namespace {

std::string numberExpected(const Range& r) {
  const std::string rs = r.describe();
  return withUnit(rs.empty() ? "a number" : "a number " + rs, r.unit);
}

std::string intExpected(const Range& r) {
  const std::string rs = r.describe();
  return withUnit(rs.empty() ? "an integer" : "an integer " + rs, r.unit);
}

}  // namespace

double YamlMap::number(const std::string& key, const Range& r) const {
  return require(key, numberExpected(r)).asDouble(r);
}

std::optional<double> YamlMap::optNumber(const std::string& key, const Range& r) const {
  if (auto v = find(key)) return v->asDouble(r);
  return std::nullopt;
}

double YamlMap::number(const std::string& key, double def, const Range& r) const {
  return optNumber(key, r).value_or(def);
}

int64_t YamlMap::integer(const std::string& key, const Range& r) const {
  return require(key, intExpected(r)).asInt(r);
}

int64_t YamlMap::integer(const std::string& key, int64_t def, const Range& r) const {
  if (auto v = find(key)) return v->asInt(r);
  return def;
}

bool YamlMap::boolean(const std::string& key) const {
  return require(key, "true or false").asBool();
}

std::string YamlMap::string(const std::string& key) const {
  return require(key, "a non-empty string").asString();
}

std::optional<std::string> YamlMap::optString(const std::string& key) const {
  if (auto v = find(key)) return v->asString();
  return std::nullopt;
}

Vec3 YamlMap::vec3(const std::string& key, const std::string& unit) const {
  return require(key, withUnit("a list of 3 numbers [x, y, z]", unit)).asVec3(1.0, unit);
}

std::optional<Vec3> YamlMap::optVec3(const std::string& key, const std::string& unit) const {
  if (auto v = find(key)) return v->asVec3(1.0, unit);
  return std::nullopt;
}

std::optional<YamlValue> YamlMap::findLength(const std::string& key, double& divisor) const {
  auto si = find(key);
  auto mm = find(key + "_mm");
  if (si && mm)
    mm->fail("inconsistent units: both '" + key + "' (m) and '" + key +
             "_mm' (mm) are given; expected only one of them");
  divisor = mm ? 1000.0 : 1.0;
  return mm ? mm : si;
}

double YamlMap::length(const std::string& key, const Range& r) const {
  if (auto v = optLength(key, r)) return *v;
  Range mm = r;
  mm.unit = "m";
  require(key, numberExpected(mm) + ", or " + key + "_mm in millimetres");
  return 0.0;  // not reached: require fails
}

std::optional<double> YamlMap::optLength(const std::string& key, const Range& r) const {
  double div = 1.0;
  Range rm = r;
  rm.unit = "m";
  if (auto v = findLength(key, div)) return v->asScaled(div, rm);
  return std::nullopt;
}

Vec3 YamlMap::lengthVec3(const std::string& key) const {
  if (auto v = optLengthVec3(key)) return *v;
  require(key, "a list of 3 numbers [x, y, z] (m), or " + key + "_mm in millimetres");
  return Vec3::Zero();
}

std::optional<Vec3> YamlMap::optLengthVec3(const std::string& key) const {
  double div = 1.0;
  if (auto v = findLength(key, div)) return v->asVec3(div, "m");
  return std::nullopt;
}

// ---------------------------------------------------------------- parsing

YamlValue parseYaml(const std::string& text, const std::string& file) {
  auto name = std::make_shared<const std::string>(file);
  try {
    return YamlValue(YAML::Load(text), name, "");
  } catch (const YAML::Exception& e) {
    // e.mark.line is 0-based; e.msg is yaml-cpp's message without the position prefix
    std::string w = file;
    if (e.mark.line >= 0) w += ":" + std::to_string(e.mark.line + 1);
    throw ErrorException(w + ": YAML syntax error: " + e.msg);
  }
}

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::array<double, 2> YamlValue::asLengthRange(double divisor) const {
  const std::vector<YamlValue> l = asList(2, "a list [from, to]");
  if (l.size() != 2) failExpected("a list [from, to] of two lengths");
  std::array<double, 2> out{l[0].asScaled(divisor, Range::nonNegative("m")),
                            l[1].asScaled(divisor, Range::nonNegative("m"))};
  if (!(out[1] > out[0])) fail("expected from < to");
  return out;
}

}  // namespace dem::io
