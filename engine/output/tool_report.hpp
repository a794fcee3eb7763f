#pragma once
// A tool's force CSV (ToolSpec::report.csv; its columns in docs/tools.md). Each row is appended
// and flushed on its own, so a crash keeps every row before it. A resumed run cuts the file
// back to its length at the checkpoint and appends from there, so the file is the same bytes as
// an uninterrupted run's. An earlier file at the path is replaced (the header written whole,
// through a rename) only when the run begins (begin(), the tool's first step), never when the
// report opens: a World that is being loaded from a checkpoint opens its reports before their
// saved lengths are known, and must not lose the rows that the run being resumed wrote.
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "tool/tool_report_sink.hpp"

namespace dem {

class ToolCsvReport : public ToolReportSink {
 public:
  explicit ToolCsvReport(std::string path);
  ~ToolCsvReport() override;
  ToolCsvReport(const ToolCsvReport&) = delete;
  ToolCsvReport& operator=(const ToolCsvReport&) = delete;

  bool writable() const override { return file_ != nullptr; }
  void begin() override;
  void writeRow(double time, const Vec3& point, const Vec3& force, const Vec3& torque,
                const Vec3& toolForce, const Vec3& toolTorque) override;
  uint64_t bytes() const override { return bytes_; }
  bool resumeAt(uint64_t bytes) override;
  const std::string& error() const override { return error_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  uint64_t bytes_ = 0;         // of this run's file: 0 until the header is written
  bool headerPending_ = false;  // an earlier file is at the path, untouched until begin()
  std::string error_;
};

// The report for the CSV at `path`, its header written (error() says when it could not be).
std::unique_ptr<ToolReportSink> openToolCsv(const std::string& path);

}  // namespace dem
