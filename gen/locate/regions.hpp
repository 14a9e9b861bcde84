// Stretches of a boom where breaks behave alike, taken from each boom's own
// parts (no spacecraft's numbers in the code): the first part -- the main
// wire -- in three (its inner 3.5 %, where the MPA shift hardly changes
// with X; its body; its outer 1.75 %, just before the hardware), then every
// further part on its own (preamplifier, thin wire, sphere, ...).  The
// break-location studies stratify their trials over these regions and
// report per region; the plots place their example breaks in them.
#pragma once
#include <string>
#include <vector>

#include "model/spacecraft.hpp"

namespace boomtab {

constexpr double kInnerShare = 0.035;   // of the first part
constexpr double kOuterShare = 0.0175;  // of the first part

struct BoomRegion {
  int index = 0;  // region index, the same for every boom (see boom_regions)
  double lo_m = 0, hi_m = 0;
};

// Region r of a boom: 0, 1, 2 the first part's inner share, body and outer
// share; 2 + p part p (p >= 1).  Regions a boom does not have are absent.
std::vector<BoomRegion> boom_regions(const BoomParts& bp);

// The regions of a spacecraft: the union over its booms, with a name
// ("main wire, inner 3.5 %", "main wire", "main wire, outer 1.75 %",
// "preamplifier", "thin wire", "sphere" for an MMS-like boom) taken from
// the first boom that has each.
struct RegionInfo {
  std::string name;
  std::vector<int> booms;  // 0-based booms that have the region
  bool tip = false;        // the last part of the booms that have it: the tip hardware
};
std::vector<RegionInfo> spacecraft_regions(const Spacecraft& sc);

// The region a boom's region list gives for index r (nullptr: none).
const BoomRegion* find_region(const std::vector<BoomRegion>& rs, int r);

}  // namespace boomtab
