#include "clastic/core/error.hpp"

#include <fmt/format.h>

namespace clastic {

std::string SourceLocation::str() const {
  if (file.empty()) return "<input>";
  if (line <= 0) return file;
  return fmt::format("{}:{}", file, line);
}

namespace {
// A value or key echoed in a message is cut to its first 160 characters: a 10 MB scalar must
// not become a 10 MB message.
std::string clip(const std::string& s) {
  constexpr std::size_t kMax = 160;
  if (s.size() <= kMax) return s;
  return fmt::format("{}... ({} characters)", s.substr(0, kMax), s.size());
}

std::string compose(const SourceLocation& where, const std::string& key, const std::string& value,
                    const std::string& problem, const std::string& allowed) {
  std::string msg = clip(where.str()) + ": ";
  if (!key.empty()) msg += clip(key);
  if (!value.empty()) msg += fmt::format(" = '{}'", clip(value));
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
