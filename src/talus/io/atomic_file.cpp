#include "talus/io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "talus/core/error.hpp"

namespace talus::io {

namespace {

// strerror, with a hint where the system's words leave the cause open.
std::string reason(int err) {
  std::string r = std::strerror(err);
  if (err == EFBIG) r += " (the file size limit of the process, ulimit -f, was reached)";
  return r;
}

[[noreturn]] void fail(const std::string& what, const std::string& path, int err) {
  throw IoError(what + " '" + path + "': " + reason(err));
}

// Writes all of `bytes` to `fd`, retrying on EINTR and short writes. Returns 0 or an errno.
int write_all(int fd, std::string_view bytes) {
  const char* p = bytes.data();
  size_t left = bytes.size();
  while (left > 0) {
    const ssize_t w = ::write(fd, p, left);
    if (w < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    p += w;
    left -= static_cast<size_t>(w);
  }
  return 0;
}

std::string parent_dir(const std::string& path) {
  std::filesystem::path dir = std::filesystem::path(path).parent_path();
  return dir.empty() ? std::string(".") : dir.string();
}

}  // namespace

void write_file_atomic(const std::string& path, std::string_view bytes) {
  const std::string tmp = path + ".tmp";
  // Every message names the file meant (path) first; path itself is untouched on failure.
  const std::string kept = " ('" + path + "' is left as it was)";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int e = errno;
    throw IoError("cannot create '" + tmp + "' to write '" + path + "': " + reason(e));
  }

  int err = write_all(fd, bytes);
  std::string what = "cannot write";
  if (err == 0 && ::fsync(fd) != 0) {
    err = errno;
    what = "cannot fsync";
  }
  if (::close(fd) != 0 && err == 0) {
    err = errno;
    what = "cannot close";
  }
  if (err == 0 && std::rename(tmp.c_str(), path.c_str()) != 0) {
    err = errno;
    ::unlink(tmp.c_str());
    throw IoError("cannot rename '" + tmp + "' to '" + path + "': " + reason(err) + kept);
  }
  if (err != 0) {
    ::unlink(tmp.c_str());
    throw IoError(what + " '" + path + "' (through '" + tmp + "', removed): " + reason(err) + kept);
  }

  // Make the rename itself durable. Some file systems refuse fsync on a folder (EINVAL);
  // the data is already safe in the renamed file, so only real I/O errors are reported.
  const std::string dir = parent_dir(path);
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    const int r = ::fsync(dfd);
    const int e = errno;
    ::close(dfd);
    if (r != 0 && e == EIO) fail("cannot fsync folder", dir, e);
  }
}

void append_line(const std::string& path, std::string_view line, bool sync) {
  std::string buf(line);
  if (buf.empty() || buf.back() != '\n') buf += '\n';
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot open for appending", path, errno);
  struct stat st {};
  const off_t before = ::fstat(fd, &st) == 0 ? st.st_size : -1;
  int err = write_all(fd, buf);
  std::string what = "cannot append to";
  // A full disk can take part of the line: cut the file back so no reader sees half a row.
  if (err != 0 && before >= 0 && ::ftruncate(fd, before) != 0) {
    const int e = errno;
    ::close(fd);
    throw IoError("cannot append to '" + path + "': " + reason(err) +
                  ", and cannot cut off the partial line: " + reason(e));
  }
  if (err == 0 && sync && ::fsync(fd) != 0) {
    err = errno;
    what = "cannot fsync";
  }
  if (::close(fd) != 0 && err == 0) {
    err = errno;
    what = "cannot close";
  }
  if (err != 0) fail(what, path, err);
}

std::string read_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail("cannot open", path, errno);
  std::string out;
  char buf[1 << 16];
  for (;;) {
    const ssize_t r = ::read(fd, buf, sizeof buf);
    if (r < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      ::close(fd);
      fail("cannot read", path, e);
    }
    if (r == 0) break;
    out.append(buf, static_cast<size_t>(r));
  }
  ::close(fd);
  return out;
}

}  // namespace talus::io
