#include "fem_test_util.hpp"

#include "clastic/core/error.hpp"
#include "clastic/core/input.hpp"
#include "clastic/fem/fem_params.hpp"

#include <fmt/format.h>

#include <unistd.h>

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
    cfg.output.write_record = false;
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

ScratchDir::ScratchDir(const std::string& name)
    : path_(std::filesystem::temp_directory_path() /
            fmt::format("clastic_fem_{}_{}", name, static_cast<long>(::getpid()))) {
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::string ScratchDir::record() const {
  return (path_ / "run.h5").string();
}

std::string ScratchDir::output(const std::string& more) const {
  return fmt::format("output: {{directory: '{}', basename: run, vtu: false{}{}}}\n", path_.string(),
                     more.empty() ? "" : ", ", more);
}

} // namespace clastic::fem::test
