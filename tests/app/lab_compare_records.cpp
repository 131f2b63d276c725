// lab_compare_records A.h5 B.h5 [--split STEP GROUP]: whether two `clastic lab` records of one
// input hold bitwise the same results: the same datasets with the same shapes, types and bytes, and
// the same attributes, everywhere in the file. Left out, because they are wall-clock or
// invocation facts rather than results: datasets named wall_time, and the attributes
// created_utc, command_line, run_seconds, wall_time, fan_wall_time, resumed_from,
// resumed_at_step, mpi_ranks. With --split, bonds must have broken both up to and after STEP in A's
// break events GROUP (e.g. /breaks, /probes/g/breaks), so that the histories crossed the resume
// point.
//
// lab_compare_records --steps A.h5: prints the step at which each stage and probe ends
// ("stage_end <i> <step>", "probe_end <name> <step>"), for the test to place its kills.
// Exit 0 when all holds, 1 with the first difference otherwise (tests/app/lab_resume.cmake).
#include <hdf5.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

const std::set<std::string> kSkipAttributes{"created_utc",     "command_line",  "run_seconds",
                                            "wall_time",       "fan_wall_time", "resumed_from",
                                            "resumed_at_step", "mpi_ranks"};

struct Item {
  std::string type; // class and size, or "string"
  std::vector<hsize_t> shape;
  std::string bytes; // the values (strings joined with their lengths)
};

std::string leaf(const std::string& path) {
  return path.substr(path.rfind('/') + 1);
}

/// Values of a dataset or attribute as bytes; strings as length + text.
template <bool IsAttr> Item read_item(hid_t obj) {
  Item it;
  const hid_t ftype = IsAttr ? H5Aget_type(obj) : H5Dget_type(obj);
  const hid_t space = IsAttr ? H5Aget_space(obj) : H5Dget_space(obj);
  const int rank = H5Sget_simple_extent_ndims(space);
  it.shape.resize(std::size_t(rank > 0 ? rank : 0));
  if (rank > 0) H5Sget_simple_extent_dims(space, it.shape.data(), nullptr);
  const auto n = std::size_t(H5Sget_simple_extent_npoints(space));
  if (H5Tget_class(ftype) == H5T_STRING) {
    it.type = "string";
    if (H5Tis_variable_str(ftype) > 0) {
      const hid_t mt = H5Tcopy(H5T_C_S1);
      H5Tset_size(mt, H5T_VARIABLE);
      H5Tset_cset(mt, H5Tget_cset(ftype)); // HDF5 does not convert ASCII to UTF-8
      std::vector<char*> v(n, nullptr);
      if ((IsAttr ? H5Aread(obj, mt, v.data())
                  : H5Dread(obj, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data())) < 0)
        throw std::runtime_error("cannot read strings");
      for (char* c : v) {
        const std::string s = c ? c : "";
        it.bytes += std::to_string(s.size()) + ":" + s;
      }
      H5Dvlen_reclaim(mt, space, H5P_DEFAULT, v.data());
      H5Tclose(mt);
    } else {
      const std::size_t sz = H5Tget_size(ftype);
      std::string b(n * sz, '\0');
      if ((IsAttr ? H5Aread(obj, ftype, b.data())
                  : H5Dread(obj, ftype, H5S_ALL, H5S_ALL, H5P_DEFAULT, b.data())) < 0)
        throw std::runtime_error("cannot read strings");
      it.bytes = b;
    }
  } else {
    const hid_t mt = H5Tget_native_type(ftype, H5T_DIR_ASCEND);
    const std::size_t sz = H5Tget_size(mt);
    it.type = std::to_string(int(H5Tget_class(ftype))) + "/" + std::to_string(sz);
    std::string b(n * sz, '\0');
    if ((IsAttr ? H5Aread(obj, mt, b.data())
                : H5Dread(obj, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, b.data())) < 0)
      throw std::runtime_error("cannot read values");
    it.bytes = b;
    H5Tclose(mt);
  }
  H5Sclose(space);
  H5Tclose(ftype);
  return it;
}

struct Content {
  std::map<std::string, Item> datasets, attributes; // attributes keyed "object@name"
};

herr_t on_attribute(hid_t loc, const char* name, const H5A_info_t*, void* data) {
  auto& [obj, out] = *static_cast<std::pair<std::string, Content*>*>(data);
  if (kSkipAttributes.count(name)) return 0;
  const hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
  out->attributes[obj + "@" + name] = read_item<true>(a);
  H5Aclose(a);
  return 0;
}

void attributes_of(hid_t obj, const std::string& path, Content& out) {
  std::pair<std::string, Content*> data{path, &out};
  hsize_t idx = 0;
  H5Aiterate2(obj, H5_INDEX_NAME, H5_ITER_INC, &idx, on_attribute, &data);
}

