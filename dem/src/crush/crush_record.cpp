// Populations of platen tests and their record (crush.hpp, docs/grains.md section 5).
#include "clastic/core/mpi.hpp"
#include "clastic/core/record.hpp"
#include "clastic/dem/crush/crush.hpp"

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
  w.write("grains/strength", column([](const CrushOutcome& o) { return o.strength; }));
  w.write("grains/peak_force", column([](const CrushOutcome& o) { return o.peak_force; }));
  w.write("grains/peak_displacement",
          column([](const CrushOutcome& o) { return o.peak_displacement; }));
  w.write("grains/initial_gap", column([](const CrushOutcome& o) { return o.initial_gap; }));
  w.write("grains/bonds_broken", column([](const CrushOutcome& o) { return o.bonds_broken; }));
  w.write("grains/n_fragments", column([](const CrushOutcome& o) { return o.n_fragments; }));
  w.write("grains/largest_fragment",
          column([](const CrushOutcome& o) { return o.largest_fragment; }));
  w.write("grains/failed", column([](const CrushOutcome& o) { return o.failed ? 1 : 0; }));
  std::vector<std::int64_t> seeds;
  for (const auto& x : g)
    seeds.push_back(static_cast<std::int64_t>(x.seed));
  w.write("grains/seed", seeds);
  if (!c.runs.empty()) {
    w.attribute("/grains", "n_balls", double(c.runs.front().n_balls));
    w.attribute("/grains", "n_bonds", double(c.runs.front().n_bonds));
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

  // Every break of every grain, in grain order then time order.
  std::vector<std::int64_t> grain, step, mode;
  std::vector<double> time, pos, fn, fs;
  for (std::size_t i = 0; i < c.runs.size(); ++i)
    for (const auto& e : c.runs[i].breaks) {
      grain.push_back(static_cast<std::int64_t>(i));
      step.push_back(e.step);
      mode.push_back(static_cast<std::int64_t>(e.mode));
      time.push_back(e.time);
      pos.insert(pos.end(), {e.position.x, e.position.y, e.position.z});
      fn.push_back(e.fn);
      fs.push_back(e.fs);
    }
  w.write("breaks/grain_id", grain);
  w.write("breaks/step", step);
  w.write("breaks/mode", mode);
  w.write("breaks/time", time);
  w.write("breaks/position", pos, time.size(), 3);
  w.write("breaks/normal_force", fn);
  w.write("breaks/shear_force", fs);
}

} // namespace clastic::dem
