#pragma once
// A tool's force CSV (ToolSpec::report.csv; its columns in docs/tools.md). The header is
// written when the file opens, replacing any earlier file whole; each row is appended and
// flushed on its own, so a crash keeps every row before it. A resumed run cuts the file back to
// its length at the checkpoint and appends from there, so the file is the same bytes as an
// uninterrupted run's.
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
  void writeRow(double time, const Vec3& point, const Vec3& force, const Vec3& torque,
                const Vec3& toolForce, const Vec3& toolTorque) override;
  uint64_t bytes() const override { return bytes_; }
  bool resumeAt(uint64_t bytes) override;
  const std::string& error() const override { return error_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  uint64_t bytes_ = 0;
  std::string error_;
};

// The report for the CSV at `path`, its header written (error() says when it could not be).
std::unique_ptr<ToolReportSink> openToolCsv(const std::string& path);

}  // namespace dem
