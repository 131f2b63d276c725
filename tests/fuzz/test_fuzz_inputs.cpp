// Fuzz test of the input readers (issue 19, item 6; docs/input-checks.md, "Fuzz test"): the
// committed example inputs, mutated line by line and byte by byte with a fixed seed, are read
// in-process by the readers the commands call first (read_scene + init_scene, read_prepare_setup,
// read_lab_setup, read_crush_setup, read_element_test, read_calibration, read_fem_config,
// read_ball_csv, read_sample, read_checkpoint). Nothing is run: only reading and validation.
// Every outcome must be a success or a clastic::Error (InputError, IoError, NumericalError)
// whose message names the file; any other exception fails the case and prints the mutated
// input, its case number and the mutations that made it (the seed and count are fixed, so a
// failure reproduces). Crashes, undefined behaviour and leaks are the sanitizer build's part
// (.ci/sanitize runs this test).
#include "clastic/calibration/io.hpp"
#include "clastic/constitutive/element_test_io.hpp"
#include "clastic/core/error.hpp"
#include "clastic/core/input.hpp"
#include "clastic/dem/crush/crush.hpp"
#include "clastic/dem/io/ball_csv.hpp"
#include "clastic/dem/io/checkpoint.hpp"
#include "clastic/dem/io/run.hpp"
#include "clastic/dem/io/scene.hpp"
#include "clastic/dem/lab/lab_input.hpp"
#include "clastic/dem/samples/sample.hpp"
#include "clastic/dem/samples/sample_prepare.hpp"
#ifdef CLASTIC_FUZZ_FEM
#include "clastic/fem/fem_params.hpp"
#endif

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <string_view>
#include <typeinfo>
#include <vector>

#include <unistd.h>

using namespace clastic;
namespace fs = std::filesystem;

