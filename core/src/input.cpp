#include "clastic/core/input.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <unordered_map>

namespace clastic {

namespace {

// Every mapping key must be a scalar (the readers look keys up by name), and no key may appear
// twice in one mapping: yaml-cpp keeps both pairs and looks up the first, so a repeated key
// would otherwise be silently ignored (YAML 1.2, sec. 3.2.1.1: mapping keys are unique).
// Aliases make the node graph a DAG whose tree can be exponentially large, hence the budget;
// an alias inside its own anchor (`a: &x [*x]`) makes it a cycle, hence the depth limit
// (without it the walk overflowed the stack: found by FuzzInputs.SceneFiles).
constexpr int kMaxDepth = 256;
void check_keys(const YAML::Node& n, const std::string& name, const std::string& path,
                std::size_t& budget, int depth = 0) {
  if (budget == 0)
    throw InputError({name, 0, 0}, "", "",
                     "more than 10^7 YAML nodes (counting aliases once per "
                     "use)",
                     "a smaller input");
  --budget;
  if (depth > kMaxDepth) {
    const auto m = n.Mark();
    throw InputError({name, m.line < 0 ? 0 : m.line + 1, m.column < 0 ? 0 : m.column + 1},
                     path.substr(0, 80), "",
                     fmt::format("nested more than {} levels deep (an alias inside its own "
                                 "anchor?)",
                                 kMaxDepth),
                     "a finite, shallow document");
  }
  if (n.IsSequence()) {
    std::size_t i = 0;
    for (const auto& it : n)
      check_keys(it, name, fmt::format("{}[{}]", path, i++), budget, depth + 1);
    return;
  }
  if (!n.IsMap()) return;
  std::unordered_map<std::string, int> seen;
  for (const auto& kv : n) {
    const auto m = kv.first.Mark();
    const int line = m.line < 0 ? 0 : m.line + 1, col = m.column < 0 ? 0 : m.column + 1;
    if (!kv.first.IsScalar() && !kv.first.IsNull())
      throw InputError({name, line, col}, path, kv.first.IsMap() ? "<mapping>" : "<list>",
                       "a mapping key must be a scalar", "a plain name such as 'kn:'");
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string("~");
    const std::string key_path = path.empty() ? key : path + "." + key;
    const auto [it, fresh] = seen.emplace(key, line);
    if (!fresh)
      throw InputError({name, line, col}, key_path, "",
                       it->second > 0
                           ? fmt::format("duplicate key (first given at line {})", it->second)
                           : std::string("duplicate key"),
                       "each key once per mapping");
    check_keys(kv.second, name, key_path, budget, depth + 1);
  }
}

} // namespace

std::shared_ptr<InputFile> InputFile::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, 0}, "", "", "cannot open the input file", "a readable file");
  std::ostringstream ss;
  ss << in.rdbuf();
  // A stage input written by `clastic study` (docs/study.md) keeps the study file's line
  // numbers; its first line names the study file and the section, so that messages point there.
  const std::string text = ss.str();
  static const std::string marker = "# clastic study stage ";
  if (text.compare(0, marker.size(), marker) == 0) {
    const std::string line = text.substr(marker.size(), text.find('\n') - marker.size());
    const auto of = line.find(" of ");
    if (of != std::string::npos && of > 0)
      return parse(text, line.substr(of + 4), line.substr(0, of));
  }
  return parse(text, path);
}

std::shared_ptr<InputFile> InputFile::parse(const std::string& text, const std::string& name,
                                            const std::string& key_prefix) {
  std::shared_ptr<InputFile> f(new InputFile());
  f->name_ = name;
  f->prefix_ = key_prefix;
  f->text_ = text;
  try {
    f->root_ = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError({name, e.mark.line + 1, e.mark.column + 1}, "", "",
                     "YAML syntax error: " + e.msg, "a well-formed YAML document");
  }
  if (f->root_.IsNull()) f->root_ = YAML::Node(YAML::NodeType::Map);
  std::size_t budget = 10000000;
  check_keys(f->root_, name, "", budget);
  if (!f->root_.IsMap())
    throw InputError({name, 1, 1}, "", "", "the document must be a mapping of sections",
                     "key: value pairs at top level");
  return f;
}

