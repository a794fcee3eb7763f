#pragma once
// Small JSON for the engine's summaries: flat objects, one "key": value per line, numbers
// that round-trip (%.17g), arrays of numbers. And a reader for files this writer wrote (not a
// general JSON parser).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace dem::io {

class JsonWriter {
 public:
  void number(const char* key, double v) { field(key, num(v)); }
  void integer(const char* key, int64_t v) { field(key, std::to_string(v)); }
  void boolean(const char* key, bool v) { field(key, v ? "true" : "false"); }
  void string(const char* key, const std::string& v) {
    std::string q = "\"";
    for (char c : v) {
      if (c == '"' || c == '\\') q += '\\';
      if (static_cast<unsigned char>(c) >= 0x20) q += c;
    }
    field(key, q + "\"");
  }
  void numbers(const char* key, const std::vector<double>& v) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v[i]);
    field(key, s + "]");
  }
  void integers(const char* key, const std::vector<int64_t>& v) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
    field(key, s + "]");
  }
  // A nested object written by another JsonWriter.
  void object(const char* key, const JsonWriter& w) { field(key, w.inlineText()); }
  std::string text() const { return "{\n" + body_ + "\n}\n"; }
  std::string inlineText() const {
    std::string s = body_;
    for (char& c : s)
      if (c == '\n') c = ' ';
    return "{" + s + "}";
  }

 private:
  // Non-finite numbers (a shear band not found) are JSON null, never a made-up 0.
  static std::string num(double v) {
    if (!std::isfinite(v)) return "null";
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
  }
  void field(const char* key, const std::string& v) {
    if (!body_.empty()) body_ += ",\n";
    body_ += std::string("  \"") + key + "\": " + v;
  }
  std::string body_;
};

// The raw text of a top-level value of a file JsonWriter wrote.
inline bool jsonValue(const std::string& text, const std::string& key, std::string& out) {
  const std::string k = "\"" + key + "\": ";
  const std::size_t at = text.find(k);
  if (at == std::string::npos) return false;
  const std::size_t b = at + k.size();
  if (text[b] == '"') {  // a string, which may hold commas: to its closing quote, unescaped
    out.clear();
    for (std::size_t i = b + 1; i < text.size() && text[i] != '"'; ++i) {
      if (text[i] == '\\' && i + 1 < text.size()) ++i;
      out += text[i];
    }
    return true;
  }
  const std::size_t e = text[b] == '[' ? text.find(']', b) + 1 : text.find_first_of(",\n}", b);
  out = text.substr(b, e == std::string::npos ? std::string::npos : e - b);
  return true;
}
// A number; null (a measure that could not be computed) reads as NaN, never as 0.
inline double jsonNumber(const std::string& text, const std::string& key, double fallback = 0.0) {
  std::string v;
  if (!jsonValue(text, key, v)) return fallback;
  return v == "null" ? std::nan("") : std::strtod(v.c_str(), nullptr);
}

}  // namespace dem::io
