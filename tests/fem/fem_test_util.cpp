#include "fem_test_util.hpp"

#include "clastic/core/error.hpp"
#include "clastic/core/input.hpp"
#include "clastic/fem/fem_params.hpp"

namespace clastic::fem::test {

FemConfig config_from(const std::string& yaml) {
  const auto f = InputFile::parse(yaml, "test.yaml");
  return read_fem_config(f->root());
}

FemReport run_yaml(const std::string& yaml, MPI_Comm comm, bool files) {
  const Log quiet(Verbosity::Quiet);
  auto cfg = config_from(yaml);
  if (!files) {
    cfg.output.vtu = false;
    cfg.output.record = false;
  }
  return run_fem(cfg, comm, quiet);
}

std::string input_error(const std::string& yaml) {
  try {
    (void)config_from(yaml);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

} // namespace clastic::fem::test
