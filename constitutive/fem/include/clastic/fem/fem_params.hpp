// Declared parameters of a `clastic fem` input file (docs/fem.md) and reading them into a
// FemConfig. Sections of the file:
//   mesh, material (model: any registered one, constitutive/model.hpp), integrator (models
//   that use one), initial_stress,
//   boundary (a list), controls (a list), loading, solver, output.
#pragma once

#include "clastic/core/input.hpp"
#include "clastic/core/params.hpp"
#include "clastic/fem/config.hpp"

#include <vector>

namespace clastic::fem {

const ParamTable& mesh_param_table();
const ParamTable& boundary_param_table();
const ParamTable& control_param_table();
const ParamTable& initial_stress_param_table();
const ParamTable& loading_param_table();
const ParamTable& solver_param_table();
const ParamTable& output_param_table();

/// Every table above, for `clastic params`.
std::vector<const ParamTable*> fem_param_tables();

/// A FemConfig read from the whole file, with every relation checked (file:line messages).
/// `values` receives the ParamValues of each section, for the record's provenance.
FemConfig read_fem_config(const Section& root, std::vector<ParamValues>* values = nullptr);

} // namespace clastic::fem
