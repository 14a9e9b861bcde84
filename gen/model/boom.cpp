#include "model/boom.hpp"

#include <algorithm>
#include <cmath>

namespace boomtab {

double BoomParts::length() const {
  return part_start(parts.size());
}

double BoomParts::part_start(size_t i) const {
  double s = 0;
  for (size_t k = 0; k < i && k < parts.size(); ++k) s += parts[k].length_m;
  return s;
}

double BoomParts::total_mass() const {
  double m = 0;
  for (const Part& p : parts) m += p.mass_kg;
  return m;
}

std::vector<double> BoomParts::boundaries() const {
  std::vector<double> b{0.0};
  for (size_t i = 0; i < parts.size(); ++i) b.push_back(part_start(i + 1));
  return b;
}

std::string BoomParts::region_name(double x) const {
  int rods = 0;
  for (size_t i = 0; i < parts.size(); ++i) {
    const Part& p = parts[i];
    if (p.kind == PartKind::Rod) ++rods;
    const bool last = i + 1 == parts.size();
    if (x < part_start(i + 1) || last) {
      switch (p.kind) {
        case PartKind::Rod:
          return rods == 1 ? "main wire" : "thin wire";
        case PartKind::Cylinder:
          return "preamplifier";
        case PartKind::Sphere:
          return "sphere";
      }
    }
  }
  return "none";
}

BoomMass part_portion(const Part& p, double h) {
  BoomMass r;
  h = std::clamp(h, 0.0, p.length_m);
  if (h <= 0) return r;
  switch (p.kind) {
    case PartKind::Rod:
      r.mass = p.linear_density * h;
      r.cm = h / 2;
      r.jt = r.mass * h * h / 12;
      break;
    case PartKind::Cylinder:
      r.mass = p.mass_kg * h / p.length_m;
      r.cm = h / 2;
      r.ja = r.mass * p.radius_m * p.radius_m / 2;
      r.jt = r.mass * (3 * p.radius_m * p.radius_m + h * h) / 12;
      break;
    case PartKind::Sphere: {
      // Spherical cap of height h measured from the inner pole (u = distance
      // from the pole); disk radius^2 = u (2a - u). Written in u rather than
      // in the centre coordinate so small caps do not cancel catastrophically.
      const double a = p.radius_m;
      const double rho_pi = p.mass_kg / (4.0 / 3.0 * a * a * a);  // rho * pi
      const double h2 = h * h, h3 = h2 * h, h4 = h3 * h, h5 = h4 * h;
      r.mass = rho_pi * (a * h2 - h3 / 3);
      r.cm = h * (8 * a - 3 * h) / (4 * (3 * a - h));
      r.ja = rho_pi / 2 * (4 * a * a * h3 / 3 - a * h4 + h5 / 5);
      const double jt_pole = rho_pi * (a * a * h3 / 3 + a * h4 / 4 - 3 * h5 / 20);
      r.jt = jt_pole - r.mass * r.cm * r.cm;
      break;
    }
  }
  return r;
}

BoomMass BoomParts::kept(double x, HardwareCut cut) const {
  const double L = length();
  x = std::clamp(x, 0.0, L);
  // Gather the kept portion of every part, then combine about the boom CM
  // (parallel-axis theorem along the boom axis, the paper's Eqs. 24-25).
  double m = 0, s1 = 0, ja = 0;
  struct Piece {
    double m, c, jt;
  };
  std::vector<Piece> pieces;
  pieces.reserve(parts.size());
  for (size_t i = 0; i < parts.size(); ++i) {
    const double s0 = part_start(i);
    const Part& p = parts[i];
    double h = x - s0;
    if (cut == HardwareCut::Lumped && p.kind != PartKind::Rod)
      h = (x >= s0 + p.length_m / 2) ? p.length_m : 0.0;
    const BoomMass q = part_portion(p, h);
    if (q.mass <= 0) continue;
    pieces.push_back({q.mass, s0 + q.cm, q.jt});
    m += q.mass;
    s1 += q.mass * (s0 + q.cm);
    ja += q.ja;
  }
  BoomMass r;
  if (m <= 0) return r;
  r.mass = m;
  r.cm = s1 / m;
  r.ja = ja;
  for (const Piece& pc : pieces) {
    const double dx = pc.c - r.cm;
    r.jt += pc.jt + pc.m * dx * dx;
  }
  return r;
}

}  // namespace boomtab
