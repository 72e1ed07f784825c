#include "talus/core/error.hpp"

namespace talus {

namespace {
std::string join(const std::vector<std::string>& m) {
  std::string s;
  for (const auto& x : m) {
    if (!s.empty()) s += '\n';
    s += x;
  }
  return s;
}
}  // namespace

CaseError::CaseError(std::vector<std::string> messages)
    : std::runtime_error(join(messages)), messages_(std::move(messages)) {}

}  // namespace talus
