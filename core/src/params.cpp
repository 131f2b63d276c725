#include "clastic/core/params.hpp"

#include "clastic/core/input.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace clastic {

namespace {
std::string num(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{}", v);
}
std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v)
    s += (s.empty() ? "" : ", ") + x;
  return s;
}
} // namespace

std::string ParamSpec::allowed() const {
  switch (kind) {
  case ParamKind::Real:
  case ParamKind::Integer:
    return fmt::format("{}{}, {}{}{}", lo_open ? "(" : "[", num(lo), num(hi), hi_open ? ")" : "]",
                       kind == ParamKind::Integer ? " (integer)" : "");
  case ParamKind::Boolean:
    return "true or false";
  case ParamKind::Choice:
    return "one of: " + join(choices);
  case ParamKind::Text:
    return "text";
  }
  return "";
}

std::string ParamSpec::default_str() const {
  if (default_value) return num(*default_value);
  if (!same_as.empty()) return "= " + same_as;
  if (default_text) return *default_text;
  return "(required)";
}

ParamSpec real(std::string name, std::string unit, std::optional<double> def, double lo, double hi,
               std::string doc, bool lo_open, bool hi_open) {
  ParamSpec s;
  s.name = std::move(name);
  s.kind = ParamKind::Real;
  s.unit = std::move(unit);
  s.doc = std::move(doc);
  s.default_value = def;
  s.lo = lo;
  s.hi = hi;
  s.lo_open = lo_open;
  s.hi_open = hi_open;
  return s;
}

ParamSpec positive(std::string name, std::string unit, std::optional<double> def, std::string doc) {
  return real(std::move(name), std::move(unit), def, 0.0, std::numeric_limits<double>::infinity(),
              std::move(doc), true, true);
}

ParamSpec integer(std::string name, std::optional<long> def, long lo, long hi, std::string doc) {
  ParamSpec s;
  s.name = std::move(name);
  s.kind = ParamKind::Integer;
  s.unit = "-";
  s.doc = std::move(doc);
  if (def) s.default_value = static_cast<double>(*def);
  s.lo = static_cast<double>(lo);
  s.hi = static_cast<double>(hi);
  return s;
}

ParamSpec boolean(std::string name, bool def, std::string doc) {
  ParamSpec s;
  s.name = std::move(name);
  s.kind = ParamKind::Boolean;
  s.unit = "-";
  s.doc = std::move(doc);
  s.default_text = def ? "true" : "false";
  return s;
}

ParamSpec choice(std::string name, std::vector<std::string> choices, std::optional<std::string> def,
                 std::string doc) {
  ParamSpec s;
  s.name = std::move(name);
  s.kind = ParamKind::Choice;
  s.unit = "-";
  s.doc = std::move(doc);
  s.choices = std::move(choices);
  s.default_text = std::move(def);
  return s;
}

ParamSpec text(std::string name, std::optional<std::string> def, std::string doc) {
  ParamSpec s;
  s.name = std::move(name);
  s.kind = ParamKind::Text;
  s.unit = "-";
  s.doc = std::move(doc);
  s.default_text = std::move(def);
  return s;
}

// ---------------------------------------------------------------------------------------------

const ParamValues::Entry& ParamValues::at(const std::string& name) const {
  auto it = entries_.find(name);
  if (it == entries_.end())
    throw std::logic_error("parameter '" + name + "' was not declared in section '" + prefix_ +
                           "'");
  return it->second;
}

double ParamValues::real(const std::string& name) const {
  return at(name).num;
}
long ParamValues::integer(const std::string& name) const {
  return static_cast<long>(std::llround(at(name).num));
}
bool ParamValues::boolean(const std::string& name) const {
  return at(name).txt == "true";
}
const std::string& ParamValues::text(const std::string& name) const {
  return at(name).txt;
}
bool ParamValues::given(const std::string& name) const {
  return at(name).given;
}
bool ParamValues::has(const std::string& name) const {
  return entries_.count(name) > 0;
}
SourceLocation ParamValues::where(const std::string& name) const {
  const auto& e = at(name);
  return e.given ? e.where : section_where_;
}
std::string ParamValues::key_path(const std::string& name) const {
  return prefix_.empty() ? name : prefix_ + "." + name;
}

void ParamValues::require(bool ok, const std::string& name, const std::string& problem,
                          const std::string& allowed) const {
  if (ok) return;
  const auto& e = at(name);
  const std::string value =
      (e.kind == ParamKind::Real || e.kind == ParamKind::Integer) ? num(e.num) : e.txt;
  throw InputError(where(name), key_path(name), value, problem, allowed);
}

std::vector<std::pair<std::string, std::string>> ParamValues::listing() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& n : order_) {
    const auto& e = entries_.at(n);
    out.emplace_back(key_path(n), (e.kind == ParamKind::Real || e.kind == ParamKind::Integer)
                                      ? num(e.num)
                                      : e.txt);
  }
  return out;
}

