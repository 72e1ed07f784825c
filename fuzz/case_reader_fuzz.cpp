// libFuzzer target of the strict case reader (make fuzz; docs/case-format.md).
//
// Input: YAML text, optionally followed by NUL-separated --set overrides ("TEXT\0k.p=v\0...").
// The reader must either return a Case or throw talus::CaseError: any other exception, a crash,
// a hang or a sanitizer report is a finding. A case that reads must also read back identically
// from its resolved YAML (io::resolved_yaml promises a round trip).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "talus/core/error.hpp"
#include "talus/io/case_reader.hpp"

namespace {

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "case_reader_fuzz: %s\n%s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const auto nul = input.find('\0');
  const std::string text = input.substr(0, nul);
  std::vector<std::string> overrides;
  if (nul != std::string::npos) {
    std::size_t at = nul + 1;
    while (overrides.size() < 8) {
      const auto next = input.find('\0', at);
      overrides.push_back(input.substr(at, next == std::string::npos ? next : next - at));
      if (next == std::string::npos) break;
      at = next + 1;
    }
  }

  talus::config::Case c;
  try {
    c = talus::io::parse_case_string(text, "fuzz.yaml", overrides);
  } catch (const talus::CaseError& e) {
    if (e.messages().empty()) finding("a CaseError without messages", text);
    return 0;
  } catch (const std::exception& e) {
    finding("an exception other than CaseError", e.what());
  } catch (...) {
    finding("a non-std exception", "");
  }

  const std::string resolved = talus::io::resolved_yaml(c);
  try {
    const talus::config::Case back = talus::io::parse_case_string(resolved, c.source_file);
    if (!(back == c)) finding("the resolved case reads back as a different case", resolved);
  } catch (const talus::CaseError& e) {
    finding("the resolved case does not read back", resolved + "\n" + e.what());
  } catch (const std::exception& e) {
    finding("an exception other than CaseError (reading the resolved case)", e.what());
  }
  return 0;
}
