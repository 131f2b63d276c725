// HDF5 records: one layout for every module (docs/records.md).
//
//   /                      attributes: clastic_version, kind, layout_version (int64,
//                          kRecordLayout), created_utc, command_line, input_file, input_text,
//                          units = "SI", sign_convention = "compression positive"
//   /parameters            one string attribute per parameter, named by its key path
//   /series/<name>         1-D per output step, <name> from the glossary
//   /<group>/<name>        any further data (events, final state, fits), glossary names
//   every dataset          attributes: unit, description (from the glossary); stored as the
//                          glossary says: int64 for integer quantities (steps, counts, ids,
//                          seeds, codes, flags), float64 for the rest, strings for words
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

/// The record layout this build writes and reads (root attribute layout_version). 2: integer
/// quantities as int64, one /breaks layout, ball pairs n x 2 (docs/records.md); records without
/// it (layout 1) are converted by tools/upgrade_records.py.
inline constexpr std::int64_t kRecordLayout = 2;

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
  /// glossary name, which supplies unit, description and storage: reals given for an integer
  /// quantity are stored as int64 (each must be a whole number: std::logic_error otherwise);
  /// any other departure from the name's storage (integers for a real quantity, strings for a
  /// number, numbers for words) is a std::logic_error.
  void write(const std::string& path, std::span<const double> data);
  void write(const std::string& path, std::span<const double> data, std::size_t rows,
             std::size_t cols);
  void write(const std::string& path, std::span<const std::int64_t> data);
  void write(const std::string& path, std::span<const std::int64_t> data, std::size_t rows,
             std::size_t cols);
  void write(const std::string& path, const std::vector<std::string>& data);
  /// Attributes on an object ("/" for the root). Counts, steps and seeds as std::int64_t.
  void attribute(const std::string& object, const std::string& name, const std::string& value);
  void attribute(const std::string& object, const std::string& name, double value);
  void attribute(const std::string& object, const std::string& name, std::int64_t value);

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
  void write_numeric(const std::string& path, long long file_type, long long memory_type,
                     const void* data, std::size_t rows, std::size_t cols);
};

/// Reads records of layout kRecordLayout: a record of another layout is an IoError naming the
/// file (an older one: "written by an older clastic; convert with tools/upgrade_records.py").
class RecordReader {
public:
  explicit RecordReader(const std::string& path);
  ~RecordReader();
  RecordReader(const RecordReader&) = delete;
  RecordReader& operator=(const RecordReader&) = delete;

  [[nodiscard]] bool has(const std::string& path) const;
  /// Any numeric dataset as doubles (int64 ones converted).
  [[nodiscard]] std::vector<double> reals(const std::string& path) const;
  /// An int64 dataset; a float64 one is an IoError naming the file and the dataset.
  [[nodiscard]] std::vector<std::int64_t> integers(const std::string& path) const;
  /// A 1-D dataset of (variable-length) strings.
  [[nodiscard]] std::vector<std::string> strings(const std::string& path) const;
  [[nodiscard]] std::vector<std::size_t> shape(const std::string& path) const;
  [[nodiscard]] std::string attribute(const std::string& object, const std::string& name) const;
  [[nodiscard]] double real_attribute(const std::string& object, const std::string& name) const;
  /// An int64 attribute; a float64 one is an IoError naming the file and the attribute.
  [[nodiscard]] std::int64_t integer_attribute(const std::string& object,
                                               const std::string& name) const;
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] std::vector<std::string> list(const std::string& group) const;
  /// Every dataset of the record, as paths without the leading '/', in name order.
  [[nodiscard]] std::vector<std::string> datasets() const;
  /// Where the record departs from layout kRecordLayout, one line each (empty: it follows it):
  /// the root attribute layout_version, each dataset stored as its glossary name says, and
  /// every /breaks group (at any depth) holding step, time, ball_id (n x 2), grain_id, mode,
  /// position (n x 3), normal_force and shear_force, n rows each, and every bonds/ball_id n x 2.
  [[nodiscard]] std::vector<std::string> layout_problems() const;

private:
  long long file_ = -1;
  std::string path_;
  std::int64_t layout_ = 0;
  void require_layout(const std::string& what) const;
};

} // namespace clastic
