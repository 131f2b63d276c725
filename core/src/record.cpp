#include "clastic/core/record.hpp"

#include "clastic/core/files.hpp"
#include "clastic/core/glossary.hpp"
#include "clastic/core/input.hpp"
#include "clastic/core/version.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <hdf5.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <map>
#include <unistd.h>

namespace fs = std::filesystem;

namespace clastic {

namespace {

// Silence HDF5's own stderr traces once: we report failures ourselves.
void quiet_hdf5() {
  static const bool done = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}

void check(herr_t rc, const std::string& what, const std::string& file) {
  if (rc < 0) throw IoError(fmt::format("{}: HDF5 failed to {}", file, what));
}
hid_t checked(hid_t id, const std::string& what, const std::string& file) {
  if (id < 0) throw IoError(fmt::format("{}: HDF5 failed to {}", file, what));
  return id;
}

void set_string_attr(hid_t obj, const std::string& name, const std::string& value,
                     const std::string& file) {
  // Variable-length UTF-8: h5py reads these as Python str (fixed-length ones come back as bytes).
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  hid_t space = H5Screate(H5S_SCALAR);
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  hid_t attr = checked(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                       "create attribute " + name, file);
  const char* text = value.c_str();
  check(H5Awrite(attr, type, &text), "write attribute " + name, file);
  H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(type);
}

void set_real_attr(hid_t obj, const std::string& name, double value, const std::string& file) {
  hid_t space = H5Screate(H5S_SCALAR);
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  hid_t attr =
      checked(H5Acreate2(obj, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT),
              "create attribute " + name, file);
  check(H5Awrite(attr, H5T_NATIVE_DOUBLE, &value), "write attribute " + name, file);
  H5Aclose(attr);
  H5Sclose(space);
}

std::string utc_now() {
  const auto t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// Chunked + deflate for large datasets; contiguous for small ones.
hid_t dataset_props(std::size_t n_elements, int rank, const hsize_t* dims) {
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  if (n_elements >= 4096 && H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
    hsize_t chunk[2] = {dims[0], rank > 1 ? dims[1] : 1};
    const hsize_t row = rank > 1 ? dims[1] : 1;
    chunk[0] = std::min<hsize_t>(dims[0], std::max<hsize_t>(1, 65536 / row));
    H5Pset_chunk(dcpl, rank, chunk);
    H5Pset_shuffle(dcpl);
    H5Pset_deflate(dcpl, 4);
  }
  return dcpl;
}

// Attribute `name` of `object` (opened into `o`, which the caller closes after the attribute);
// an IoError naming the file where either is missing.
hid_t open_attribute(hid_t file, const std::string& file_name, const std::string& object,
                     const std::string& name, hid_t& o) {
  o = checked(H5Oopen(file, object.c_str(), H5P_DEFAULT), "open " + object, file_name);
  if (H5Aexists(o, name.c_str()) <= 0) {
    H5Oclose(o);
    throw IoError(fmt::format("{}: {} has no attribute '{}'", file_name, object, name));
  }
  return H5Aopen(o, name.c_str(), H5P_DEFAULT);
}

// The names of the links in group `g`, in name order.
std::vector<std::string> link_names(hid_t g) {
  H5G_info_t info;
  H5Gget_info(g, &info);
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t len =
        H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    std::string name(static_cast<std::size_t>(len), '\0');
    H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size() + 1,
                       H5P_DEFAULT);
    names.push_back(name);
  }
  return names;
}

} // namespace

// ---------------------------------------------------------------------------------------------

RecordWriter::RecordWriter(std::string final_path, std::string kind)
    : final_(std::move(final_path)) {
  quiet_hdf5();
  const fs::path p(final_);
  if (p.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(p.parent_path(), ec);
    if (ec) throw IoError(fmt::format("{}: cannot create directory: {}", final_, ec.message()));
  }
  remove_stale_parts_once(p.parent_path().string());
  tmp_ = (p.parent_path() / ("." + p.filename().string() + fmt::format(".part-{}", getpid())))
             .string();
  file_ = H5Fcreate(tmp_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file_ < 0) {
    // HDF5 does not say why; the OS does, when asked to create the same file.
    errno = 0;
    std::FILE* f = std::fopen(tmp_.c_str(), "wb");
    const int e = errno;
    if (f) std::fclose(f), std::remove(tmp_.c_str());
    throw IoError(fmt::format("{}: cannot create the HDF5 file ({}){}", final_, tmp_,
                              f ? "" : std::string(": ") + std::strerror(e)));
  }
  attribute("/", "clastic_version", std::string(version_string()));
  attribute("/", "kind", kind);
  attribute("/", "layout_version", kRecordLayout);
  attribute("/", "created_utc", utc_now());
  attribute("/", "units", std::string("SI"));
  attribute("/", "sign_convention", std::string("compression positive"));
}