namespace {

const fs::path kSource = CLASTIC_SOURCE_DIR;

/// SplitMix64 (Steele, Lea and Flood, "Fast splittable pseudorandom number generators",
/// OOPSLA 2014): the same stream on every platform and standard library.
struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  std::size_t below(std::size_t n) { return n ? std::size_t(next() % n) : 0; }
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void spit(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

std::vector<std::string> split_lines(const std::string& t) {
  std::vector<std::string> out;
  std::string::size_type a = 0;
  while (a <= t.size()) {
    const auto b = t.find('\n', a);
    if (b == std::string::npos) {
      if (a < t.size()) out.push_back(t.substr(a));
      break;
    }
    out.push_back(t.substr(a, b - a));
    a = b + 1;
  }
  return out;
}

std::string join_lines(const std::vector<std::string>& lines) {
  std::string t;
  for (const auto& l : lines)
    t += l + "\n";
  return t;
}

struct Span {
  std::size_t line, at, len;
};

bool ident_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
}

// Scalars after "key: ", "[", "," or "- " (values), and mapping keys, of the lines outside
// comments: the places a mutation replaces. Scanned by hand: std::regex recurses once per
// character and overflows the stack on long lines.
std::vector<Span> spans(const std::vector<std::string>& lines, bool keys) {
  std::vector<Span> out;
  for (std::size_t l = 0; l < lines.size(); ++l) {
    const std::string code = lines[l].substr(0, lines[l].find('#'));
    const std::size_t n = code.size();
    for (std::size_t i = 0; i < n; ++i) {
      const char c = code[i];
      if (keys) {
        if (c != ':' || (i + 1 < n && code[i + 1] != ' ' && code[i + 1] != '\t')) continue;
        std::size_t k = i;
        while (k > 0 && ident_char(code[k - 1]))
          --k;
        if (k < i && !std::isdigit(static_cast<unsigned char>(code[k])))
          out.push_back({l, k, i - k});
        continue;
      }
      const bool after_colon = c == ':' && i + 1 < n && (code[i + 1] == ' ' || code[i + 1] == '\t');
      const bool after_dash =
          c == '-' && i + 1 < n && code[i + 1] == ' ' && code.find_first_not_of(' ') == i;
      if (!(after_colon || after_dash || c == '[' || c == ',')) continue;
      std::size_t a = i + 1;
      while (a < n && (code[a] == ' ' || code[a] == '\t'))
        ++a;
      if (a >= n || std::string_view(",[]{}").find(code[a]) != std::string_view::npos) continue;
      std::size_t e = a;
      while (e < n && std::string_view(",[]{}").find(code[e]) == std::string_view::npos)
        ++e;
      while (e > a && (code[e - 1] == ' ' || code[e - 1] == '\t'))
        --e;
      if (e > a) out.push_back({l, a, e - a});
    }
  }
  return out;
}

const std::vector<std::string> kScalars = {".nan",
                                           ".inf",
                                           "-.inf",
                                           "-1",
                                           "0",
                                           "1",
                                           "-0",
                                           "1e308",
                                           "-1e308",
                                           "1e-320",
                                           "4.9e-324",
                                           "99999999999999999999999",
                                           "9223372036854775807",
                                           "-9223372036854775808",
                                           "2147483648",
                                           "4294967296",
                                           "",
                                           "''",
                                           "\"\"",
                                           "abc",
                                           "[1, 2]",
                                           "[]",
                                           "[[1]]",
                                           "[.nan, .inf, 1]",
                                           "{a: 1}",
                                           "{}",
                                           "~",
                                           "null",
                                           "true",
                                           "0x1F",
                                           "1_000",
                                           "1.5",
                                           "2.5e-3",
                                           "*nope",
                                           "&x 1",
                                           "!!binary x"};
const std::vector<std::string> kJunk = {
    "- ",  ": :",        "&a [*a, *a]", "key: [",        "\t",       "{", "]", "? [a]", "---",
    "...", "x: !!map 1", "%YAML 1.2",   "'unterminated", "<<: *nope"};

/// One mutation of a YAML text, described in `log`.
std::string mutate_text(const std::string& text, Rng& rng, std::string& log) {
  auto lines = split_lines(text);
  if (lines.empty()) lines.push_back("");
  const std::size_t n = lines.size();
  const std::size_t l = rng.below(n);
  switch (rng.below(11)) {
  case 0:
    log += fmt::format("delete line {}; ", l + 1);
    lines.erase(lines.begin() + long(l));
    break;
  case 1:
    log += fmt::format("duplicate line {}; ", l + 1);
    lines.insert(lines.begin() + long(l), lines[l]);
    break;
  case 2: {
    const std::size_t m = rng.below(n);
    log += fmt::format("swap lines {} and {}; ", l + 1, m + 1);
    std::swap(lines[l], lines[m]);
    break;
  }
  case 3:
  case 4:
  case 5: { // replace a scalar value (the most frequent mutation)
    const auto sp = spans(lines, false);
    if (sp.empty()) break;
    const Span s = sp[rng.below(sp.size())];
    const std::string& r = kScalars[rng.below(kScalars.size())];
    log += fmt::format("line {}: value '{}' -> '{}'; ", s.line + 1,
                       lines[s.line].substr(s.at, s.len), r);
    lines[s.line].replace(s.at, s.len, r);
    break;
  }
  case 6: { // replace a key by another key of the file, or by a misspelt one
    const auto sp = spans(lines, true);
    if (sp.empty()) break;
    const Span s = sp[rng.below(sp.size())];
    const Span o = sp[rng.below(sp.size())];
    std::string r = lines[o.line].substr(o.at, o.len);
    if (rng.below(4) == 0) r += "x";
    log += fmt::format("line {}: key '{}' -> '{}'; ", s.line + 1, lines[s.line].substr(s.at, s.len),
                       r);
    lines[s.line].replace(s.at, s.len, r);
    break;
  }
  case 7: { // duplicate a key: the pair "key: value" once more after itself
    const std::string code = lines[l].substr(0, lines[l].find('#'));
    const auto ks = spans({code}, true);
    if (code.find('{') != std::string::npos && !ks.empty()) {
      const Span k = ks[rng.below(ks.size())];
      std::size_t e = k.at + k.len + 1;
      while (e < code.size() && code[e] == ' ')
        ++e;
      if (e < code.size() && code[e] == '[') {
        e = code.find(']', e);
        e = e == std::string::npos ? code.size() : e + 1;
      } else {
        while (e < code.size() && code[e] != ',' && code[e] != '}')
          ++e;
      }
      const std::string pair = code.substr(k.at, e - k.at);
      log += fmt::format("line {}: key '{}' duplicated; ", l + 1, code.substr(k.at, k.len));
      lines[l].insert(e, ", " + pair);
    } else {
      log += fmt::format("duplicate line {} (key); ", l + 1);
      lines.insert(lines.begin() + long(l) + 1, lines[l]);
    }
    break;
  }
  case 8: { // indentation
    const int k = int(rng.below(5));
    log += fmt::format("line {}: indentation {}; ", l + 1, k);
    if (k < 2 && !lines[l].empty() && lines[l][0] == ' ')
      lines[l].erase(0, std::min<std::size_t>(std::size_t(k + 1), lines[l].find_first_not_of(' ')));
    else
      lines[l].insert(0, k == 4 ? std::string("\t") : std::string(std::size_t(k % 4 + 1), ' '));
    break;
  }
  case 9: {
    const std::string& j = kJunk[rng.below(kJunk.size())];
    log += fmt::format("insert '{}' before line {}; ", j, l + 1);
    lines.insert(lines.begin() + long(l), j);
    break;
  }
  default: { // bytes: truncate or flip one bit
    std::string t = join_lines(lines);
    const std::size_t at = rng.below(t.size());
    if (rng.below(2)) {
      log += fmt::format("truncate at byte {}; ", at);
      return t.substr(0, at);
    }
    const int bit = int(rng.below(8));
    log += fmt::format("byte {} bit {} flipped; ", at, bit);
    t[at] = char(t[at] ^ (1 << bit));
    return t;
  }
  }
  return join_lines(lines);
}

/// Outcomes of one reader's cases.
struct Tally {
  int ok = 0, input_errors = 0, other_errors = 0, failures = 0, unchanged = 0;
  double slowest = 0;
  std::string slowest_case;
};

/// Runs `read` on the input and checks its outcome; false (with a test failure naming the case
/// and printing the input) when it is neither a success nor a clastic::Error naming `file`.
bool check_outcome(const std::function<void()>& read, const std::string& file,
                   const std::string& what, const std::string& shown, Tally& t) {
  std::string bad;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    read();
    ++t.ok;
  } catch (const InputError& e) {
    ++t.input_errors;
    if (std::string(e.what()).find(file) == std::string::npos)
      bad = fmt::format("InputError not naming {}: {}", file, e.what());
  } catch (const Error& e) {
    ++t.other_errors;
    if (std::string(e.what()).find(file) == std::string::npos)
      bad = fmt::format("{} not naming {}: {}", typeid(e).name(), file, e.what());
  } catch (const std::exception& e) {
    bad = fmt::format("an exception not of clastic::Error ({}): {}", typeid(e).name(), e.what());
  } catch (...) {
    bad = "an exception not derived from std::exception";
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (secs > t.slowest) t.slowest = secs, t.slowest_case = what;
  if (bad.empty()) return true;
  ++t.failures;
  ADD_FAILURE() << what << ": " << bad << "\n--- the input ---\n" << shown << "\n--- end ---";
  return false;
}

void report(const std::string& name, std::uint64_t seed, int count, const Tally& t) {
  std::cout << fmt::format("fuzz {}: seed {:#x}, {} cases: {} read, {} input errors, {} other "
                           "clastic errors, {} failures{}; slowest {:.3f} s ({})\n",
                           name, seed, count, t.ok, t.input_errors, t.other_errors, t.failures,
                           t.unchanged ? fmt::format(", {} left unchanged", t.unchanged) : "",
                           t.slowest, t.slowest_case);
}

/// Fuzzes a YAML reader: `count` cases, each 1 to 3 mutations of one of `files` (read from
/// the source tree; `edit` may adapt the text first, e.g. a record path). The mutated text is
/// parsed under the file's own path, so relative paths in it resolve as they would.
void fuzz_yaml(const std::string& name, const std::vector<fs::path>& files, std::uint64_t seed,
               int count, const std::function<void(const InputFile&)>& read,
               const std::function<std::string(std::string)>& edit = {}) {
  ASSERT_FALSE(files.empty());
  std::vector<std::string> texts;
  for (const auto& f : files) {
    std::string t = slurp(f);
    ASSERT_FALSE(t.empty()) << f;
    if (edit) t = edit(t);
    // The unmutated input reads: the cases below start from valid inputs.
    ASSERT_NO_THROW(read(*InputFile::parse(t, f.string()))) << f;
    texts.push_back(t);
  }
  Rng rng{seed};
  Tally t;
  for (int c = 0; c < count && t.failures < 5; ++c) {
    const std::size_t k = rng.below(files.size());
    std::string log, text = texts[k];
    const int n_mut = 1 + int(rng.below(3));
    for (int m = 0; m < n_mut; ++m)
      text = mutate_text(text, rng, log);
    const std::string file = files[k].string();
    check_outcome([&] { read(*InputFile::parse(text, file)); }, file,
                  fmt::format("{} case {} (seed {:#x}) of {}: {}", name, c, seed,
                              files[k].lexically_relative(kSource).string(), log),
                  text, t);
  }
  report(name, seed, count, t);
  // Some mutants are still valid and some are refused: the mutations reach the readers.
  EXPECT_GT(t.ok, 0);
  EXPECT_GT(t.input_errors, count / 4);
}

std::vector<fs::path> examples(const std::vector<std::string>& names) {
  std::vector<fs::path> out;
  for (const auto& n : names)
    out.push_back(kSource / n);
  return out;
}

std::vector<fs::path> examples_in(const std::string& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(kSource / dir))
    if (e.path().extension() == ".yaml") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

/// A folder of its own for the binary files of one test.
fs::path work_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / fmt::format("clastic_fuzz_{}_{}", name, ::getpid());
  fs::create_directories(d);
  return d;
}

