// Progress to a file (not a terminal): one line per new decile, never a line for a fraction
// that stepped back.
#include "clastic/core/log.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

using namespace clastic;

TEST(Progress, LogFileGetsOneLinePerNewDecileOnly) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    Log log(Verbosity::Normal, f);
    Progress bar(log, "stage", 1.0);
    for (double x : {0.0, 0.05, 0.12, 0.09, 0.11, 0.08, 0.25, 0.21, 0.31, 1.0})
      bar.update(x);
  }
  std::rewind(f);
  std::string text;
  for (int c; (c = std::fgetc(f)) != EOF;)
    text += char(c);
  std::fclose(f);
  int lines = 0;
  for (char c : text)
    lines += c == '\n';
  // Deciles 0, 1, 2, 3, 10: five lines; the steps back (0.09, 0.08, 0.21) and the repeats
  // within a decile (0.05, 0.11) print nothing.
  EXPECT_EQ(lines, 5) << text;
}
