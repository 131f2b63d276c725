// Populations of platen tests and their record (crush.hpp, docs/grains.md section 5).
#include "clastic/core/mpi.hpp"
#include "clastic/core/record.hpp"
#include "clastic/dem/crush/crush.hpp"
#include "clastic/dem/io/run.hpp"

#include <fmt/format.h>

namespace clastic::dem {

CrushPopulation crush_population(const CrushSetup& setup) {
  CrushPopulation c;
  c.runs.resize(setup.n_grains);
  // Each thread writes only its grain's slot of `runs`: no sharing.
  c.population = run_population(
      setup.n_grains, setup.seed, setup.threads,
      [&](std::size_t i, std::uint64_t seed) {
        CrushRun r = crush_grain(setup.grain, setup.bonds, setup.platen, seed);
        if (i >= setup.curves) r.curve = {};
        const CrushOutcome o = r.outcome;
        c.runs[i] = std::move(r);
        return o;
      },
      setup.confidence);
  if (mpi::size() > 1) {
    // Each rank holds the runs of its own grains; afterwards every rank holds all of them.
    std::vector<std::string> bytes(setup.n_grains);
    for (std::size_t i = 0; i < setup.n_grains; ++i)
      if (mpi::mine(i)) bytes[i] = pack_crush_run(c.runs[i]);
    bytes = mpi::combine_bytes(bytes);
    for (std::size_t i = 0; i < setup.n_grains; ++i)
      c.runs[i] = unpack_crush_run(bytes[i]);
  }
  return c;
}

void write_crush_record(RecordWriter& w, const CrushSetup& setup, const CrushPopulation& c) {
  for (const auto& v : setup.values)
    w.parameters(v);
  const auto& g = c.population.grains;
  const auto column = [&](auto get) {
    std::vector<double> out;
    out.reserve(g.size());
    for (const auto& x : g)
      out.push_back(static_cast<double>(get(x)));
    return out;
  };
  const auto count = [&](auto get) {
    std::vector<std::int64_t> out;
    out.reserve(g.size());
    for (const auto& x : g)
      out.push_back(static_cast<std::int64_t>(get(x)));
    return out;
  };
  w.write("grains/strength", column([](const CrushOutcome& o) { return o.strength; }));
  w.write("grains/peak_force", column([](const CrushOutcome& o) { return o.peak_force; }));
  w.write("grains/peak_displacement",
          column([](const CrushOutcome& o) { return o.peak_displacement; }));
  w.write("grains/initial_gap", column([](const CrushOutcome& o) { return o.initial_gap; }));
  w.write("grains/bonds_broken", count([](const CrushOutcome& o) { return o.bonds_broken; }));
  w.write("grains/n_fragments", count([](const CrushOutcome& o) { return o.n_fragments; }));
  w.write("grains/largest_fragment",
          count([](const CrushOutcome& o) { return o.largest_fragment; }));
  w.write("grains/failed", count([](const CrushOutcome& o) { return o.failed ? 1 : 0; }));
  // uint64 seeds: the int64 of the same bits (above 2^63 - 1 negative; glossary "seed").
  w.write("grains/seed", count([](const CrushOutcome& o) { return o.seed; }));
  if (!c.runs.empty()) {
    w.attribute("/grains", "n_balls", std::int64_t(c.runs.front().n_balls));
    w.attribute("/grains", "n_bonds", std::int64_t(c.runs.front().n_bonds));
    w.attribute("/grains", "bounding_diameter", c.runs.front().bounding_diameter);
  }
  w.attribute("/grains", "strength_definition",
              "sigma = F_peak / D^2, D the grain's bounding diameter; F the mean of the two "
              "platen forces; F_peak the largest force before it first falls below "
              "(1 - crush.drop_fraction) of it");
  if (c.population.rank.n > 0) write_weibull(w, "weibull", c.population.rank, c.population.mle);

  for (std::size_t i = 0; i < c.runs.size() && i < setup.curves; ++i) {
    const auto& cu = c.runs[i].curve;
    const std::string p = fmt::format("curves/grain_{}/", i);
    w.write(p + "displacement", cu.displacement);
    w.write(p + "force", cu.force);
    w.write(p + "force_upper", cu.force_upper);
    w.write(p + "force_lower", cu.force_lower);
    w.write(p + "bonds_broken", cu.bonds_broken);
    w.attribute("/" + p.substr(0, p.size() - 1), "time_step", c.runs[i].dt);
  }

  // Every break of every grain, in grain order then time order; grain_id is the grain's
  // index in the population (the row of grains/*).
  std::vector<BreakEvent> breaks;
  for (std::size_t i = 0; i < c.runs.size(); ++i)
    for (BreakEvent e : c.runs[i].breaks) {
      e.grain = static_cast<std::int32_t>(i);
      breaks.push_back(e);
    }
  write_break_events(w, "breaks", breaks);
}

} // namespace clastic::dem
