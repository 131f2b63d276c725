// Element tests from input files and into records (docs/element-test.md): the declared tables
// of the `initial`, `driver` and `stages` sections, reading a whole input with file:line errors,
// the embedded demo, and the HDF5 record / CSV of a run.
#pragma once

#include "clastic/constitutive/element_test.hpp"
#include "clastic/constitutive/mcc.hpp"
#include "clastic/constitutive/model.hpp"
#include "clastic/core/params.hpp"

#include <string>
#include <vector>

namespace clastic {
class InputFile;
class RecordWriter;
} // namespace clastic

namespace clastic::constitutive {

/// An element test as read from an input file.
struct ElementTestSetup {
  MaterialPtr material; ///< built through the registry from the `material` section
  StepOptions integrator;
  DriverOptions driver;
  double p0 = 0, pc0 = 0, e0 = 0; ///< isotropic initial state
  std::vector<Stage> stages;
  std::vector<ParamValues> values; ///< every section read, for the record's /parameters
};

const ParamTable& element_initial_param_table();
const ParamTable& driver_param_table();
/// One table per stage kind, section "stages.<kind>", in documentation order.
const std::vector<const ParamTable*>& stage_param_tables();

/// Reads and checks a whole element-test input: sections material (required), integrator,
/// driver (optional), initial and stages (required). Throws InputError naming file:line, key,
/// value and what is allowed.
ElementTestSetup read_element_test(const InputFile& input);

/// The embedded default run of `clastic element-test` (crushable sand: isotropic compression to
/// 40 MPa, unloading to 20 MPa, a drained triaxial probe through yield, unloading, an undrained
/// probe).
const std::string& element_test_demo_input();

/// The initial material state of a setup (the material's isotropic state at p0, pc0, e0).
MaterialState initial_state(const ElementTestSetup& setup);
/// MCC's step function (for drivers and tests that build MccParameters themselves).
StepFunction mcc_step_function(const MccParameters& par, const StepOptions& opt);

/// Series (/series/<glossary name>, tensors sigma and eps as steps x 6), stage reports
/// (/stages/stage_type, stage_status, stage_message) and parameters of a run; the caller adds
/// provenance and commits.
void write_element_test_record(RecordWriter& w, const ElementTestSetup& setup,
                               const ElementTestResult& r);
/// Every scalar series as one CSV (header name[unit]), written atomically.
void write_element_test_csv(const std::string& path, const ElementTestResult& r);

} // namespace clastic::constitutive
