// Errors: two channels (style guide point 6).
//  - CLASTIC_ASSERT: programmer contracts, checked in debug builds only.
//  - clastic::Error and its children: always-on checks for input, I/O and convergence.
// Library code throws; only main() turns errors into messages and exit codes.
#pragma once

#include <cassert>
#include <stdexcept>
#include <string>

namespace clastic {

/// Base of every error Clastic reports to a user.
class Error : public std::runtime_error {
public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

/// Where in an input file something was found (1-based line; 0 when unknown).
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;
  [[nodiscard]] std::string str() const;
};

/// Bad input: names the file, line, key, offending value and what is allowed.
class InputError : public Error {
public:
  InputError(SourceLocation where, std::string key, std::string value, std::string problem,
             std::string allowed);
  [[nodiscard]] const SourceLocation& where() const { return where_; }
  [[nodiscard]] const std::string& key() const { return key_; }
  [[nodiscard]] const std::string& value() const { return value_; }
  [[nodiscard]] const std::string& allowed() const { return allowed_; }

private:
  SourceLocation where_;
  std::string key_, value_, allowed_;
};

/// File-system or HDF5 failure.
class IoError : public Error {
public:
  using Error::Error;
};

/// A computation that could not proceed (non-convergence, impossible state).
class NumericalError : public Error {
public:
  using Error::Error;
};

} // namespace clastic

#ifdef NDEBUG
#define CLASTIC_ASSERT(cond, msg) ((void)0)
#else
#define CLASTIC_ASSERT(cond, msg) assert((cond) && (msg))
#endif
