// One name, one quantity (style guide point 5): every declared input parameter whose key is also
// a glossary name carries the glossary's unit. The tables checked are those of `clastic params`
// (app/param_tables.cpp, which docs/parameters.md is generated from), so a new table is checked
// as soon as it is documented. The FE loading's `dt` (a step of the dimensionless load factor,
// unit "-") under the name of the DEM time step (glossary `dt`, s) is what this would have caught.
#include "commands.hpp"

#include "clastic/core/glossary.hpp"
#include "clastic/core/params.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

namespace {

/// "section.key: unit U, the glossary's U' (meaning)" for each declared key of `tables` that is
/// a glossary name with another unit; `seen`: how many keys were glossary names.
std::vector<std::string> unit_conflicts(const std::vector<const clastic::ParamTable*>& tables,
                                        std::size_t& seen) {
  std::vector<std::string> bad;
  seen = 0;
  for (const auto* t : tables)
    for (const auto& s : t->specs()) {
      const auto* g = clastic::glossary_find(s.name);
      if (!g) continue;
      ++seen;
      if (s.unit != g->unit)
        bad.push_back(fmt::format("{}.{}: unit '{}', the glossary's {} is '{}' ({})", t->section(),
                                  s.name, s.unit, g->name, g->unit, g->description));
    }
  return bad;
}

} // namespace

TEST(ParamUnits, EveryKeyThatIsAGlossaryNameHasItsUnit) {
  const auto tables = clastic::app::all_param_tables();
  std::size_t seen = 0;
  const auto bad = unit_conflicts(tables, seen);
  EXPECT_EQ(bad, std::vector<std::string>{})
      << "rename the key (and declare the old one with ParamTable::renamed) or give the quantity "
         "its own glossary name (core/src/glossary.cpp)";
  // Not vacuous: the DEM time step, densities, strengths and seeds are glossary names.
  EXPECT_GE(seen, 10u);
}

// The list is the documented one: the tables of every module built, the FE loading among them.
TEST(ParamUnits, TheCheckedTablesAreThoseOfClasticParams) {
  std::set<std::string> sections;
  for (const auto* t : clastic::app::all_param_tables())
    sections.insert(t->section());
  for (const char* s : {"material", "time", "particles", "grain", "crush"})
    EXPECT_TRUE(sections.count(s)) << s;
#ifdef CLASTIC_HAVE_FEM
  EXPECT_TRUE(sections.count("fem.loading"));
  EXPECT_TRUE(sections.count("fem.boundary[]"));
#endif
}

// The check itself: a pseudo-time step declared as `dt` in "-" (what fem.loading had) is found,
// naming the table, the key and both units; the same key in s is not.
TEST(ParamUnits, AKeyWithAnotherUnitIsFound) {
  const clastic::ParamTable wrong("loading", "test",
                                  {clastic::positive("dt", "-", 0.1, "first step"),
                                   clastic::positive("load_step_max", "-", 0.1, "largest step")});
  const clastic::ParamTable right("time", "test", {clastic::positive("dt", "s", 1e-6, "step")});
  std::size_t seen = 0;
  const auto bad = unit_conflicts({&wrong, &right}, seen);
  EXPECT_EQ(seen, 2u);
  ASSERT_EQ(bad.size(), 1u);
  EXPECT_NE(bad[0].find("loading.dt: unit '-', the glossary's dt is 's'"), std::string::npos)
      << bad[0];
}
