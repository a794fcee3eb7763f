// A tool's force CSV (tool_report.hpp).
#include "output/tool_report.hpp"

#include <cstring>
#include <filesystem>

#include "io/binary_io.hpp"

namespace dem {

namespace {

const char* kHeader =
    "time_s,point_x_m,point_y_m,point_z_m,fx_N,fy_N,fz_N,tx_Nm,ty_Nm,tz_Nm,"
    "fx_tool_N,fy_tool_N,fz_tool_N,tx_tool_Nm,ty_tool_Nm,tz_tool_Nm\n";

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

}  // namespace

ToolCsvReport::ToolCsvReport(std::string path) : path_(std::move(path)) {
  std::error_code ec;
  if (!std::filesystem::exists(path_, ec) && !ec) {
    begin();  // nothing to keep: the header at once
    return;
  }
  // an earlier file (perhaps the run this World resumes): opened for appending, which tells
  // whether it can be written without changing a byte of it
  headerPending_ = true;
  file_ = std::fopen(path_.c_str(), "ab");
  if (!file_) error_ = path_ + ": cannot write the tool's force CSV";
}

void ToolCsvReport::begin() {
  if (file_ && !headerPending_) return;
  if (file_) std::fclose(file_);
  file_ = nullptr;
  headerPending_ = false;
  // the header, whole (through a rename), then rows appended one by one
  Status s = io::writeFileAtomic(path_, kHeader);
  if (s) file_ = std::fopen(path_.c_str(), "ab");
  if (!file_) error_ = path_ + ": cannot write the tool's force CSV";
  bytes_ = std::strlen(kHeader);
}

ToolCsvReport::~ToolCsvReport() {
  if (file_) std::fclose(file_);
}

void ToolCsvReport::writeRow(double time, const Vec3& point, const Vec3& force,
                             const Vec3& torque, const Vec3& toolForce, const Vec3& toolTorque) {
  if (headerPending_) begin();
  if (!file_) return;
  // (appended piece by piece: for "," + std::string&&, GCC 12 warns a false -Wrestrict)
  std::string row = fmt(time);
  for (const Vec3* v : {&point, &force, &torque, &toolForce, &toolTorque})
    for (int a = 0; a < 3; ++a) {
      row += ',';
      row += fmt((*v)[a]);
    }
  row += "\n";
  if (std::fwrite(row.data(), 1, row.size(), file_) != row.size() || std::fflush(file_) != 0)
    error_ = path_ + ": write failed";
  bytes_ += row.size();
}

bool ToolCsvReport::resumeAt(uint64_t bytes) {
  // a checkpoint from before the run began: nothing of the file was the run's, and its first
  // step writes the header (if opening did not, there being no file)
  if (bytes == 0) return file_ != nullptr;
  if (file_) std::fclose(file_);
  file_ = nullptr;
  headerPending_ = false;
  std::error_code ec;
  if (std::filesystem::file_size(path_, ec) < bytes || ec) return false;
  std::filesystem::resize_file(path_, bytes, ec);
  if (ec) return false;
  file_ = std::fopen(path_.c_str(), "ab");
  if (!file_) return false;
  bytes_ = bytes;
  return true;
}

std::unique_ptr<ToolReportSink> openToolCsv(const std::string& path) {
  return std::make_unique<ToolCsvReport>(path);
}

}  // namespace dem
