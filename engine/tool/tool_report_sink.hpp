#pragma once
// Where a tool's force rows go (ToolSpec::report: a row of means every 1/rate s). The
// ToolEffect sums the impulses and says when a row is due; output/tool_report.hpp writes the
// rows to the CSV file. The tool room itself writes no files.
#include <cstdint>
#include <string>

#include "dem/math.hpp"

namespace dem {

class ToolReportSink {
 public:
  virtual ~ToolReportSink() = default;
  // false: the file could not be opened, and no row is asked for
  virtual bool writable() const = 0;
  // The run begins (the tool's first step): an earlier file at the path is replaced by this
  // run's. Until then, or until resumeAt, an earlier file is left as it is.
  virtual void begin() = 0;
  // One row (begun first if it was not): the time, the report point (world frame), and the mean force and torque since the
  // last row, in the world frame, then in the tool frame.
  virtual void writeRow(double time, const Vec3& point, const Vec3& force, const Vec3& torque,
                        const Vec3& toolForce, const Vec3& toolTorque) = 0;
  // bytes of this run's file so far, the header's included, 0 before it began (the tool's
  // checkpoint keeps them)
  virtual uint64_t bytes() const = 0;
  // After a checkpoint is loaded: cut the file back to `bytes`, its length at the checkpoint,
  // and append from there (0: the run had not begun; the file waits for begin()). false: the
  // file is shorter than that, or cannot be reopened.
  virtual bool resumeAt(uint64_t bytes) = 0;
  // the last failure (opening or writing), with the file's name; empty while there is none
  virtual const std::string& error() const = 0;
};

}  // namespace dem
