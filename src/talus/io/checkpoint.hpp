#pragma once
// Checkpoints: full double precision, versioned, with a checksum, written atomically
// (temporary file + rename) into DIR/checkpoints/checkpoint_SSSSSSSSS.bin (S = step).
//
// Layout (little-endian): "TALUSCKP", u32 version, u32 dimension, u64 payload bytes, payload,
// u64 FNV-1a hash of everything before it. The payload holds the SimState fields in order.
#include <optional>
#include <string>
#include <vector>

#include "talus/particles/state.hpp"

namespace talus::io {

inline constexpr unsigned kCheckpointVersion = 3;

template <int D>
std::string encode_checkpoint(const SimState<D>& s);

// Throws IoError naming `what` (a path) when the bytes are truncated, corrupted (checksum), of
// another version or of another dimension.
template <int D>
SimState<D> decode_checkpoint(const std::string& bytes, const std::string& what);

// Writes DIR/checkpoints/checkpoint_<step>.bin atomically and keeps the newest `keep` files.
template <int D>
std::string write_checkpoint(const std::string& dir, const SimState<D>& s, int keep = 2);

// The newest checkpoint of DIR that decodes; older ones are tried when the newest is broken,
// and each broken one is reported in *skipped. nullopt when there is none.
template <int D>
std::optional<SimState<D>> read_latest_checkpoint(const std::string& dir,
                                                  std::vector<std::string>* skipped = nullptr,
                                                  std::string* path = nullptr);

}  // namespace talus::io