/// One mutation of a binary file: flip a bit, truncate, delete or duplicate a run of bytes,
/// or overwrite 8 bytes (a length or a count) with 0 or all ones.
std::string mutate_bytes(const std::string& bytes, Rng& rng, std::string& log) {
  std::string b = bytes;
  if (b.empty()) return b;
  const std::size_t at = rng.below(b.size());
  switch (rng.below(5)) {
  case 0: {
    const int bit = int(rng.below(8));
    log += fmt::format("byte {} bit {} flipped; ", at, bit);
    b[at] = char(b[at] ^ (1 << bit));
    break;
  }
  case 1:
    log += fmt::format("truncate at byte {}; ", at);
    b.resize(at);
    break;
  case 2: {
    const std::size_t len = std::min(b.size() - at, 1 + rng.below(64));
    log += fmt::format("delete bytes {}..{}; ", at, at + len);
    b.erase(at, len);
    break;
  }
  case 3: {
    const std::size_t len = std::min(b.size() - at, 1 + rng.below(64));
    log += fmt::format("duplicate bytes {}..{}; ", at, at + len);
    b.insert(at, b.substr(at, len));
    break;
  }
  default: {
    const std::size_t a8 = at & ~std::size_t(7);
    const char fill = rng.below(2) ? char(0xff) : char(0);
    log += fmt::format("8 bytes at {} set to {:#04x}; ", a8, fill & 0xff);
    for (std::size_t k = a8; k < std::min(b.size(), a8 + 8); ++k)
      b[k] = fill;
    break;
  }
  }
  return b;
}

