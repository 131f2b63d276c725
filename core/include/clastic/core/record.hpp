// HDF5 records: one layout for every module (docs/records.md).
//
//   /                      attributes: clastic_version, kind, created_utc, command_line,
//                          input_file, input_text, units = "SI",
//                          sign_convention = "compression positive"
//   /parameters            one string attribute per parameter, named by its key path
//   /series/<name>         1-D float64 per output step, <name> from the glossary
//   /<group>/<name>        any further data (events, final state, fits), glossary names
//   every dataset          attributes: unit, description (from the glossary)
//
// Writing is atomic: the file is written under a temporary name beside the final one and
// renamed on commit(); a writer destroyed without commit() removes its temporary file.
#pragma once

#include "clastic/core/params.hpp"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace clastic {

class InputFile;

class RecordWriter {
public:
  /// `kind`: what produced the record (e.g. "element_test", "dem_run").
  RecordWriter(std::string final_path, std::string kind);
  ~RecordWriter();
  RecordWriter(const RecordWriter&) = delete;
  RecordWriter& operator=(const RecordWriter&) = delete;

  /// Root attributes: input text and file, command line, parameters.
  void provenance(const InputFile* input, const std::string& command_line);
  void parameters(const ParamValues& values);

  /// Datasets. `path` is "group/name" (groups created as needed); the last component must be a
  /// glossary name, which supplies unit and description.
  void write(const std::string& path, std::span<const double> data);
  void write(const std::string& path, std::span<const double> data, std::size_t rows,
             std::size_t cols);
  void write(const std::string& path, std::span<const std::int64_t> data);
  void write(const std::string& path, const std::vector<std::string>& data);
  /// Attributes on an object ("/" for the root).
  void attribute(const std::string& object, const std::string& name, const std::string& value);
  void attribute(const std::string& object, const std::string& name, double value);

  /// Close and rename to the final path. Nothing is visible under the final name before.
  void commit();
  [[nodiscard]] const std::string& path() const { return final_; }
  [[nodiscard]] const std::string& temporary_path() const { return tmp_; }

private:
  long long file_ = -1; // hid_t
  std::string final_, tmp_;
  bool committed_ = false;
  long long group_for(const std::string& path, std::string& leaf);
  void describe(long long dset, const std::string& leaf);
};

class RecordReader {
public:
  explicit RecordReader(const std::string& path);
  ~RecordReader();
  RecordReader(const RecordReader&) = delete;
  RecordReader& operator=(const RecordReader&) = delete;

  [[nodiscard]] bool has(const std::string& path) const;
  [[nodiscard]] std::vector<double> reals(const std::string& path) const;
  [[nodiscard]] std::vector<std::int64_t> integers(const std::string& path) const;
  /// A 1-D dataset of (variable-length) strings.
  [[nodiscard]] std::vector<std::string> strings(const std::string& path) const;
  [[nodiscard]] std::vector<std::size_t> shape(const std::string& path) const;
  [[nodiscard]] std::string attribute(const std::string& object, const std::string& name) const;
  [[nodiscard]] double real_attribute(const std::string& object, const std::string& name) const;
  [[nodiscard]] std::vector<std::string> list(const std::string& group) const;

private:
  long long file_ = -1;
  std::string path_;
};

} // namespace clastic
