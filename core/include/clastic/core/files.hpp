// Atomic file output: write beside the target under a temporary name, then rename, so that an
// interrupted run never leaves a half-written file under the final name.
#pragma once

#include <string>
#include <vector>

namespace clastic {

void write_text_atomic(const std::string& path, const std::string& content);

/// CSV with a header of glossary names (units in the header as name[unit]).
void write_csv_atomic(const std::string& path, const std::vector<std::string>& names,
                      const std::vector<std::vector<double>>& columns);

} // namespace clastic