/// Fuzzes a binary reader on `path` (a valid file written by the test): `count` mutated files,
/// each read by `read`.
void fuzz_binary(const std::string& name, const fs::path& path, std::uint64_t seed, int count,
                 const std::function<void()>& read) {
  const std::string bytes = slurp(path);
  ASSERT_GT(bytes.size(), 64u);
  ASSERT_NO_THROW(read()) << path;
  Rng rng{seed};
  Tally t;
  for (int c = 0; c < count && t.failures < 5; ++c) {
    std::string log;
    std::string b = bytes;
    const int n_mut = 1 + int(rng.below(2));
    for (int m = 0; m < n_mut; ++m)
      b = mutate_bytes(b, rng, log);
    if (b == bytes) { // e.g. zeros written over zeros: not a mutant
      ++t.unchanged;
      continue;
    }
    spit(path, b);
    check_outcome(
        read, path.string(), fmt::format("{} case {} (seed {:#x}): {}", name, c, seed, log),
        fmt::format("{} bytes (the valid file has {}); mutations: {}", b.size(), bytes.size(), log),
        t);
  }
  report(name, seed, count, t);
  EXPECT_EQ(t.ok, 0) << "a mutated file was accepted (the checksum should refuse every one)";
}

} // namespace

TEST(FuzzInputs, SceneFiles) {
  auto files = examples_in("examples/dem");
  files.push_back(kSource / "tests/app/inputs/two_balls.yaml");
  fuzz_yaml("scene", files, 0x5ce7e01, 400, [](const InputFile& in) {
    dem::Scene sc = dem::read_scene(in);
    dem::init_scene(sc);
  });
}

