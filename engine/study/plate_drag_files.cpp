#include "study/plate_drag_files.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "io/binary_io.hpp"
#include "io/json.hpp"

namespace dem {

std::string dragStateJson(const DragState& s) {
  io::JsonWriter j;
  j.number("x0_m", s.x0);
  j.number("y0_m", s.y0);
  j.number("z0_m", s.z0);
  j.number("t_start_s", s.tStart);
  j.integer("removed", s.removed);
  j.number("wall_s", s.wallBefore);
  j.number("drag_wall_s", s.dragWallBefore);
  j.numbers("partial", {s.partial.t0, s.partial.tw, s.partial.ts, s.partial.xw, s.partial.fx,
                        s.partial.fy, s.partial.fz, s.partial.open ? 1.0 : 0.0});
  return j.text();
}

bool readDragState(const std::string& path, DragState& s) {
  auto t = io::readFile(path);
  if (!t) return false;
  s.x0 = io::jsonNumber(*t, "x0_m");
  s.y0 = io::jsonNumber(*t, "y0_m");
  s.z0 = io::jsonNumber(*t, "z0_m");
  s.tStart = io::jsonNumber(*t, "t_start_s");
  s.removed = int64_t(io::jsonNumber(*t, "removed"));
  std::string v;
  const bool timed = io::jsonValue(*t, "wall_s", v) && io::jsonValue(*t, "drag_wall_s", v);
  s.wallBefore = timed ? io::jsonNumber(*t, "wall_s") : -1.0;
  s.dragWallBefore = timed ? io::jsonNumber(*t, "drag_wall_s") : -1.0;
  if (!io::jsonValue(*t, "partial", v)) return false;
  double a[8];
  if (std::sscanf(v.c_str(), "[%lf, %lf, %lf, %lf, %lf, %lf, %lf, %lf]", &a[0], &a[1], &a[2],
                  &a[3], &a[4], &a[5], &a[6], &a[7]) != 8)
    return false;
  s.partial = {a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7] != 0.0};
  return true;
}

std::string dragCsv(const std::vector<DragSample>& s) {
  std::ostringstream o;
  o.precision(12);
  o << "t_s,X_m,Fx_N,Fy_N,Fz_N\n";
  for (const DragSample& d : s) o << d.t << ',' << d.X << ',' << d.fx << ',' << d.fy << ',' << d.fz << '\n';
  return o.str();
}

bool readDragCsv(const std::string& path, std::vector<DragSample>& out) {
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return false;
  while (std::getline(in, line)) {
    DragSample d;
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf", &d.t, &d.X, &d.fx, &d.fy, &d.fz) != 5)
      return false;
    out.push_back(d);
  }
  return true;
}

std::string profileCsv(const SurfaceProfile& p) {
  std::ostringstream s;
  s.precision(17);  // round-trips: a resumed drag reads the profile before back from this file
  const bool vol = p.volume.size() == p.x.size();
  s << "x_m,h_m,h_full_width_m" << (vol ? ",particle_volume_m3" : "") << '\n';
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    s << p.x[i] << ',' << p.h[i] << ',' << p.hFull[i];
    if (vol) s << ',' << p.volume[i];
    s << '\n';
  }
  return s.str();
}

bool readProfile(const std::string& path, SurfaceProfile& p) {
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return false;
  const bool vol = line.find("particle_volume_m3") != std::string::npos;
  while (std::getline(in, line)) {
    double x, h, hf, v;
    const int want = vol ? 4 : 3;
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &x, &h, &hf, &v) < want) return false;
    p.x.push_back(x);
    p.h.push_back(h);
    p.hFull.push_back(hf);
    if (vol) p.volume.push_back(v);
  }
  return !p.x.empty();
}

}  // namespace dem
