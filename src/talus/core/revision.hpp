#pragma once
// The git revision the binary was built from (short hash, "-dirty" when tracked files differed
// from it, "unknown" outside a git checkout); written at build time (cmake/revision.cmake).
namespace talus {
const char* git_revision();
}  // namespace talus
