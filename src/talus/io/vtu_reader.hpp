#pragma once
// Reads back the VTU frames Talus writes (appended raw binary, UInt64 headers), for the analysis
// commands. Not a general VTK reader: other encodings are refused with a clear error.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace talus::io {

struct VtuFrame {
  double time = 0.0;                          // s (TimeValue)
  std::vector<std::array<double, 3>> points;  // m
  std::vector<std::array<double, 3>> velocity;
  std::vector<std::uint8_t> kind;
};

VtuFrame read_vtu(const std::string& path);

}  // namespace talus::io