Section InputFile::root() const {
  return Section(shared_from_this(), root_, prefix_);
}

Section::Section(std::shared_ptr<const InputFile> file, YAML::Node node, std::string path)
    : file_(std::move(file)), node_(std::move(node)), path_(std::move(path)) {}

SourceLocation Section::where(const YAML::Node& n) const {
  const auto m = n.Mark();
  if (m.line < 0) return {file_->name(), 0, 0};
  return {file_->name(), m.line + 1, m.column + 1};
}

SourceLocation Section::where() const {
  return where(node_);
}

std::string Section::key_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

bool Section::is_map() const {
  return node_.IsMap();
}
bool Section::is_sequence() const {
  return node_.IsSequence();
}
bool Section::has(const std::string& key) const {
  return node_.IsMap() && node_[key];
}

void Section::fail(const std::string& key, const std::string& value, const std::string& problem,
                   const std::string& allowed) const {
  SourceLocation loc = where();
  if (!key.empty() && node_.IsMap() && node_[key]) loc = where(node_[key]);
  throw InputError(loc, key_path(key), value, problem, allowed);
}

Section Section::child(const std::string& key) const {
  if (!node_.IsMap()) fail("", scalar(), "expected a mapping", "key: value pairs");
  YAML::Node c = node_[key];
  if (!c) {
    throw InputError(where(), key_path(key), "", "required section is missing",
                     "a '" + key + ":' entry");
  }
  return Section(file_, c, key_path(key));
}

std::optional<Section> Section::optional_child(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return child(key);
}

std::vector<Section> Section::items() const {
  if (!node_.IsSequence())
    throw InputError(where(), path_, scalar(), "expected a list", "a YAML sequence ('- item')");
  std::vector<Section> out;
  std::size_t i = 0;
  for (const auto& it : node_)
    out.emplace_back(file_, it, fmt::format("{}[{}]", path_, i++));
  return out;
}

std::vector<std::string> Section::keys() const {
  std::vector<std::string> out;
  if (!node_.IsMap()) return out;
  for (const auto& kv : node_)
    out.push_back(kv.first.as<std::string>());
  return out;
}

ParamValues Section::read(const ParamTable& table,
                          const std::vector<std::string>& extra_keys) const {
  return table.read(*this, extra_keys);
}

void Section::only_keys(const std::vector<std::string>& allowed) const {
  if (!node_.IsMap()) fail("", scalar(), "expected a mapping", "key: value pairs");
  for (const auto& kv : node_) {
    const auto k = kv.first.as<std::string>();
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed)
        list += (list.empty() ? "" : ", ") + a;
      throw InputError(where(kv.first), key_path(k), "", "unknown key", "one of: " + list);
    }
  }
}

std::string Section::scalar() const {
  if (node_.IsScalar()) return node_.Scalar();
  if (node_.IsMap()) return "<mapping>";
  if (node_.IsSequence()) return "<list>";
  return "";
}

std::vector<double> Section::reals(const std::string& key, std::size_t n) const {
  const Section c = child(key);
  if (!c.node().IsSequence())
    fail(key, c.scalar(), "expected a list of numbers",
         n ? fmt::format("a list of {} numbers", n) : "a list of numbers");
  std::vector<double> out;
  for (const auto& it : c.node()) {
    double x = 0;
    try {
      x = it.as<double>();
    } catch (const YAML::Exception&) {
      throw InputError(where(it), key_path(key), it.IsScalar() ? it.Scalar() : "<node>",
                       "not a number", "finite real numbers");
    }
    if (!std::isfinite(x))
      throw InputError(where(it), key_path(key), it.Scalar(), "not a finite number",
                       "finite real numbers");
    out.push_back(x);
  }
  if (n && out.size() != n)
    fail(key, fmt::format("<{} numbers>", out.size()), "wrong number of entries",
         fmt::format("exactly {} numbers", n));
  return out;
}

} // namespace clastic
