// Contacts of a prepared sample by kind (sample.hpp): how a sample in its box is held together.
// A loose e0-box sample (initial_stress 0, docs/soil-samples.md) may have few grain-grain and
// wall contacts or none; the preparation reports both.
#include "clastic/dem/samples/sample.hpp"

namespace clastic::dem {

SampleContacts count_contacts(const System& s) {
  SampleContacts c;
  const auto& p = s.balls;
  const auto& pairs = s.pairs();
  // Touching as measure() counts it: centre distance below the sum of the radii (the pair list
  // holds candidates within the skin too, and no intact bond).
  for (std::size_t q = 0; q < pairs.size(); ++q) {
    const Vec3 d = s.pair_separation(q);
    const double rs = p.r[pairs.i[q]] + p.r[pairs.j[q]];
    if (dot(d, d) >= rs * rs) continue;
    if (p.grain[pairs.i[q]] == p.grain[pairs.j[q]])
      ++c.within_grain;
    else
      ++c.grain_grain;
  }
  for (const auto& w : s.wall_states())
    c.wall += w.n_contacts;
  return c;
}

} // namespace clastic::dem
