// Every declared parameter table, in documentation order: `clastic params` prints them
// (docs/parameters.md) and the test ParamUnits (tests/app/test_param_units.cpp) checks them
// against the glossary. A new input table is added here, and so is documented and checked.
#include "commands.hpp"

#include "clastic/constitutive/element_test_io.hpp"
#include "clastic/constitutive/mcc.hpp"
#include "clastic/constitutive/model.hpp"
#include "clastic/dem/crush/crush.hpp"
#include "clastic/dem/grains/grain.hpp"
#include "clastic/dem/grains/grain_strength.hpp"
#include "clastic/dem/io/scene.hpp"
#include "clastic/dem/lab/lab_input.hpp"
#include "clastic/dem/samples/sample_prepare.hpp"
#ifdef CLASTIC_HAVE_FEM
#include "clastic/fem/fem_params.hpp"
#endif
#ifdef CLASTIC_HAVE_CALIBRATION
#include "clastic/calibration/io.hpp"
#endif
#ifdef CLASTIC_HAVE_STUDY
#include "clastic/study/tables.hpp"
#endif

namespace clastic::app {

std::vector<const ParamTable*> all_param_tables() {
  std::vector<const ParamTable*> tables;
  // The material models of the registry, one table each (constitutive/model.hpp).
  for (const auto& m : constitutive::material_models())
    tables.push_back(&m.table());
  const std::vector<const ParamTable*> rest{
      &constitutive::integrator_param_table(),
      &constitutive::element_initial_param_table(),
      &constitutive::driver_param_table(),
      &dem::grain_param_table(),
      &dem::bond_strength_param_table(),
      &dem::scene_particles_param_table(),
      &dem::scene_generate_param_table(),
      &dem::scene_contact_param_table(),
      &dem::scene_bonds_param_table(),
      &dem::scene_wall_param_table(),
      &dem::scene_periodic_param_table(),
      &dem::scene_damping_param_table(),
      &dem::scene_gravity_param_table(),
      &dem::scene_time_param_table(),
      &dem::scene_run_param_table(), // scene.hpp
      &dem::crush_param_table(),
      &dem::sample_param_table(), // sample_prepare.hpp: clastic prepare
  };
  tables.insert(tables.end(), rest.begin(), rest.end());
  for (const auto* t : constitutive::stage_param_tables())
    tables.push_back(t); // element-test
  for (const auto* t : dem::lab_param_tables())
    tables.push_back(t); // clastic lab
#ifdef CLASTIC_HAVE_FEM
  for (const auto* t : fem::fem_param_tables())
    tables.push_back(t); // clastic fem
#endif
#ifdef CLASTIC_HAVE_CALIBRATION
  for (const auto* t : calibration::calibration_param_tables())
    tables.push_back(t); // calibrate
#endif
#ifdef CLASTIC_HAVE_STUDY
  for (const auto* t : study::study_param_tables())
    tables.push_back(t); // clastic study
#endif
  return tables;
}

} // namespace clastic::app
