#pragma once
// Errors carry their context (file, key path, step ...). Only app/ turns them into exit codes.
#include <stdexcept>
#include <string>
#include <vector>

namespace talus {

// A problem with the case (input): exit code 2.
class CaseError : public std::runtime_error {
 public:
  explicit CaseError(const std::string& what) : std::runtime_error(what) {}
  CaseError(std::vector<std::string> messages);
  const std::vector<std::string>& messages() const { return messages_; }

 private:
  std::vector<std::string> messages_;
};

// Reading or writing files failed: exit code 3.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The numerics failed (NaN, solver divergence, time step collapse ...): exit code 4.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace talus
