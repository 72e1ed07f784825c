#pragma once
// File writes that a reader (ParaView, a plotting script, a restart) never sees half done.
#include <string>
#include <string_view>

namespace talus::io {

// Writes `bytes` to `path + ".tmp"` in the same folder, flushes and fsyncs it, then renames it
// over `path` (atomic on POSIX file systems) and fsyncs the folder. On any failure the temporary
// file is removed, `path` keeps its previous content, and talus::IoError is thrown naming the
// path and strerror(errno).
void write_file_atomic(const std::string& path, std::string_view bytes);

// Appends `line` (a '\n' is added when missing) to `path` with one write(2) on an O_APPEND
// descriptor, so a concurrent reader sees whole lines only. Creates the file when absent.
// With `sync`, the file is fsynced after the write. Failures throw talus::IoError; a write that
// fails part-way (a full disk) is cut back off, so the file keeps its whole lines only.
void append_line(const std::string& path, std::string_view line, bool sync = false);

// Reads a whole file; throws talus::IoError when it cannot be opened or read.
std::string read_file(const std::string& path);

}  // namespace talus::io
