#pragma once
// ParaView collection (.pvd) listing the VTU frames of a run with their physical times, so
// ParaView shows time, not frame numbers.
#include <string>
#include <utility>
#include <vector>

namespace talus::io {

class PvdWriter {
 public:
  // The collection is <dir>/<basename>.pvd; nothing is written until add() or truncate_after().
  explicit PvdWriter(std::string dir, std::string basename = "particles");

  // Appends a frame (time in s, file name relative to dir) and rewrites the .pvd atomically
  // with all entries so far. Times must increase strictly (std::logic_error otherwise); adding
  // the same time and file as the last entry again is a no-op rewrite. Throws IoError, and then
  // leaves the entries as they were (those of the file on disk).
  void add(double time, const std::string& vtu_filename_relative);

  // Replaces the entries with those of an existing <dir>/<basename>.pvd (for restart). Returns
  // false, leaving the entries empty, when there is no such file; throws IoError when it
  // cannot be read or parsed.
  bool load_existing();

  // Drops every entry with time > `time` and rewrites the .pvd (restart from a checkpoint at
  // `time`). The VTU files themselves are left in place.
  void truncate_after(double time);

  const std::vector<std::pair<double, std::string>>& entries() const { return entries_; }
  std::string path() const;

 private:
  void rewrite() const;

  std::string dir_;
  std::string basename_;
  std::vector<std::pair<double, std::string>> entries_;
};

}  // namespace talus::io