std::map<std::string, double> ParamValues::reals() const {
  std::map<std::string, double> out;
  for (const auto& [n, e] : entries_)
    if (e.kind == ParamKind::Real || e.kind == ParamKind::Integer) out[n] = e.num;
  return out;
}

// ---------------------------------------------------------------------------------------------

ParamTable::ParamTable(std::string section, std::string doc, std::vector<ParamSpec> specs)
    : section_(std::move(section)), doc_(std::move(doc)), specs_(std::move(specs)) {
  for (std::size_t i = 0; i < specs_.size(); ++i)
    for (std::size_t j = i + 1; j < specs_.size(); ++j)
      if (specs_[i].name == specs_[j].name)
        throw std::logic_error("parameter '" + specs_[i].name + "' declared twice in '" + section_ +
                               "'");
}

ParamTable&& ParamTable::renamed(std::string old_name, std::string new_name) && {
  if (!find(new_name))
    throw std::logic_error("renamed key '" + old_name + "' -> '" + new_name + "': '" + new_name +
                           "' is not declared in '" + section_ + "'");
  if (find(old_name))
    throw std::logic_error("renamed key '" + old_name + "' is still declared in '" + section_ +
                           "'");
  renamed_.emplace_back(std::move(old_name), std::move(new_name));
  return std::move(*this);
}

void ParamTable::check_renamed(const std::string& key, const SourceLocation& where,
                               const std::string& path) const {
  for (const auto& [from, to] : renamed_)
    if (key == from) {
      std::string to_path = path;
      to_path.replace(to_path.size() - from.size(), from.size(), to);
      throw InputError(where, path, "", "this key was renamed to " + to_path, "");
    }
}

const ParamSpec* ParamTable::find(const std::string& name) const {
  for (const auto& s : specs_)
    if (s.name == name) return &s;
  return nullptr;
}

namespace {

bool in_range(const ParamSpec& s, double v) {
  if (!std::isfinite(v)) return false; // no table allows NaN or an infinity
  if (s.lo_open ? !(v > s.lo) : !(v >= s.lo)) return false;
  if (s.hi_open ? !(v < s.hi) : !(v <= s.hi)) return false;
  return true;
}

void set_default(const ParamSpec& s, ParamValues::Entry& e) {
  e.kind = s.kind;
  if (s.default_value) e.num = *s.default_value;
  if (s.default_text) e.txt = *s.default_text;
}

} // namespace

ParamValues ParamTable::defaults() const {
  ParamValues v;
  v.prefix_ = section_;
  for (const auto& s : specs_) {
    if (s.required())
      throw std::logic_error("parameter '" + s.name + "' has no default in '" + section_ + "'");
    ParamValues::Entry e;
    set_default(s, e);
    if (!s.same_as.empty()) e.num = v.at(s.same_as).num;
    v.order_.push_back(s.name);
    v.entries_[s.name] = e;
  }
  return v;
}

ParamValues ParamTable::read(const Section& sec, const std::vector<std::string>& extra_keys) const {
  ParamValues v;
  v.prefix_ = sec.path();
  v.section_where_ = sec.where();
  const YAML::Node& node = sec.node();
  if (!node.IsMap() && !node.IsNull())
    throw InputError(sec.where(), sec.path(), sec.scalar(), "expected a mapping",
                     "key: value pairs");

  // Unknown keys first: a misspelt key must never silently fall back to a default.
  if (node.IsMap()) {
    for (const auto& kv : node) {
      const auto key = kv.first.as<std::string>();
      if (find(key) || std::find(extra_keys.begin(), extra_keys.end(), key) != extra_keys.end())
        continue;
      check_renamed(key, sec.where(kv.first), sec.key_path(key));
      std::vector<std::string> names;
      for (const auto& s : specs_)
        names.push_back(s.name);
      names.insert(names.end(), extra_keys.begin(), extra_keys.end());
      throw InputError(sec.where(kv.first), sec.key_path(key), "", "unknown key",
                       "one of: " + join(names));
    }
  }

  for (const auto& s : specs_) {
    ParamValues::Entry e;
    set_default(s, e);
    const YAML::Node n = node.IsMap() ? node[s.name] : YAML::Node();
    const std::string key = sec.key_path(s.name);
    if (!n) {
      if (s.required())
        throw InputError(sec.where(), key, "", "required parameter is missing",
                         s.allowed() + (s.unit != "-" ? " [" + s.unit + "]" : ""));
      if (!s.same_as.empty()) e.num = v.at(s.same_as).num;
    } else {
      e.given = true;
      e.where = sec.where(n);
      if (!n.IsScalar())
        throw InputError(e.where, key, n.IsMap() ? "<mapping>" : "<list>", "expected a scalar",
                         s.allowed());
      const std::string raw = n.Scalar();
      switch (s.kind) {
      case ParamKind::Real:
      case ParamKind::Integer: {
        double x = 0;
        bool ok = true;
        try {
          x = n.as<double>();
        } catch (const YAML::Exception&) {
          ok = false;
        }
        if (!ok || (s.kind == ParamKind::Integer && (std::floor(x) != x)))
          throw InputError(e.where, key, raw,
                           s.kind == ParamKind::Integer ? "not an integer" : "not a number",
                           s.allowed());
        if (!in_range(s, x))
          throw InputError(e.where, key, raw,
                           std::isfinite(x) ? "out of range" : "not a finite number", s.allowed());
        e.num = x;
        break;
      }
      case ParamKind::Boolean: {
        bool b = false;
        try {
          b = n.as<bool>();
        } catch (const YAML::Exception&) {
          throw InputError(e.where, key, raw, "not a boolean", s.allowed());
        }
        e.txt = b ? "true" : "false";
        break;
      }
      case ParamKind::Choice:
        if (std::find(s.choices.begin(), s.choices.end(), raw) == s.choices.end())
          throw InputError(e.where, key, raw, "not a known choice", s.allowed());
        e.txt = raw;
        break;
      case ParamKind::Text:
        e.txt = raw;
        break;
      }
    }
    v.order_.push_back(s.name);
    v.entries_[s.name] = e;
  }
  return v;
}

