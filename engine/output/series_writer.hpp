#pragma once
// The run's time series (series.csv): one row per output interval from World::stats().
// Rows are appended and flushed one by one, so a crash loses at most the row being written
// and never touches earlier rows; a resumed run first cuts the file back to the length it
// had at the checkpoint (dropping rows the interrupted run wrote after it, and any torn
// last line), so the file ends as if the run had never stopped.
#include <cstdint>
#include <cstdio>
#include <string>

#include "dem/error.hpp"
#include "dem/world.hpp"

namespace dem::output {

// Column names, in order (SI units in the names where a reader needs them).
const char* seriesHeader();
// One row (no trailing newline) for the stats; numbers with 10 significant digits.
std::string seriesRow(const WorldStats& s);

class SeriesWriter {
 public:
  SeriesWriter() = default;
  ~SeriesWriter();
  SeriesWriter(const SeriesWriter&) = delete;
  SeriesWriter& operator=(const SeriesWriter&) = delete;

  // Starts a new file holding only the header (written atomically).
  Status create(const std::string& path);
  // Reopens an existing file for appending after cutting it back to `bytes` (the length
  // recorded at a checkpoint). Errors when the file is missing or shorter than that.
  Status resume(const std::string& path, uint64_t bytes);
  // Appends one row and flushes it to the operating system.
  Status append(const WorldStats& s);
  // The file's length in bytes after the last complete row (what a checkpoint records).
  uint64_t bytes() const { return bytes_; }
  uint64_t rows() const { return rows_; }
  bool isOpen() const { return f_ != nullptr; }
  void close();

 private:
  std::string path_;
  std::FILE* f_ = nullptr;
  uint64_t bytes_ = 0;
  uint64_t rows_ = 0;
};

}  // namespace dem::output
