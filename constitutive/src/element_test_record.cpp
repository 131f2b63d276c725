// The record and CSV of an element test (element_test_io.hpp; layout in docs/records.md and
// docs/element-test.md).
#include "clastic/constitutive/element_test_io.hpp"

#include "clastic/core/files.hpp"
#include "clastic/core/record.hpp"

#include <cstdint>

namespace clastic::constitutive {

void write_element_test_record(RecordWriter& w, const ElementTestSetup& setup,
                               const ElementTestResult& r) {
  for (const auto& v : setup.values)
    w.parameters(v);

  // The glossary's integer quantities (step, stage, iterations, substeps, cuts) go in as int64.
  for (const auto& name : element_test_series_names(r))
    w.write("series/" + name, std::span<const double>(element_test_series(r, name)));
  // Tensors, steps x 6 (Voigt xx yy zz yz xz xy, engineering shear strain).
  const std::size_t n = r.steps.size();
  std::vector<double> sig(6 * n), eps(6 * n);
  for (std::size_t i = 0; i < n; ++i)
    for (int j = 0; j < 6; ++j) {
      sig[6 * i + j] = r.steps[i].sigma[j];
      eps[6 * i + j] = r.steps[i].eps[j];
    }
  w.write("series/sigma", std::span<const double>(sig), n, 6);
  w.write("series/eps", std::span<const double>(eps), n, 6);

  std::vector<std::string> types, messages;
  std::vector<std::int64_t> status;
  for (const auto& s : r.stages) {
    types.push_back(s.name);
    status.push_back(static_cast<std::int64_t>(s.status));
    messages.push_back(s.message);
  }
  w.write("stages/stage_type", types);
  w.write("stages/stage_status", std::span<const std::int64_t>(status));
  w.write("stages/stage_message", messages);
  for (std::size_t k = 0; k < r.stages.size(); ++k) {
    w.attribute("/stages", "goal_" + std::to_string(k), r.stages[k].goal);
    w.attribute("/stages", "first_step_" + std::to_string(k), std::int64_t(r.stages[k].first_step));
  }
  w.attribute("/", "completed", std::string(r.completed() ? "true" : "false"));
  w.attribute("/", "material_evaluations", std::int64_t(r.evaluations));
}

void write_element_test_csv(const std::string& path, const ElementTestResult& r) {
  std::vector<std::vector<double>> cols;
  const std::vector<std::string> names = element_test_series_names(r);
  for (const auto& name : names)
    cols.push_back(element_test_series(r, name));
  write_csv_atomic(path, names, cols);
}

} // namespace clastic::constitutive
