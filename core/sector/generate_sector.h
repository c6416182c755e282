// Random sector traffic for tests, benchmarks and demos: aircraft in a
// square sector with airliner speeds, random headings and flight levels, and
// a number of pairs aimed at each other (seeded conflicts). Same options =>
// the same sector.
#ifndef CDR_CORE_SECTOR_GENERATE_SECTOR_H_
#define CDR_CORE_SECTOR_GENERATE_SECTOR_H_

#include <cstdint>

#include "core/sector/sector.h"

namespace cdr {

struct SectorGeneratorOptions {
  uint64_t seed = 1;
  int aircraft = 10;
  // Pairs aimed to meet within the horizon (at most aircraft / 2). Others
  // may conflict by chance.
  int conflicting_pairs = 2;
  double side_m = 200'000;  // the square, centred on the origin
  double min_speed_mps = 120, max_speed_mps = 250;
  // Flight levels: `levels` of them, `level_spacing_m` apart from `lowest_level_m`.
  double lowest_level_m = 6096;  // FL200
  double level_spacing_m = 304.8;  // 1000 ft
  int levels = 20;
  ProtectedZone zone{9260.0, 304.8};  // 5 NM, 1000 ft
  double step_s = 10.0;
  int horizon_steps = 12;
  // A seeded pair meets between these fractions of the look-ahead, its
  // closest approach up to `max_miss_fraction` of the zone's horizontal radius.
  double meet_from = 0.5, meet_to = 0.9;
  double max_miss_fraction = 0.3;
  // Heading difference of a seeded pair, degrees (180 = head-on), at least.
  double min_crossing_deg = 45;
};

// Every aircraft: the paper's horizontal modes (CV, turns of 1 and 2 deg/s
// each way), costs |w_j - w_i|, start, end and plan CV; intent the paper's
// intruder model (CV and 1 deg/s turns, mu = 0.8, 0.1, 0.1); position sd
// 50 m, velocity sd 1 m/s; maneuverable, priority 0, ids "AC000", "AC001", ...
// The seeded pairs are aircraft (0, 1), (2, 3), ... No two aircraft start
// within twice the zone's horizontal radius at less than its vertical radius
// apart (each placement redrawn up to 100 times).
Sector GenerateSector(const SectorGeneratorOptions& options);

}  // namespace cdr

#endif  // CDR_CORE_SECTOR_GENERATE_SECTOR_H_
