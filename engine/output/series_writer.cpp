#include "output/series_writer.hpp"

#include <cerrno>
#include <filesystem>
#include <system_error>

#include "io/binary_io.hpp"

namespace dem::output {

const char* seriesHeader() {
  return "time_s,step,kinetic_translational_J,kinetic_rotational_J,contacts,wall_contacts,"
         "max_overlap_m,max_overlap_rel_d,max_speed_m_s";
}

std::string seriesRow(const WorldStats& s) {
  char b[320];
  std::snprintf(b, sizeof b, "%.10g,%lld,%.10g,%.10g,%zu,%zu,%.10g,%.10g,%.10g", s.time,
                static_cast<long long>(s.step), s.kineticTranslational, s.kineticRotational,
                s.contacts, s.wallContacts, s.maxOverlap, s.maxOverlapRelative, s.maxSpeed);
  return b;
}

SeriesWriter::~SeriesWriter() { close(); }

void SeriesWriter::close() {
  if (f_) std::fclose(f_);
  f_ = nullptr;
}

Status SeriesWriter::create(const std::string& path) {
  close();
  const std::string head = std::string(seriesHeader()) + "\n";
  Status s = io::writeFileAtomic(path, head);
  if (!s) return s;
  return resume(path, head.size());
}

Status SeriesWriter::resume(const std::string& path, uint64_t bytes) {
  close();
  path_ = path;
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) return Error{path + ": cannot resume the series (" + ec.message() + ")"};
  if (size < bytes)
    return Error{path + ": holds " + std::to_string(size) + " bytes, fewer than the " +
                 std::to_string(bytes) + " the checkpoint recorded (file replaced?)"};
  // drop rows written after the checkpoint, so the series continues without duplicates
  if (size > bytes) {
    std::filesystem::resize_file(path, bytes, ec);
    if (ec) return Error{path + ": cannot cut back to the checkpoint (" + ec.message() + ")"};
  }
  f_ = std::fopen(path.c_str(), "ab");
  if (!f_)
    return Error{path + ": cannot open for appending (" +
                 std::generic_category().message(errno) + ")"};
  bytes_ = bytes;
  // rows = lines after the header; counted once here, not needed on the hot path
  rows_ = 0;
  if (auto text = io::readFile(path)) {
    for (char c : *text) rows_ += c == '\n';
    rows_ = rows_ > 0 ? rows_ - 1 : 0;
  }
  return {};
}

Status SeriesWriter::append(const WorldStats& s) {
  if (!f_) return Error{path_ + ": series file is not open"};
  const std::string row = seriesRow(s) + "\n";
  const bool ok = std::fwrite(row.data(), 1, row.size(), f_) == row.size() && std::fflush(f_) == 0;
  if (!ok) return Error{path_ + ": cannot append a row (disk full?)"};
  bytes_ += row.size();
  ++rows_;
  return {};
}

}  // namespace dem::output
