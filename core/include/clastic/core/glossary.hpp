// One glossary of names (style guide point 5) for HDF5 datasets, CSV columns, calibration
// vectors and docs. SI units; compression positive. docs/records.md is generated from it.
#pragma once

#include <string>
#include <vector>

namespace clastic {

/// How a record stores a name's datasets (docs/records.md): integer quantities (steps, counts,
/// ids, seeds, codes, flags) as int64, everything measured as float64, words as strings.
enum class Storage { Real, Integer, Text };

struct GlossaryEntry {
  std::string name;
  std::string unit;
  std::string description;
  Storage storage = Storage::Real;
};

/// "float64", "int64" or "string".
const char* storage_name(Storage s);

/// Every entry, in documentation order.
const std::vector<GlossaryEntry>& glossary();
/// Entry by name, or nullptr.
const GlossaryEntry* glossary_find(const std::string& name);
/// Markdown table of the glossary.
std::string glossary_markdown();

} // namespace clastic
