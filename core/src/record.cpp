#include "clastic/core/record.hpp"

#include "clastic/core/files.hpp"
#include "clastic/core/glossary.hpp"
#include "clastic/core/input.hpp"
#include "clastic/core/version.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <hdf5.h>

#include <chrono>
#include <ctime>
#include <filesystem>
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
  for (const auto& [k, v] : values.listing()) set_string_attr(g, k, v, tmp_);
  H5Gclose(g);
}

long long RecordWriter::group_for(const std::string& path, std::string& leaf) {
  // Walk "a/b/c": open or create a, a/b; return the group and set leaf = "c".
  std::string rest = path;
  while (!rest.empty() && rest.front() == '/') rest.erase(0, 1);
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

void RecordWriter::write(const std::string& path, std::span<const double> data, std::size_t rows,
                         std::size_t cols) {
  if (rows * cols != data.size())
    throw std::logic_error("RecordWriter::write: shape does not match data for " + path);
  std::string leaf;
  hid_t g = group_for(path, leaf);
  if (!glossary_find(leaf)) {
    H5Gclose(g);
    describe(-1, leaf); // throws
  }
  const int rank = cols == 1 ? 1 : 2;
  const hsize_t dims[2] = {rows, cols};
  hid_t space = H5Screate_simple(rank, dims, nullptr);
  hid_t dcpl = dataset_props(data.size(), rank, dims);
  if (H5Lexists(g, leaf.c_str(), H5P_DEFAULT) > 0) H5Ldelete(g, leaf.c_str(), H5P_DEFAULT);
  hid_t d = checked(
      H5Dcreate2(g, leaf.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT),
      "create dataset " + path, tmp_);
  if (!data.empty())
    check(H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()),
          "write dataset " + path, tmp_);
  describe(d, leaf);
  H5Dclose(d);
  H5Pclose(dcpl);
  H5Sclose(space);
  H5Gclose(g);
}

void RecordWriter::write(const std::string& path, std::span<const std::int64_t> data) {
  std::string leaf;
  hid_t g = group_for(path, leaf);
  if (!glossary_find(leaf)) {
    H5Gclose(g);
    describe(-1, leaf);
  }
  const hsize_t dims[1] = {data.size()};
  hid_t space = H5Screate_simple(1, dims, nullptr);
  hid_t dcpl = dataset_props(data.size(), 1, dims);
  if (H5Lexists(g, leaf.c_str(), H5P_DEFAULT) > 0) H5Ldelete(g, leaf.c_str(), H5P_DEFAULT);
  hid_t d =
      checked(H5Dcreate2(g, leaf.c_str(), H5T_STD_I64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT),
              "create dataset " + path, tmp_);
  if (!data.empty())
    check(H5Dwrite(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()),
          "write dataset " + path, tmp_);
  describe(d, leaf);
  H5Dclose(d);
  H5Pclose(dcpl);
  H5Sclose(space);
  H5Gclose(g);
}

void RecordWriter::write(const std::string& path, const std::vector<std::string>& data) {
  std::string leaf;
  hid_t g = group_for(path, leaf);
  if (!glossary_find(leaf)) {
    H5Gclose(g);
    describe(-1, leaf);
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
  for (const auto& s : data) ptrs.push_back(s.c_str());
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
  if (!has(path)) throw IoError(fmt::format("{}: no dataset '{}'", path_, path));
  std::size_t n = 1;
  for (auto x : shape(path)) n *= x;
  std::vector<double> out(n);
  hid_t d = checked(H5Dopen2(file_, path.c_str(), H5P_DEFAULT), "open " + path, path_);
  if (n) check(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()),
               "read " + path, path_);
  H5Dclose(d);
  return out;
}

std::vector<std::int64_t> RecordReader::integers(const std::string& path) const {
  if (!has(path)) throw IoError(fmt::format("{}: no dataset '{}'", path_, path));
  std::size_t n = 1;
  for (auto x : shape(path)) n *= x;
  std::vector<std::int64_t> out(n);
  hid_t d = checked(H5Dopen2(file_, path.c_str(), H5P_DEFAULT), "open " + path, path_);
  if (n) check(H5Dread(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()),
               "read " + path, path_);
  H5Dclose(d);
  return out;
}

std::vector<std::string> RecordReader::strings(const std::string& path) const {
  if (!has(path)) throw IoError(fmt::format("{}: no dataset '{}'", path_, path));
  std::size_t n = 1;
  for (auto x : shape(path)) n *= x;
  std::vector<char*> raw(n, nullptr);
  hid_t d = checked(H5Dopen2(file_, path.c_str(), H5P_DEFAULT), "open " + path, path_);
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  if (n) check(H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data()), "read " + path, path_);
  std::vector<std::string> out;
  for (char* s : raw) out.emplace_back(s ? s : "");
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
  hid_t o = checked(H5Oopen(file_, object.c_str(), H5P_DEFAULT), "open " + object, path_);
  if (H5Aexists(o, name.c_str()) <= 0) {
    H5Oclose(o);
    throw IoError(fmt::format("{}: {} has no attribute '{}'", path_, object, name));
  }
  hid_t a = H5Aopen(o, name.c_str(), H5P_DEFAULT);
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
    while (!out.empty() && out.back() == '\0') out.pop_back();
  }
  H5Tclose(t);
  H5Aclose(a);
  H5Oclose(o);
  return out;
}

double RecordReader::real_attribute(const std::string& object, const std::string& name) const {
  hid_t o = checked(H5Oopen(file_, object.c_str(), H5P_DEFAULT), "open " + object, path_);
  hid_t a = checked(H5Aopen(o, name.c_str(), H5P_DEFAULT), "open attribute " + name, path_);
  double v = 0;
  H5Aread(a, H5T_NATIVE_DOUBLE, &v);
  H5Aclose(a);
  H5Oclose(o);
  return v;
}

std::vector<std::string> RecordReader::list(const std::string& group) const {
  std::vector<std::string> out;
  hid_t g = checked(H5Gopen2(file_, group.c_str(), H5P_DEFAULT), "open " + group, path_);
  H5G_info_t info;
  H5Gget_info(g, &info);
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t len =
        H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    std::string name(static_cast<std::size_t>(len), '\0');
    H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size() + 1,
                       H5P_DEFAULT);
    out.push_back(name);
  }
  H5Gclose(g);
  return out;
}

} // namespace clastic
