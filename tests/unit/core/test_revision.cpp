// The revision in run.json and --version is the one the sources were at when built (it is found
// at build time, so a pull and a rebuild without a new configure do not leave a stale one).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "talus/core/revision.hpp"

namespace {
std::string head_of_source_tree() {
  const std::string cmd =
      std::string("git -C '") + TALUS_SOURCE_DIR + "' rev-parse --short HEAD 2>/dev/null";
  FILE* f = popen(cmd.c_str(), "r");
  if (!f) return {};
  char buf[128] = {};
  std::string out;
  while (fgets(buf, sizeof buf, f)) out += buf;
  if (pclose(f) != 0) return {};
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}
}  // namespace

TEST(Revision, NamesTheCommitTheBinaryWasBuiltFrom) {
  const std::string rev = talus::git_revision();
  const std::string head = head_of_source_tree();
  if (head.empty()) {  // not a git checkout (a source tarball): the build says so
    EXPECT_EQ(rev, "unknown");
    return;
  }
  // The commit, with "-dirty" when tracked files differed from it at build time.
  EXPECT_TRUE(rev == head || rev == head + "-dirty") << rev << " against HEAD " << head;
}
