// `clastic calibrate FILE.yaml` (docs/calibration.md): the input's declared tables, reading a
// whole input with file:line errors, the calibration record (kind `calibration`) and the fitted
// material as a YAML block that `clastic element-test` and `clastic fem` accept as it is.
#pragma once

#include "clastic/calibration/contours.hpp"
#include "clastic/calibration/fit.hpp"
#include "clastic/calibration/staged.hpp"
#include "clastic/core/params.hpp"

#include <map>
#include <string>
#include <vector>

namespace clastic {
class InputFile;
class RecordWriter;
} // namespace clastic

namespace clastic::calibration {

const ParamTable& free_param_table();
const ParamTable& data_param_table();
const ParamTable& scales_param_table();
const ParamTable& forward_param_table();
const ParamTable& optimiser_param_table();
const ParamTable& contours_param_table();
/// Every table above, for `clastic params`.
std::vector<const ParamTable*> calibration_param_tables();

struct CalibrationInput {
  CalibrationSetup setup;
  std::vector<ParamValues> values; ///< every section read, for the record's /parameters
  std::vector<std::string> given;  ///< material keys the file gave (the emitted block keeps them)
  StagedEstimate staged;           ///< the classical constructions (start where none is given)
  std::vector<double>
      contour_levels; ///< `contours: {levels}`: breakage levels to fit (empty: none)
  BreakageBasis contour_basis = BreakageBasis::Intact;
};

/// Reads and checks a calibration input: sections material (required: model, fixed values and
/// the start values of the free ones), free (required list), data (required list of records;
/// relative paths are relative to the input file), scales, forward, optimiser. Unknown paths or
/// probes, a record of another kind, a free parameter the model does not have, bounds outside
/// the declared ones: InputError naming file:line, key, value and what is allowed.
/// A study's laboratory runs by name and their records (`data: - {run: NAME}`, docs/study.md).
using RunRecords = std::map<std::string, std::string>;
CalibrationInput read_calibration(const InputFile& input, const RunRecords& runs = {});

/// The record: /fit (parameter_name, estimate, lower, upper, standard_error, correlation,
/// covariance, objective, warning), /starts (the multi-start table), /paths/<name>/observed and
/// /model (every path replayed at the optimum), per-path residuals as attributes.
void write_calibration_record(RecordWriter& w, const CalibrationInput& in, const FitResult& r);

/// The yield surfaces from the breakage contours of the input's probes
/// (docs/calibration-contours.md) and, for a model with a breakage law, the fitted model's yield
/// surfaces at the same levels: pc where B_ncl(pc) reaches the level's breakage, and its M_yield.
/// Written under /contours.
void write_contours(RecordWriter& w, const CalibrationInput& in, const FitResult& r,
                    const ContourComparison& c);
/// The fitted model's (M_yield, pc) at each level of `c` (NaN where the model has no breakage
/// law or never reaches the level).
std::vector<std::pair<double, double>>
model_yield_at_levels(const CalibrationInput& in, const FitResult& r, const ContourComparison& c);

/// The fitted material: `material: {model: ..., ...}` with the file's values and the fitted ones.
std::string fitted_material_yaml(const CalibrationInput& in, const FitResult& r);

} // namespace clastic::calibration