RecordWriter::~RecordWriter() {
  if (file_ >= 0) H5Fclose(file_);
  if (!committed_) {
    std::error_code ec;
    fs::remove(tmp_, ec);
  }
}

void RecordWriter::provenance(const InputFile* input, const std::string& command_line) {
  attribute("/", "command_line", command_line);
  attribute("/", "input_file", input ? input->name() : std::string("<embedded default>"));
  attribute("/", "input_text", input ? input->text() : std::string());
}

void RecordWriter::parameters(const ParamValues& values) {
  std::string leaf;
  hid_t g = group_for("parameters/x", leaf);
  for (const auto& [k, v] : values.listing())
    set_string_attr(g, k, v, tmp_);
  H5Gclose(g);
}

long long RecordWriter::group_for(const std::string& path, std::string& leaf) {
  // Walk "a/b/c": open or create a, a/b; return the group and set leaf = "c".
  std::string rest = path;
  while (!rest.empty() && rest.front() == '/')
    rest.erase(0, 1);
  hid_t g = H5Gopen2(file_, "/", H5P_DEFAULT);
  std::size_t pos;
  while ((pos = rest.find('/')) != std::string::npos) {
    const std::string name = rest.substr(0, pos);
    rest.erase(0, pos + 1);
    hid_t next = H5Lexists(g, name.c_str(), H5P_DEFAULT) > 0
                     ? H5Gopen2(g, name.c_str(), H5P_DEFAULT)
                     : H5Gcreate2(g, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Gclose(g);
    g = checked(next, "open group " + name, tmp_);
  }
  leaf = rest;
  return g;
}

void RecordWriter::describe(long long dset, const std::string& leaf) {
  const GlossaryEntry* e = glossary_find(leaf);
  if (!e)
    throw std::logic_error("dataset name '" + leaf +
                           "' is not in the glossary (core/src/glossary.cpp)");
  set_string_attr(dset, "unit", e->unit, tmp_);
  set_string_attr(dset, "description", e->description, tmp_);
}

void RecordWriter::write(const std::string& path, std::span<const double> data) {
  write(path, data, data.size(), 1);
}

void RecordWriter::write(const std::string& path, std::span<const std::int64_t> data) {
  write(path, data, data.size(), 1);
}

void RecordWriter::write(const std::string& path, std::span<const double> data, std::size_t rows,
                         std::size_t cols) {
  if (rows * cols != data.size())
    throw std::logic_error("RecordWriter::write: shape does not match data for " + path);
  const std::string leaf = path.substr(path.find_last_of('/') + 1);
  const GlossaryEntry* e = glossary_find(leaf);
  if (e && e->storage == Storage::Integer) {
    // An integer quantity held as doubles (a series column): stored as the integers it holds.
    std::vector<std::int64_t> ints(data.size());
    for (std::size_t k = 0; k < data.size(); ++k) {
      const double x = data[k];
      if (!(std::trunc(x) == x && std::fabs(x) < 9.2e18))
        throw std::logic_error(fmt::format(
            "RecordWriter::write: {} is an integer quantity (glossary) but holds {}", path, x));
      ints[k] = static_cast<std::int64_t>(x);
    }
    write(path, std::span<const std::int64_t>(ints), rows, cols);
    return;
  }
  if (e && e->storage == Storage::Text)
    throw std::logic_error("RecordWriter::write: " + path + " is stored as strings (glossary)");
  write_numeric(path, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, data.data(), rows, cols);
}

void RecordWriter::write(const std::string& path, std::span<const std::int64_t> data,
                         std::size_t rows, std::size_t cols) {
  if (rows * cols != data.size())
    throw std::logic_error("RecordWriter::write: shape does not match data for " + path);
  const std::string leaf = path.substr(path.find_last_of('/') + 1);
  const GlossaryEntry* e = glossary_find(leaf);
  if (e && e->storage != Storage::Integer)
    throw std::logic_error(fmt::format("RecordWriter::write: {} is stored as {} (glossary), "
                                       "not as int64",
                                       path, storage_name(e->storage)));
  write_numeric(path, H5T_STD_I64LE, H5T_NATIVE_INT64, data.data(), rows, cols);
}

void RecordWriter::write_numeric(const std::string& path, long long file_type,
                                 long long memory_type, const void* data, std::size_t rows,
                                 std::size_t cols) {
  std::string leaf;
  hid_t g = group_for(path, leaf);
  if (!glossary_find(leaf)) {
    H5Gclose(g);
    describe(-1, leaf); // throws
  }
  const int rank = cols == 1 ? 1 : 2;
  const hsize_t dims[2] = {rows, cols};
  hid_t space = H5Screate_simple(rank, dims, nullptr);
  hid_t dcpl = dataset_props(rows * cols, rank, dims);
  if (H5Lexists(g, leaf.c_str(), H5P_DEFAULT) > 0) H5Ldelete(g, leaf.c_str(), H5P_DEFAULT);
  hid_t d = checked(H5Dcreate2(g, leaf.c_str(), file_type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT),
                    "create dataset " + path, tmp_);
  if (rows * cols > 0)
    check(H5Dwrite(d, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write dataset " + path,
          tmp_);
  describe(d, leaf);
  H5Dclose(d);
  H5Pclose(dcpl);
  H5Sclose(space);
  H5Gclose(g);
}

void RecordWriter::write(const std::string& path, const std::vector<std::string>& data) {
  std::string leaf;
  hid_t g = group_for(path, leaf);
  const GlossaryEntry* e = glossary_find(leaf);
  if (!e || e->storage != Storage::Text) {
    H5Gclose(g);
    if (!e) describe(-1, leaf); // throws
    throw std::logic_error(fmt::format("RecordWriter::write: {} is stored as {} (glossary), "
                                       "not as strings",
                                       path, storage_name(e->storage)));
  }
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  const hsize_t dims[1] = {data.size()};
  hid_t space = H5Screate_simple(1, dims, nullptr);
  if (H5Lexists(g, leaf.c_str(), H5P_DEFAULT) > 0) H5Ldelete(g, leaf.c_str(), H5P_DEFAULT);
  hid_t d = checked(H5Dcreate2(g, leaf.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                    "create dataset " + path, tmp_);
  std::vector<const char*> ptrs;
  for (const auto& s : data)
    ptrs.push_back(s.c_str());
  if (!data.empty())
    check(H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()), "write " + path, tmp_);
  describe(d, leaf);
  H5Dclose(d);
  H5Sclose(space);
  H5Tclose(type);
  H5Gclose(g);
}

void RecordWriter::attribute(const std::string& object, const std::string& name,
                             const std::string& value) {
  hid_t o = checked(H5Oopen(file_, object.c_str(), H5P_DEFAULT), "open " + object, tmp_);
  set_string_attr(o, name, value, tmp_);
  H5Oclose(o);
}

void RecordWriter::attribute(const std::string& object, const std::string& name, double value) {
  hid_t o = checked(H5Oopen(file_, object.c_str(), H5P_DEFAULT), "open " + object, tmp_);
  set_real_attr(o, name, value, tmp_);
  H5Oclose(o);
}

void RecordWriter::attribute(const std::string& object, const std::string& name,
                             std::int64_t value) {
  hid_t o = checked(H5Oopen(file_, object.c_str(), H5P_DEFAULT), "open " + object, tmp_);
  hid_t space = H5Screate(H5S_SCALAR);
  if (H5Aexists(o, name.c_str()) > 0) H5Adelete(o, name.c_str());
  hid_t a = checked(H5Acreate2(o, name.c_str(), H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT),
                    "create attribute " + name, tmp_);
  check(H5Awrite(a, H5T_NATIVE_INT64, &value), "write attribute " + name, tmp_);
  H5Aclose(a);
  H5Sclose(space);
  H5Oclose(o);
}

void RecordWriter::commit() {
  if (committed_) return;
  check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flush", tmp_);
  check(H5Fclose(file_), "close", tmp_);
  file_ = -1;
  std::error_code ec;
  fs::rename(tmp_, final_, ec);
  if (ec) throw IoError(fmt::format("{}: cannot rename from {}: {}", final_, tmp_, ec.message()));
  committed_ = true;
}

// ---------------------------------------------------------------------------------------------

RecordReader::RecordReader(const std::string& path) : path_(path) {
  quiet_hdf5();
  if (!fs::exists(path)) throw IoError(path + ": no such record");
  file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file_ < 0) throw IoError(path + ": not a readable HDF5 record");
  // The layout is checked where data are read (require_layout), so that the kind and the
  // provenance of an older record can still be read and named.
  if (H5Aexists(file_, "layout_version") > 0) {
    hid_t a = H5Aopen(file_, "layout_version", H5P_DEFAULT);
    std::int64_t v = 0;
    if (a >= 0 && H5Aread(a, H5T_NATIVE_INT64, &v) >= 0) layout_ = v;
    if (a >= 0) H5Aclose(a);
  } else {
    layout_ = 1;
  }
}

void RecordReader::require_layout(const std::string& what) const {
  if (layout_ == kRecordLayout) return;
  if (layout_ < kRecordLayout)
    throw IoError(
        fmt::format("{}: {}: written by an older clastic; convert with clastic-upgrade-records "
                    "(tools/upgrade_records.py; record layout {}, this build reads {})",
                    path_, what, layout_, kRecordLayout));
  throw IoError(fmt::format("{}: {}: written by a newer clastic (record layout {}, this build "
                            "reads layout {})",
                            path_, what, layout_, kRecordLayout));
}

RecordReader::~RecordReader() {
  if (file_ >= 0) H5Fclose(file_);
}

bool RecordReader::has(const std::string& path) const {
  // Check each prefix so that a missing intermediate group is not an error.
  std::string acc;
  std::string rest = path;
  while (!rest.empty()) {
    const auto pos = rest.find('/');
    const std::string part = rest.substr(0, pos);
    rest = pos == std::string::npos ? "" : rest.substr(pos + 1);
    if (part.empty()) continue;
    acc += "/" + part;
    if (H5Lexists(file_, acc.c_str(), H5P_DEFAULT) <= 0) return false;
  }
  return true;
}

std::vector<std::size_t> RecordReader::shape(const std::string& path) const {
  require_layout(fmt::format("dataset '{}'", path));
  hid_t d = checked(H5Dopen2(file_, path.c_str(), H5P_DEFAULT), "open " + path, path_);
  hid_t s = H5Dget_space(d);
  const int rank = H5Sget_simple_extent_ndims(s);
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
  H5Sget_simple_extent_dims(s, dims.data(), nullptr);
  H5Sclose(s);
  H5Dclose(d);
  return {dims.begin(), dims.end()};
}

std::vector<double> RecordReader::reals(const std::string& path) const {
  require_layout(fmt::format("dataset '{}'", path));
  if (!has(path)) throw IoError(fmt::format("{}: no dataset '{}'", path_, path));
  std::size_t n = 1;
  for (auto x : shape(path))
    n *= x;
  std::vector<double> out(n);
  hid_t d = checked(H5Dopen2(file_, path.c_str(), H5P_DEFAULT), "open " + path, path_);
  if (n)
    check(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "read " + path,
          path_);
  H5Dclose(d);
  return out;
}

std::vector<std::int64_t> RecordReader::integers(const std::string& path) const {
  require_layout(fmt::format("dataset '{}'", path));
  if (!has(path)) throw IoError(fmt::format("{}: no dataset '{}'", path_, path));
  std::size_t n = 1;
  for (auto x : shape(path))
    n *= x;
  std::vector<std::int64_t> out(n);
  hid_t d = checked(H5Dopen2(file_, path.c_str(), H5P_DEFAULT), "open " + path, path_);
  {
    hid_t t = H5Dget_type(d);
    const bool integer = H5Tget_class(t) == H5T_INTEGER;
    H5Tclose(t);
    if (!integer) {
      H5Dclose(d);
      throw IoError(fmt::format("{}: dataset '{}' is not stored as integers (an integer quantity "
                                "of record layout {})",
                                path_, path, kRecordLayout));
    }
  }
  if (n)
    check(H5Dread(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "read " + path,
          path_);
  H5Dclose(d);
  return out;
}

std::vector<std::string> RecordReader::strings(const std::string& path) const {
  require_layout(fmt::format("dataset '{}'", path));
  if (!has(path)) throw IoError(fmt::format("{}: no dataset '{}'", path_, path));
  std::size_t n = 1;
  for (auto x : shape(path))
    n *= x;
  std::vector<char*> raw(n, nullptr);
  hid_t d = checked(H5Dopen2(file_, path.c_str(), H5P_DEFAULT), "open " + path, path_);
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  if (n) check(H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data()), "read " + path, path_);
  std::vector<std::string> out;
  for (char* s : raw)
    out.emplace_back(s ? s : "");
  if (n) {
    hid_t space = H5Dget_space(d);
    H5Dvlen_reclaim(type, space, H5P_DEFAULT, raw.data());
    H5Sclose(space);
  }
  H5Tclose(type);
  H5Dclose(d);
  return out;
}

std::string RecordReader::attribute(const std::string& object, const std::string& name) const {
  hid_t o = -1;
  hid_t a = open_attribute(file_, path_, object, name, o);
  hid_t t = H5Aget_type(a);
  std::string out;
  if (H5Tis_variable_str(t) > 0) {
    char* s = nullptr;
    H5Aread(a, t, &s);
    out = s ? s : "";
    H5free_memory(s);
  } else {
    out.resize(H5Tget_size(t));
    H5Aread(a, t, out.data());
    while (!out.empty() && out.back() == '\0')
      out.pop_back();
  }
  H5Tclose(t);
  H5Aclose(a);
  H5Oclose(o);
  return out;
}

double RecordReader::real_attribute(const std::string& object, const std::string& name) const {
  require_layout(fmt::format("attribute '{}' of {}", name, object));
  hid_t o = checked(H5Oopen(file_, object.c_str(), H5P_DEFAULT), "open " + object, path_);
  hid_t a = checked(H5Aopen(o, name.c_str(), H5P_DEFAULT), "open attribute " + name, path_);
  double v = 0;
  H5Aread(a, H5T_NATIVE_DOUBLE, &v);
  H5Aclose(a);
  H5Oclose(o);
  return v;
}

std::vector<std::string> RecordReader::list(const std::string& group) const {
  hid_t g = checked(H5Gopen2(file_, group.c_str(), H5P_DEFAULT), "open " + group, path_);
  std::vector<std::string> out = link_names(g);
  H5Gclose(g);
  return out;
}

} // namespace clastic

