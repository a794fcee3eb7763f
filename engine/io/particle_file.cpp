#include "dem/particle_file.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "io/binary_io.hpp"

namespace dem::io {

namespace {

constexpr const char* kColumns[] = {"x", "y", "z", "radius", "vx", "vy", "vz", "material"};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

// CSV when the line has a comma, otherwise whitespace-separated
std::vector<std::string> splitFields(const std::string& line) {
  std::vector<std::string> out;
  if (line.find(',') != std::string::npos) {
    std::size_t start = 0;
    for (;;) {
      const std::size_t c = line.find(',', start);
      out.push_back(trim(line.substr(start, c == std::string::npos ? c : c - start)));
      if (c == std::string::npos) break;
      start = c + 1;
    }
  } else {
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
      std::size_t j = i;
      while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
      if (j > i) out.push_back(line.substr(i, j - i));
      i = j;
    }
  }
  return out;
}

bool parseNumber(const std::string& s, double& v) {
  const char* b = s.data();
  const char* e = b + s.size();
  if (b != e && *b == '+') ++b;  // from_chars refuses a leading '+'
  const auto r = std::from_chars(b, e, v);
  return r.ec == std::errc() && r.ptr == e && std::isfinite(v);
}

// the column names of a layout with n columns
std::vector<std::string> layout(std::size_t n) {
  std::vector<int> idx = {0, 1, 2, 3};
  if (n == 5) idx.push_back(7);
  if (n >= 7) idx.insert(idx.end(), {4, 5, 6});
  if (n == 8) idx.push_back(7);
  std::vector<std::string> out;
  for (int i : idx) out.push_back(kColumns[i]);
  return out;
}

bool validColumnCount(std::size_t n) { return n == 4 || n == 5 || n == 7 || n == 8; }

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

Result<std::vector<ParticleRecord>> parseParticleText(const std::string& text,
                                                      const std::string& name,
                                                      const MaterialTable& materials,
                                                      int defaultMaterial) {
  std::vector<ParticleRecord> out;
  std::size_t columns = 0;  // fixed by the header or the first data line
  int columnsLine = 0;
  int lineNo = 0;
  std::size_t pos = 0;
  auto at = [&](int l) { return name + ":" + std::to_string(l) + ": "; };
  while (pos <= text.size()) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) eol = text.size();
    std::string line = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++lineNo;
    // comments and blank lines
    if (const auto h = line.find('#'); h != std::string::npos) line.resize(h);
    line = trim(line);
    if (line.empty()) continue;
    const std::vector<std::string> f = splitFields(line);
    double probe = 0.0;
    // a header: only before the first data line, its names in the documented order
    if (columns == 0 && !parseNumber(f[0], probe)) {
      const std::vector<std::string> want = layout(f.size());
      bool match = validColumnCount(f.size());
      for (std::size_t k = 0; match && k < f.size(); ++k) match = lower(f[k]) == want[k];
      if (!match)
        return Error{at(lineNo) + "expected a header 'x y z radius [vx vy vz] [material]' or "
                                  "a line of numbers, got '" + line + "'"};
      columns = f.size();
      columnsLine = lineNo;
      continue;
    }
    if (columns == 0) {
      if (!validColumnCount(f.size()))
        return Error{at(lineNo) + "expected 4, 5, 7 or 8 columns (x y z radius [vx vy vz] "
                                  "[material]), got " + std::to_string(f.size())};
      columns = f.size();
      columnsLine = lineNo;
    }
    if (f.size() != columns)
      return Error{at(lineNo) + "expected " + std::to_string(columns) + " columns as on line " +
                   std::to_string(columnsLine) + ", got " + std::to_string(f.size())};
    const std::vector<std::string> names = layout(columns);
    ParticleRecord r;
    r.line = lineNo;
    r.material = defaultMaterial;
    double v[7] = {};
    int nv = 0;
    for (std::size_t k = 0; k < columns; ++k) {
      const std::string col = "column " + std::to_string(k + 1) + " (" + names[k] + "): ";
      if (names[k] == "material") {
        const int m = materials.find(f[k]);
        if (m < 0)
          return Error{at(lineNo) + col + "expected a material name from the model, got '" +
                       f[k] + "'"};
        if (!(materials.material(m).density > 0.0))
          return Error{at(lineNo) + col + "expected a particle material (one with a density), "
                                          "got '" + f[k] + "'"};
        r.material = m;
        continue;
      }
      double x = 0.0;
      if (!parseNumber(f[k], x))
        return Error{at(lineNo) + col + "expected a finite number, got '" + f[k] + "'"};
      if (names[k] == "radius" && !(x > 0.0))
        return Error{at(lineNo) + col + "expected a radius > 0 (m), got '" + f[k] + "'"};
      v[nv++] = x;
    }
    r.position = Vec3(v[0], v[1], v[2]);
    r.radius = v[3];
    if (nv == 7) r.velocity = Vec3(v[4], v[5], v[6]);
    if (r.material < 0)
      return Error{at(lineNo) + "material: the file has no material column and the bed gives "
                                "no material; expected bed.file.material or a material column"};
    out.push_back(r);
  }
  return out;
}