herr_t on_link(hid_t root, const char* name, const H5L_info_t*, void* data) {
  auto& out = *static_cast<Content*>(data);
  const hid_t o = H5Oopen(root, name, H5P_DEFAULT);
  if (o < 0) return -1;
  const std::string path = std::string("/") + name;
  if (H5Iget_type(o) == H5I_DATASET && leaf(path) != "wall_time")
    out.datasets[path] = read_item<false>(o);
  attributes_of(o, path, out);
  H5Oclose(o);
  return 0;
}

Content read_record(const std::string& file) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw std::runtime_error(file + ": cannot open");
  Content c;
  attributes_of(f, "/", c);
  if (H5Lvisit(f, H5_INDEX_NAME, H5_ITER_INC, on_link, &c) < 0)
    throw std::runtime_error(file + ": cannot walk the file");
  H5Fclose(f);
  return c;
}

/// A numeric dataset's values as doubles: float64 as they are, int64 (steps, rows: record
/// layout 2, docs/records.md) converted.
std::vector<double> reals(const Content& c, const std::string& path) {
  const Item& it = c.datasets.at(path);
  std::vector<double> v(it.bytes.size() / 8);
  if (it.type == std::to_string(int(H5T_INTEGER)) + "/8") {
    std::vector<std::int64_t> n(v.size());
    std::memcpy(n.data(), it.bytes.data(), n.size() * sizeof(std::int64_t));
    for (std::size_t i = 0; i < n.size(); ++i)
      v[i] = double(n[i]);
  } else if (it.type == std::to_string(int(H5T_FLOAT)) + "/8") {
    std::memcpy(v.data(), it.bytes.data(), v.size() * sizeof(double));
  } else {
    throw std::runtime_error(path + ": neither int64 nor float64");
  }
  return v;
}

int fail(const std::string& why) {
  std::fprintf(stderr, "lab_compare_records: %s\n", why.c_str());
  return 1;
}

template <class Map> int compare(const Map& a, const Map& b, const char* what, std::size_t& n) {
  for (const auto& [k, x] : a) {
    const auto it = b.find(k);
    if (it == b.end()) return fail(std::string(what) + " " + k + " is in the first record only");
    const Item& y = it->second;
    if (x.type != y.type || x.shape != y.shape)
      return fail(std::string(what) + " " + k + ": different types or shapes");
    if (x.bytes != y.bytes) {
      std::size_t i = 0;
      while (i < x.bytes.size() && i < y.bytes.size() && x.bytes[i] == y.bytes[i])
        ++i;
      return fail(std::string(what) + " " + k + ": values differ (first at byte " +
                  std::to_string(i) + ")");
    }
    ++n;
  }
  for (const auto& [k, y] : b)
    if (!a.count(k)) return fail(std::string(what) + " " + k + " is in the second record only");
  return 0;
}

} // namespace

int main(int argc, char** argv) try {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  if (argc == 3 && std::string(argv[1]) == "--steps") {
    const Content c = read_record(argv[2]);
    const auto step = reals(c, "/series/step");
    const auto last = reals(c, "/stages/last_row");
    for (std::size_t i = 0; i < last.size(); ++i)
      std::printf("stage_end %zu %.0f\n", i, step.at(std::size_t(last[i])));
    for (const auto& [k, it] : c.datasets) {
      const std::string tail = "/series/step";
      if (k.rfind("/probes/", 0) == 0 && k.size() > tail.size() &&
          k.compare(k.size() - tail.size(), tail.size(), tail) == 0) {
        const std::string name = k.substr(8, k.size() - 8 - tail.size());
        std::printf("probe_end %s %.0f\n", name.c_str(), reals(c, k).back());
      }
    }
    return 0;
  }
  if (argc != 3 && !(argc == 6 && std::string(argv[3]) == "--split"))
    return fail("usage: lab_compare_records A.h5 B.h5 [--split STEP GROUP] | --steps A.h5");
  const Content a = read_record(argv[1]), b = read_record(argv[2]);
  std::size_t n_sets = 0, n_attrs = 0;
  if (int rc = compare(a.datasets, b.datasets, "dataset", n_sets)) return rc;
  if (int rc = compare(a.attributes, b.attributes, "attribute", n_attrs)) return rc;
  if (n_sets == 0) return fail("no datasets: nothing compared");
  if (argc == 6) {
    const double split = std::stod(argv[4]);
    const std::string group = argv[5];
    if (!a.datasets.count(group + "/step")) return fail("no break events " + group);
    std::size_t before = 0, after = 0;
    for (double st : reals(a, group + "/step"))
      (st <= split ? before : after) += 1;
    if (before == 0 || after == 0)
      return fail("bonds broke " + std::to_string(before) + " times up to step " + argv[4] +
                  " and " + std::to_string(after) + " times after in " + group +
                  ": the input tests too little");
    std::printf("lab_compare_records: %s: %zu breaks up to step %s, %zu after\n", group.c_str(),
                before, argv[4], after);
  }
  std::printf("lab_compare_records: %zu datasets and %zu attributes bitwise equal\n", n_sets,
              n_attrs);
  return 0;
} catch (const std::exception& e) {
  return fail(e.what());
}
