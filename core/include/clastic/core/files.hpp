// Atomic file output: write beside the target under a temporary name, then rename, so that an
// interrupted run never leaves a half-written file under the final name.
#pragma once

#include <chrono>
#include <string>
#include <vector>

namespace clastic {

/// Remove the temporary files `.NAME.part-PID` (of write_text_atomic and RecordWriter) in
/// `dir` left by processes that no longer run: PID not alive on this machine and the file not
/// modified for `min_age` (a file another machine is writing on a shared folder stays). Returns
/// how many were removed; errors are ignored (a temporary file is never worth failing a run).
std::size_t remove_stale_parts(const std::string& dir,
                               std::chrono::seconds min_age = std::chrono::seconds(600));
/// remove_stale_parts() once per folder per process (called before every atomic write).
void remove_stale_parts_once(const std::string& dir);

void write_text_atomic(const std::string& path, const std::string& content);

/// CSV with a header of glossary names (units in the header as name[unit]).
void write_csv_atomic(const std::string& path, const std::vector<std::string>& names,
                      const std::vector<std::vector<double>>& columns);

} // namespace clastic