TEST(FuzzInputs, PrepareFiles) {
  fuzz_yaml("prepare",
            examples({"examples/soil/prepare_30.yaml", "examples/soil/prepare_e0_stress.yaml",
                      "examples/soil/prepare_demo.yaml", "examples/soil/paper/prepare_159.yaml"}),
            0x9e9a7e02, 300, [](const InputFile& in) { (void)dem::read_prepare_setup(in); });
}

TEST(FuzzInputs, LabFiles) {
  fuzz_yaml("lab",
            // The grid samples (the other examples read a sample file a run makes).
            examples({"examples/soil/lab_grid_demo.yaml", "examples/soil/accuracy_base.yaml",
                      "examples/soil/accuracy_pack.yaml", "tests/app/lab_resume.yaml",
                      "tests/app/inputs/tiny_lab.yaml"}),
            0x1ab03, 400, [](const InputFile& in) { (void)dem::read_lab_setup(in); });
}

TEST(FuzzInputs, CrushFiles) {
  fuzz_yaml("crush", examples({"examples/crush_flaws.yaml"}), 0xc7054, 200,
            [](const InputFile& in) { (void)dem::read_crush_setup(in); });
}

TEST(FuzzInputs, ElementTestFiles) {
  fuzz_yaml("element-test", examples_in("examples/element_test"), 0xe1e05, 400,
            [](const InputFile& in) { (void)constitutive::read_element_test(in); });
}

// The calibration examples read the main job's record (out/lab_demo.h5, made by a run): here
// the copy committed for the calibration tests.
TEST(FuzzInputs, CalibrationFiles) {
  const std::string record = (kSource / "tests/calibration/data/lab_demo.h5").string();
  fuzz_yaml(
      "calibration", examples_in("examples/calibration"), 0xca1106, 300,
      [](const InputFile& in) { (void)calibration::read_calibration(in); },
      [&](std::string t) {
        const std::string from = "../../out/lab_demo.h5";
        for (auto p = t.find(from); p != std::string::npos; p = t.find(from))
          t.replace(p, from.size(), record);
        return t;
      });
}

#ifdef CLASTIC_FUZZ_FEM
TEST(FuzzInputs, FemFiles) {
  // The FE inputs (a mesh section; examples/fem/element_*.yaml are element tests beside them).
  std::vector<fs::path> files;
  for (const auto& f : examples_in("examples/fem"))
    if (slurp(f).find("\nmesh:") != std::string::npos) files.push_back(f);
  fuzz_yaml("fem", files, 0xfe307, 400,
            [](const InputFile& in) { (void)fem::read_fem_config(in.root()); });
}
#endif

