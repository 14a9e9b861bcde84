#include "locate/regions.hpp"

#include <algorithm>

namespace boomtab {

std::vector<BoomRegion> boom_regions(const BoomParts& bp) {
  std::vector<BoomRegion> r;
  const std::vector<double> b = bp.boundaries();
  const double l1 = b[1] - b[0];
  r.push_back({0, b[0], b[0] + kInnerShare * l1});
  r.push_back({1, b[0] + kInnerShare * l1, b[1] - kOuterShare * l1});
  r.push_back({2, b[1] - kOuterShare * l1, b[1]});
  for (size_t p = 1; p + 1 < b.size(); ++p) r.push_back({2 + static_cast<int>(p), b[p], b[p + 1]});
  return r;
}

const BoomRegion* find_region(const std::vector<BoomRegion>& rs, int r) {
  for (const auto& x : rs)
    if (x.index == r) return &x;
  return nullptr;
}

std::vector<RegionInfo> spacecraft_regions(const Spacecraft& sc) {
  std::vector<RegionInfo> out;
  for (size_t k = 0; k < sc.booms.size(); ++k) {
    const BoomParts& bp = sc.booms[k].parts;
    for (const BoomRegion& g : boom_regions(bp)) {
      if (static_cast<int>(out.size()) <= g.index) out.resize(g.index + 1);
      RegionInfo& ri = out[g.index];
      if (ri.booms.empty()) {
        const std::string part = bp.region_name(0.5 * (g.lo_m + g.hi_m));
        ri.name = g.index == 0   ? part + ", inner 3.5 %"
                  : g.index == 2 ? part + ", outer 1.75 %"
                                 : part;
        ri.tip = g.index >= 3 && g.index == static_cast<int>(bp.parts.size()) + 1;
      }
      ri.booms.push_back(static_cast<int>(k));
    }
  }
  return out;
}

}  // namespace boomtab
