// Boom parts: mass, CM distance and inertia about the boom CM of the portion
// of a radial wire boom that lies inside [0, X] of its length (the paper's
// continuous model: every part is of uniform density and a break keeps the
// part of it that lies inboard of the cut; a cut sphere keeps a spherical cap).
#pragma once
#include <string>
#include <vector>

namespace boomtab {

enum class PartKind { Rod, Cylinder, Sphere };

struct Part {
  PartKind kind = PartKind::Rod;
  double length_m = 0;        // rod, cylinder; sphere: its diameter
  double linear_density = 0;  // rod only, kg/m
  double radius_m = 0;        // cylinder radius; sphere: diameter / 2
  double mass_kg = 0;         // cylinder, sphere; rod: density × length
};

// How a break through a cylinder or sphere is modelled.
enum class HardwareCut {
  Continuous,  // the paper's model: uniform density, cut where the break is
  Lumped       // real hardware: kept whole if the break is outboard of its
               // centre, lost whole otherwise (effect `lumped_hardware`)
};

// Mass properties of a kept portion along the boom axis (BDCS: x along the
// boom, origin at the attachment). Axial symmetry: J = diag(ja, jt, jt).
struct BoomMass {
  double mass = 0;  // kg
  double cm = 0;    // m from the attachment along the boom
  double ja = 0;    // axial moment about the boom CM, kg m^2
  double jt = 0;    // transverse moment about the boom CM, kg m^2
};

// Boom geometry helper: part start positions and total length.
struct BoomParts {
  std::vector<Part> parts;
  double length() const;
  // start of part i along the boom (i == parts.size() gives the length)
  double part_start(size_t i) const;
  double total_mass() const;
  // Kept portion [0, x] (x clamped to [0, L]).
  BoomMass kept(double x, HardwareCut cut = HardwareCut::Continuous) const;
  // Boundaries between parts, including 0 and L, ascending.
  std::vector<double> boundaries() const;
  // Name of the part that holds the break location x ("main wire",
  // "preamplifier", ...): used for regime labels.
  std::string region_name(double x) const;
};

// Single-part building blocks, exposed for the tests: the portion of a part
// of kind k from its start up to local length h (0 <= h <= length).
BoomMass part_portion(const Part& p, double h);

}  // namespace boomtab
