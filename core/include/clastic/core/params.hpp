// Declared parameters (style guide point 4): every input parameter is declared once with its
// name, unit, default, bounds and one line of doc. Reading a YAML mapping against a table rejects
// unknown keys, wrong types and out-of-range values with file:line, key, value and what is
// allowed. `clastic params` prints every table, and docs/parameters.md is generated from it.
#pragma once

#include "clastic/core/error.hpp"

#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace clastic {

enum class ParamKind { Real, Integer, Boolean, Choice, Text };

struct ParamSpec {
  std::string name;
  ParamKind kind = ParamKind::Real;
  std::string unit; ///< SI unit, "-" for dimensionless
  std::string doc;  ///< one line
  // Real / Integer: default and closed/open bounds.
  std::optional<double> default_value;
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  // Choice / Text / Boolean default as text.
  std::vector<std::string> choices;
  std::optional<std::string> default_text;
  /// Real without a default: when absent it takes the value of this (earlier) parameter, e.g.
  /// M_yield of M. Its bounds still apply to a given value.
  std::string same_as;

  [[nodiscard]] bool required() const { return !default_value && !default_text && same_as.empty(); }
  [[nodiscard]] std::string allowed() const; ///< e.g. "(0, inf)" or "one of: a, b"
  [[nodiscard]] std::string default_str() const;
};

/// Builder helpers for compact declarations.
ParamSpec real(std::string name, std::string unit, std::optional<double> def, double lo, double hi,
               std::string doc, bool lo_open = false, bool hi_open = false);
ParamSpec positive(std::string name, std::string unit, std::optional<double> def, std::string doc);
ParamSpec integer(std::string name, std::optional<long> def, long lo, long hi, std::string doc);
ParamSpec boolean(std::string name, bool def, std::string doc);
ParamSpec choice(std::string name, std::vector<std::string> choices, std::optional<std::string> def,
                 std::string doc);
ParamSpec text(std::string name, std::optional<std::string> def, std::string doc);

class Section;

/// Values read from one mapping, with where each came from (for relation errors).
class ParamValues {
public:
  [[nodiscard]] double real(const std::string& name) const;
  [[nodiscard]] long integer(const std::string& name) const;
  [[nodiscard]] bool boolean(const std::string& name) const;
  [[nodiscard]] const std::string& text(const std::string& name) const; ///< Choice or Text
  [[nodiscard]] bool given(const std::string& name) const; ///< present in the file (not default)
  [[nodiscard]] bool has(const std::string& name) const;   ///< declared in the table read
  [[nodiscard]] SourceLocation where(const std::string& name) const;
  [[nodiscard]] std::string key_path(const std::string& name) const;
  /// Throws InputError at `name` unless `ok`: use for relations between parameters.
  void require(bool ok, const std::string& name, const std::string& problem,
               const std::string& allowed) const;
  /// All values as (name, printable value) in declaration order, for record attributes.
  [[nodiscard]] std::vector<std::pair<std::string, std::string>> listing() const;
  [[nodiscard]] std::map<std::string, double> reals() const;

  struct Entry {
    double num = 0;
    std::string txt;
    bool given = false;
    SourceLocation where;
    ParamKind kind = ParamKind::Real;
  };

private:
  friend class ParamTable;
  std::vector<std::string> order_;
  std::map<std::string, Entry> entries_;
  std::string prefix_;
  SourceLocation section_where_;
  [[nodiscard]] const Entry& at(const std::string& name) const;
};

/// A named table of declared parameters (one per model / protocol / scene section).
class ParamTable {
public:
  ParamTable(std::string section, std::string doc, std::vector<ParamSpec> specs);
  [[nodiscard]] const std::string& section() const { return section_; }
  [[nodiscard]] const std::string& doc() const { return doc_; }
  [[nodiscard]] const std::vector<ParamSpec>& specs() const { return specs_; }
  [[nodiscard]] const ParamSpec* find(const std::string& name) const;
  /// Declare that key `old_name` of earlier inputs is now `new_name` (a declared parameter):
  /// an input that still uses the old key gets an InputError naming the new one, never the
  /// plain "unknown key". Chains on a temporary: `ParamTable(...).renamed("kt", "ks")`.
  [[nodiscard]] ParamTable&& renamed(std::string old_name, std::string new_name) &&;
  /// The renamed keys, old name first.
  [[nodiscard]] const std::vector<std::pair<std::string, std::string>>& renamed_keys() const {
    return renamed_;
  }

  /// Read `sec` against this table. `extra_keys` are keys handled by the caller (e.g. nested
  /// sections) and are not reported as unknown.
  [[nodiscard]] ParamValues read(const Section& sec,
                                 const std::vector<std::string>& extra_keys = {}) const;
  /// Defaults only (every parameter must have a default).
  [[nodiscard]] ParamValues defaults() const;
  /// Values from name-to-value maps (what an optimiser holds) through the same checks as a
  /// file: unknown names, non-finite or out-of-range reals, non-integers, unknown choices are
  /// InputError naming `prefix.name` at `origin`; absent parameters take their defaults
  /// (required ones are errors).
  [[nodiscard]] ParamValues values(const std::map<std::string, double>& reals,
                                   const std::map<std::string, std::string>& texts,
                                   const std::string& prefix, const std::string& origin) const;

  /// Markdown table of the declarations.
  [[nodiscard]] std::string markdown() const;

private:
  std::string section_, doc_;
  std::vector<ParamSpec> specs_;
  std::vector<std::pair<std::string, std::string>> renamed_;
  /// Throws the "renamed" InputError when `key` is an old name (`where`, `path`: the key's).
  void check_renamed(const std::string& key, const SourceLocation& where,
                     const std::string& path) const;
};

/// Text for one Markdown table cell: '|' escaped so it cannot split the row.
[[nodiscard]] std::string markdown_cell(const std::string& text);

} // namespace clastic