namespace clastic {

std::int64_t RecordReader::integer_attribute(const std::string& object,
                                             const std::string& name) const {
  require_layout(fmt::format("attribute '{}' of {}", name, object));
  hid_t o = -1;
  hid_t a = open_attribute(file_, path_, object, name, o);
  hid_t t = H5Aget_type(a);
  const bool integer = H5Tget_class(t) == H5T_INTEGER;
  std::int64_t v = 0;
  if (integer) H5Aread(a, H5T_NATIVE_INT64, &v);
  H5Tclose(t);
  H5Aclose(a);
  H5Oclose(o);
  if (!integer)
    throw IoError(fmt::format("{}: attribute '{}' of {} is not stored as an integer (record "
                              "layout {})",
                              path_, name, object, kRecordLayout));
  return v;
}

namespace {

struct DatasetInfo {
  std::string path;
  H5T_class_t type_class = H5T_NO_CLASS;
  std::vector<std::size_t> dims;
};

// Every dataset under `group` ("" for the root), depth first in name order.
void collect_datasets(hid_t file, const std::string& group, const std::string& file_name,
                      std::vector<DatasetInfo>& out) {
  hid_t g = checked(H5Gopen2(file, group.empty() ? "/" : group.c_str(), H5P_DEFAULT),
                    "open group " + group, file_name);
  const std::vector<std::string> names = link_names(g);
  H5Gclose(g);
  for (const auto& name : names) {
    const std::string path = group.empty() ? name : group + "/" + name;
    hid_t o = checked(H5Oopen(file, path.c_str(), H5P_DEFAULT), "open " + path, file_name);
    const H5I_type_t type = H5Iget_type(o);
    if (type == H5I_GROUP) {
      H5Oclose(o);
      collect_datasets(file, path, file_name, out);
      continue;
    }
    if (type == H5I_DATASET) {
      DatasetInfo d;
      d.path = path;
      hid_t t = H5Dget_type(o);
      d.type_class = H5Tget_class(t);
      H5Tclose(t);
      hid_t sp = H5Dget_space(o);
      const int rank = H5Sget_simple_extent_ndims(sp);
      std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
      H5Sget_simple_extent_dims(sp, dims.data(), nullptr);
      d.dims.assign(dims.begin(), dims.end());
      H5Sclose(sp);
      out.push_back(std::move(d));
    }
    H5Oclose(o);
  }
}

std::vector<DatasetInfo> all_datasets(hid_t file, const std::string& path) {
  std::vector<DatasetInfo> out;
  collect_datasets(file, "", path, out);
  return out;
}

const char* class_storage(H5T_class_t c) {
  switch (c) {
  case H5T_INTEGER:
    return "int64";
  case H5T_FLOAT:
    return "float64";
  case H5T_STRING:
    return "string";
  default:
    return "another type";
  }
}

} // namespace

std::vector<std::string> RecordReader::datasets() const {
  std::vector<std::string> out;
  for (const auto& d : all_datasets(file_, path_))
    out.push_back(d.path);
  return out;
}

std::vector<std::string> RecordReader::layout_problems() const {
  std::vector<std::string> bad;
  if (layout_ != kRecordLayout)
    bad.push_back(fmt::format("layout_version {} (this build: {})", layout_, kRecordLayout));
  const auto sets = all_datasets(file_, path_);
  std::map<std::string, std::map<std::string, const DatasetInfo*>> breaks; // group -> leaf
  for (const auto& d : sets) {
    const auto slash = d.path.find_last_of('/');
    const std::string leaf = d.path.substr(slash == std::string::npos ? 0 : slash + 1);
    const std::string group = slash == std::string::npos ? "" : d.path.substr(0, slash);
    const GlossaryEntry* e = glossary_find(leaf);
    if (!e) {
      bad.push_back(fmt::format("{}: not a glossary name", d.path));
      continue;
    }
    const std::string want = storage_name(e->storage), got = class_storage(d.type_class);
    if (want != got) bad.push_back(fmt::format("{}: {}, the glossary says {}", d.path, got, want));
    const bool pairs = leaf == "ball_id" && (group == "breaks" || group.ends_with("/breaks") ||
                                             group == "bonds" || group.ends_with("/bonds"));
    if (pairs && (d.dims.size() != 2 || d.dims[1] != 2))
      bad.push_back(fmt::format("{}: ball pairs not n x 2", d.path));
    if (group == "breaks" || group.ends_with("/breaks")) breaks[group][leaf] = &d;
  }
  static const std::vector<std::string> kBreakColumns = {
      "step", "time", "ball_id", "grain_id", "mode", "position", "normal_force", "shear_force"};
  for (const auto& [group, cols] : breaks) {
    for (const auto& c : kBreakColumns)
      if (!cols.contains(c)) bad.push_back(fmt::format("{}: no {}", group, c));
    for (const auto& [leaf, d] : cols)
      if (std::find(kBreakColumns.begin(), kBreakColumns.end(), leaf) == kBreakColumns.end())
        bad.push_back(fmt::format("{}/{}: not a /breaks column", group, leaf));
    if (!cols.contains("step")) continue;
    const std::size_t n = cols.at("step")->dims.empty() ? 0 : cols.at("step")->dims[0];
    for (const auto& [leaf, d] : cols) {
      const std::size_t width = leaf == "position" ? 3 : leaf == "ball_id" ? 2 : 0;
      const bool ok = width ? d->dims.size() == 2 && d->dims[0] == n && d->dims[1] == width
                            : d->dims.size() == 1 && d->dims[0] == n;
      if (!ok)
        bad.push_back(fmt::format("{}/{}: not {} rows{}", group, leaf, n,
                                  width ? fmt::format(" x {}", width) : ""));
    }
  }
  return bad;
}

} // namespace clastic
