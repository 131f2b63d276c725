// dem_compare_records A.h5 B.h5 [STEP]: whether two `clastic dem run` records of one scene hold
// bitwise the same results: every dataset of /series, /breaks and /final. With STEP, bonds must
// also have broken both up to and after that step (the histories crossed it). Exit 0 when all
// holds, 1 with the first difference otherwise. Used by app.dem_resume_bitwise (a run resumed from
// a checkpoint must end where the uninterrupted run ends, to the bit).
#include "clastic/core/record.hpp"

#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

namespace {

int fail(const std::string& why) {
  std::fprintf(stderr, "dem_compare_records: %s\n", why.c_str());
  return 1;
}

} // namespace

int main(int argc, char** argv) try {
  if (argc != 3 && argc != 4) return fail("usage: dem_compare_records A.h5 B.h5 [STEP]");
  const clastic::RecordReader a(argv[1]), b(argv[2]);
  // Both in record layout 2 (docs/records.md): integer quantities int64, one /breaks layout.
  for (const auto* r : {&a, &b})
    if (const auto bad = r->layout_problems(); !bad.empty())
      return fail(r->path() + ": not record layout 2: " + bad.front() +
                  (bad.size() > 1 ? " (and " + std::to_string(bad.size() - 1) + " more)" : ""));
  std::size_t n_sets = 0, n_values = 0;
  for (const std::string g : {"series", "breaks", "final"}) {
    if (a.has(g) != b.has(g)) return fail("group /" + g + " is in one record only");
    if (!a.has(g)) continue;
    const auto names = a.list(g);
    if (names != b.list(g)) return fail("group /" + g + " holds different datasets");
    for (const auto& name : names) {
      const std::string path = g + "/" + name;
      if (a.shape(path) != b.shape(path)) return fail("/" + path + ": different shapes");
      const auto x = a.reals(path), y = b.reals(path);
      // Bitwise: -0 and +0 differ, NaN equals itself.
      if (x.size() != y.size() ||
          (!x.empty() && std::memcmp(x.data(), y.data(), x.size() * sizeof(double)) != 0)) {
        for (std::size_t i = 0; i < x.size() && i < y.size(); ++i)
          if (std::memcmp(&x[i], &y[i], sizeof(double)) != 0)
            return fail("/" + path + "[" + std::to_string(i) + "]: " + std::to_string(x[i]) +
                        " against " + std::to_string(y[i]));
        return fail("/" + path + ": sizes differ");
      }
      ++n_sets;
      n_values += x.size();
    }
  }
  if (n_sets == 0) return fail("no datasets: nothing compared");
  if (argc == 4) {
    const double split = std::stod(argv[3]);
    std::size_t before = 0, after = 0;
    for (double st : a.has("breaks") ? a.reals("breaks/step") : std::vector<double>{})
      (st <= split ? before : after) += 1;
    if (before == 0 || after == 0)
      return fail("bonds broke " + std::to_string(before) + " times up to step " + argv[3] +
                  " and " + std::to_string(after) + " times after: the scene tests too little");
    std::printf("dem_compare_records: %zu breaks up to step %s, %zu after\n", before, argv[3],
                after);
  }
  std::printf("dem_compare_records: %zu datasets, %zu values bitwise equal\n", n_sets, n_values);
  return 0;
} catch (const std::exception& e) {
  return fail(e.what());
}