ParamValues ParamTable::values(const std::map<std::string, double>& reals,
                               const std::map<std::string, std::string>& texts,
                               const std::string& prefix, const std::string& origin) const {
  ParamValues v;
  v.prefix_ = prefix;
  v.section_where_ = SourceLocation{origin, 0, 0};
  const SourceLocation at{origin, 0, 0};
  const auto key = [&](const std::string& n) { return prefix.empty() ? n : prefix + "." + n; };
  const auto names_of = [&](bool numeric) {
    std::vector<std::string> names;
    for (const auto& s : specs_)
      if ((s.kind == ParamKind::Real || s.kind == ParamKind::Integer) == numeric)
        names.push_back(s.name);
    return "one of: " + join(names);
  };
  for (const auto& [n, x] : reals) {
    const ParamSpec* s = find(n);
    if (!s || (s->kind != ParamKind::Real && s->kind != ParamKind::Integer))
      throw InputError(at, key(n), num(x), s ? "not a numeric parameter" : "unknown parameter",
                       names_of(true));
  }
  for (const auto& [n, t] : texts) {
    const ParamSpec* s = find(n);
    if (!s || s->kind == ParamKind::Real || s->kind == ParamKind::Integer)
      throw InputError(at, key(n), t, s ? "a numeric parameter given as text" : "unknown parameter",
                       names_of(false));
  }
  for (const auto& s : specs_) {
    ParamValues::Entry e;
    set_default(s, e);
    e.where = at;
    const bool numeric = s.kind == ParamKind::Real || s.kind == ParamKind::Integer;
    const auto r = reals.find(s.name);
    const auto t = texts.find(s.name);
    if (numeric && r != reals.end()) {
      const double x = r->second;
      if (s.kind == ParamKind::Integer && std::isfinite(x) && std::floor(x) != x)
        throw InputError(at, key(s.name), num(x), "not an integer", s.allowed());
      if (!in_range(s, x))
        throw InputError(at, key(s.name), num(x),
                         std::isfinite(x) ? "out of range" : "not a finite number", s.allowed());
      e.num = x;
      e.given = true;
    } else if (!numeric && t != texts.end()) {
      const std::string& x = t->second;
      if (s.kind == ParamKind::Choice &&
          std::find(s.choices.begin(), s.choices.end(), x) == s.choices.end())
        throw InputError(at, key(s.name), x, "not a known choice", s.allowed());
      if (s.kind == ParamKind::Boolean && x != "true" && x != "false")
        throw InputError(at, key(s.name), x, "not a boolean", s.allowed());
      e.txt = x;
      e.given = true;
    } else if (s.required()) {
      throw InputError(at, key(s.name), "", "required parameter is missing", s.allowed());
    } else if (!s.same_as.empty()) {
      e.num = v.at(s.same_as).num;
    }
    v.order_.push_back(s.name);
    v.entries_[s.name] = e;
  }
  return v;
}

// A '|' inside a cell (|f|, ||R||) would split the Markdown table row: escape it.
std::string markdown_cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string ParamTable::markdown() const {
  std::string out = fmt::format("### `{}`\n\n{}\n\n", section_, doc_);
  out += "| name | unit | default | allowed | meaning |\n|---|---|---|---|---|\n";
  for (const auto& s : specs_)
    out += fmt::format("| `{}` | {} | {} | {} | {} |\n", s.name, markdown_cell(s.unit),
                       markdown_cell(s.default_str()), markdown_cell(s.allowed()),
                       markdown_cell(s.doc));
  if (!renamed_.empty()) {
    out += "\nRenamed keys (an input using the old name is refused with the new one): ";
    for (std::size_t k = 0; k < renamed_.size(); ++k)
      out += fmt::format("{}`{}` -> `{}`", k ? ", " : "", renamed_[k].first, renamed_[k].second);
    out += ".\n";
  }
  return out + "\n";
}

} // namespace clastic