Result<std::vector<ParticleRecord>> readParticleFile(const std::string& path,
                                                     const MaterialTable& materials,
                                                     int defaultMaterial) {
  Result<std::string> text = readFile(path);
  if (!text) return Error{text.error().message + " (the particle file of bed.file.path)"};
  return parseParticleText(*text, path, materials, defaultMaterial);
}

Result<std::vector<ParticleRecord>> readBedFile(const Model& m, const FileBedSpec& spec) {
  auto recs = readParticleFile(spec.path, m.materials, spec.material);
  if (!recs) return recs.error();
  // a container, when the model has one, must hold every centre
  const bool boxed = (m.container.size().array() > 0.0).all();
  for (const ParticleRecord& r : *recs)
    if (boxed && !m.container.contains(r.position))
      return Error{spec.path + ":" + std::to_string(r.line) +
                   ": x y z: expected a centre inside the container, got (" +
                   std::to_string(r.position.x()) + ", " + std::to_string(r.position.y()) + ", " +
                   std::to_string(r.position.z()) + ") m"};
  return recs;
}

Result<int64_t> addParticlesFromFile(World& w, const FileBedSpec& spec) {
  auto recs = readBedFile(w.model(), spec);  // checked whole before any particle is added
  if (!recs) return recs.error();
  for (const ParticleRecord& r : *recs) w.addParticle(r.position, r.radius, r.material, r.velocity);
  return int64_t(recs->size());
}

Result<std::string> formatParticleText(const World& w) {
  const ParticleState& p = w.particles();
  const MaterialTable& mt = w.model().materials;
  for (std::size_t k = 0; k < mt.size(); ++k)
    if (mt.material(int(k)).name.find_first_of(", \t#") != std::string::npos)
      return Error{"particle file: material name '" + mt.material(int(k)).name +
                   "' contains a comma, space or '#' and cannot be written as a column"};
  // id order, so the file does not depend on the engine's slot order
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
  std::string s = "# dem particle file: SI units (m, m/s), one particle per line\n"
                  "x,y,z,radius,vx,vy,vz,material\n";
  char buf[512];
  for (std::size_t i : order) {
    std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,", p.x[i], p.y[i],
                  p.z[i], p.radius[i], p.vx[i], p.vy[i], p.vz[i]);
    s += buf;
    s += mt.material(p.material[i]).name;
    s += '\n';
  }
  return s;
}

Status writeParticleFile(const std::string& path, const World& w) {
  Result<std::string> s = formatParticleText(w);
  if (!s) return Error{path + ": " + s.error().message};
  return writeFileAtomic(path, *s);
}

}  // namespace dem::io
