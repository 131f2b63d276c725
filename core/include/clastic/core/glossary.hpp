// One glossary of names (style guide point 5) for HDF5 datasets, CSV columns, calibration
// vectors and docs. SI units; compression positive. docs/records.md is generated from it.
#pragma once

#include <string>
#include <vector>

namespace clastic {

struct GlossaryEntry {
  std::string name;
  std::string unit;
  std::string description;
};

/// Every entry, in documentation order.
const std::vector<GlossaryEntry>& glossary();
/// Entry by name, or nullptr.
const GlossaryEntry* glossary_find(const std::string& name);
/// Markdown table of the glossary.
std::string glossary_markdown();

} // namespace clastic
