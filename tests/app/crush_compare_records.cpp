// crush_compare_records A.h5 B.h5 RANKS_A RANKS_B: whether two `clastic crush` records of the
// same input hold bitwise the same results (every dataset of /grains, /weibull, /breaks and
// /curves), and were written by runs on RANKS_A and RANKS_B MPI ranks. Exit 0 when they are the
// same, 1 with the first difference otherwise. Used by the test app.crush_mpi_one_vs_two_ranks:
// each grain depends only on its seed, so the rank count must not change a single bit.
#include "clastic/core/record.hpp"

#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

namespace {

int fail(const std::string& why) {
  std::fprintf(stderr, "crush_compare_records: %s\n", why.c_str());
  return 1;
}

// Bitwise equality: the same doubles, NaN included; -0 and +0 differ.
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

} // namespace

int main(int argc, char** argv) try {
  if (argc != 5) return fail("usage: crush_compare_records A.h5 B.h5 RANKS_A RANKS_B");
  const clastic::RecordReader a(argv[1]), b(argv[2]);
  // Both in record layout 2 (docs/records.md): integer quantities int64, one /breaks layout.
  for (const auto* r : {&a, &b})
    if (const auto bad = r->layout_problems(); !bad.empty())
      return fail(r->path() + ": not record layout 2: " + bad.front() +
                  (bad.size() > 1 ? " (and " + std::to_string(bad.size() - 1) + " more)" : ""));
  const std::int64_t ranks_a = std::stoll(argv[3]), ranks_b = std::stoll(argv[4]);
  if (a.integer_attribute("/", "mpi_ranks") != ranks_a)
    return fail(std::string(argv[1]) + " was not written by a run on " + argv[3] + " ranks");
  if (b.integer_attribute("/", "mpi_ranks") != ranks_b)
    return fail(std::string(argv[2]) + " was not written by a run on " + argv[4] + " ranks");

  std::vector<std::string> groups = {"grains", "weibull/rank", "weibull/mle", "breaks"};
  const auto curves_a = a.list("curves"), curves_b = b.list("curves");
  if (curves_a != curves_b) return fail("the records keep different curves");
  for (const auto& c : curves_a)
    groups.push_back("curves/" + c);

  std::size_t n_sets = 0, n_values = 0;
  for (const auto& g : groups) {
    if (!a.has(g) || !b.has(g)) return fail("group /" + g + " is missing from a record");
    const auto names = a.list(g);
    if (names != b.list(g)) return fail("group /" + g + " holds different datasets");
    for (const auto& name : names) {
      const std::string path = g + "/" + name;
      const auto x = a.reals(path), y = b.reals(path);
      if (!same_bits(x, y)) {
        for (std::size_t i = 0; i < x.size() && i < y.size(); ++i)
          if (std::memcmp(&x[i], &y[i], sizeof(double)) != 0)
            return fail("/" + path + "[" + std::to_string(i) + "]: " + std::to_string(x[i]) +
                        " against " + std::to_string(y[i]));
        return fail("/" + path + ": " + std::to_string(x.size()) + " against " +
                    std::to_string(y.size()) + " values");
      }
      ++n_sets;
      n_values += x.size();
    }
  }
  // 64-bit seeds do not survive a conversion to double: compare them as integers.
  if (a.integers("grains/seed") != b.integers("grains/seed")) return fail("the seeds differ");

  // The comparison must have compared something: grains that failed and broke bonds.
  const auto failed = a.reals("grains/failed");
  std::size_t n_failed = 0;
  for (double f : failed)
    n_failed += f == 1.0;
  if (n_failed == 0) return fail("no grain failed: nothing to compare");
  if (a.reals("breaks/step").empty()) return fail("no bond broke: nothing to compare");
  std::printf("crush_compare_records: %zu datasets, %zu values bitwise equal; %zu of %zu grains "
              "failed\n",
              n_sets, n_values, n_failed, failed.size());
  return 0;
} catch (const std::exception& e) {
  return fail(e.what());
}