TEST(FuzzInputs, ParticleCsv) {
  const fs::path dir = work_dir("csv");
  const fs::path csv = dir / "balls.csv";
  const std::string valid = "# box 0 0.01 0 0.01 0 0.01\n"
                            "id,x,y,z,radius,density,vx,vy,vz\n"
                            "0,0.002,0.005,0.005,0.001,2650,0,0,0\n"
                            "1,0.006,0.005,0.005,0.001,2650,0.1,0,-0.2\n"
                            "2,0.005,0.002,0.008,0.0008,2650,0,0,0\n";
  spit(csv, valid);
  ASSERT_NO_THROW((void)dem::read_ball_csv(csv.string()));
  Rng rng{0xc5708};
  Tally t;
  const int count = 300;
  for (int c = 0; c < count && t.failures < 5; ++c) {
    std::string log, text = valid;
    auto lines = split_lines(text);
    const std::size_t l = rng.below(lines.size());
    switch (rng.below(4)) {
    case 0: { // a field replaced
      std::vector<std::size_t> commas{std::size_t(-1)};
      for (std::size_t k = 0; k < lines[l].size(); ++k)
        if (lines[l][k] == ',' || lines[l][k] == ' ') commas.push_back(k);
      commas.push_back(lines[l].size());
      const std::size_t f = rng.below(commas.size() - 1);
      const std::string& r = kScalars[rng.below(kScalars.size())];
      log += fmt::format("line {} field {} -> '{}'; ", l + 1, f, r);
      lines[l].replace(commas[f] + 1, commas[f + 1] - commas[f] - 1, r);
      text = join_lines(lines);
      break;
    }
    case 1:
      log += fmt::format("delete line {}; ", l + 1);
      lines.erase(lines.begin() + long(l));
      text = join_lines(lines);
      break;
    case 2:
      log += fmt::format("duplicate line {}; ", l + 1);
      lines.insert(lines.begin() + long(l), lines[l]);
      text = join_lines(lines);
      break;
    default:
      text = mutate_bytes(text, rng, log);
      break;
    }
    spit(csv, text);
    check_outcome([&] { (void)dem::read_ball_csv(csv.string()); }, csv.string(),
                  fmt::format("particle CSV case {} (seed 0xc5708): {}", c, log), text, t);
  }
  report("particle CSV", 0xc5708, count, t);
  EXPECT_GT(t.ok, 0);
  EXPECT_GT(t.input_errors, count / 4);
  fs::remove_all(dir);
}

// A one-grain sample (tests/app/inputs/tiny_lab.yaml's grid, not run), written and mutated.
TEST(FuzzInputs, SampleFiles) {
  const fs::path dir = work_dir("sample");
  const fs::path path = dir / "one.sample";
  const auto input = InputFile::load((kSource / "tests/app/inputs/tiny_lab.yaml").string());
  dem::write_sample(path.string(), dem::lab_sample(dem::read_lab_setup(*input)));
  fuzz_binary("sample file", path, 0x5a3b1e09, 200, [&] { (void)dem::read_sample(path.string()); });
  fs::remove_all(dir);
}

// A checkpoint of tests/app/inputs/two_balls.yaml after 5 steps, mutated; read against the
// scene it belongs to.
TEST(FuzzInputs, Checkpoints) {
  const fs::path dir = work_dir("checkpoint");
  const fs::path path = dir / "two_balls.ckpt";
  const auto input = InputFile::load((kSource / "tests/app/inputs/two_balls.yaml").string());
  {
    dem::Scene sc = dem::read_scene(*input);
    dem::init_scene(sc);
    sc.system.run(5);
    dem::write_checkpoint(path.string(), sc, dem::RunState{});
  }
  fuzz_binary("checkpoint", path, 0xc4e0a10, 200, [&] {
    dem::Scene sc = dem::read_scene(*input);
    dem::RunState st;
    dem::read_checkpoint(path.string(), sc, st);
  });
  fs::remove_all(dir);
}
