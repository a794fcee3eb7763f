#pragma once
// Number values on the command lines, checked. std::atoi reads "two" as 0 and "1e4" as
// 1, and the programs used to take those as "the default" or as one step: a typo ran
// something else, silently. Here a value that is not a whole number in range is an error that
// names the program, the option, the text given and what was expected.
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>

namespace dem::cli {

// `text` as a whole number in [lo, hi] (decimal digits, an optional sign; nothing after).
inline std::optional<int64_t> wholeNumber(const char* text, int64_t lo, int64_t hi) {
  if (text == nullptr || *text == '\0') return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || v < lo || v > hi) return std::nullopt;
  return int64_t(v);
}

// The value of `option`, or the message "<program>: <option> '<text>': expected a whole
// number from lo to hi" (">= lo" for hi = INT64_MAX) on stderr and nullopt.
inline std::optional<int64_t> wholeNumberOption(const char* program, const char* option,
                                                const char* text, int64_t lo, int64_t hi) {
  std::optional<int64_t> v = wholeNumber(text, lo, hi);
  if (v) return v;
  const char* given = text != nullptr ? text : "";
  if (hi == INT64_MAX)
    std::fprintf(stderr, "%s: %s '%s': expected a whole number >= %lld\n", program, option,
                 given, (long long)lo);
  else
    std::fprintf(stderr, "%s: %s '%s': expected a whole number from %lld to %lld\n", program,
                 option, given, (long long)lo, (long long)hi);
  return v;
}

// The value of `option` as a finite number > 0 (a length, a time, a speed), or the message
// "<program>: <option>: expected a number > 0, got '<text>'" on stderr and nullopt.
inline std::optional<double> positiveNumberOption(const char* program, const char* option,
                                                  const char* text) {
  const char* given = text != nullptr ? text : "";
  char* end = nullptr;
  const double v = std::strtod(given, &end);
  if (end != given && *end == '\0' && v > 0.0 && v < HUGE_VAL) return v;
  std::fprintf(stderr, "%s: %s: expected a number > 0, got '%s'\n", program, option, given);
  return std::nullopt;
}

// The most threads (or concurrent jobs) an option takes.
inline constexpr int64_t kMaxThreads = 4096;

}  // namespace dem::cli
