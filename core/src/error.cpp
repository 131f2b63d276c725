#include "clastic/core/error.hpp"

#include <fmt/format.h>

namespace clastic {

std::string SourceLocation::str() const {
  if (file.empty()) return "<input>";
  if (line <= 0) return file;
  return fmt::format("{}:{}", file, line);
}

namespace {
std::string compose(const SourceLocation& where, const std::string& key, const std::string& value,
                    const std::string& problem, const std::string& allowed) {
  std::string msg = where.str() + ": ";
  if (!key.empty()) msg += key;
  if (!value.empty()) msg += fmt::format(" = '{}'", value);
  if (!key.empty() || !value.empty()) msg += ": ";
  msg += problem;
  if (!allowed.empty()) msg += "; allowed: " + allowed;
  return msg;
}
} // namespace

InputError::InputError(SourceLocation where, std::string key, std::string value,
                       std::string problem, std::string allowed)
    : Error(compose(where, key, value, problem, allowed)), where_(std::move(where)),
      key_(std::move(key)), value_(std::move(value)), allowed_(std::move(allowed)) {}

} // namespace clastic
