// Progress reports: numbers, rate and ETA; a bar redrawn in place on terminals, lines in logs.
#include "flsim/dataset/progress.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace flsim {
namespace {

std::string contents(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string s;
  char buf[512];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, n);
  return s;
}

TEST(Progress, FormatsCountRateAndEta) {
  EXPECT_EQ(ProgressReporter::format("flsim dataset", 50, 200, 10.0, false),
            "flsim dataset: 50/200 (25.0%) 5.0 img/s ETA 0:30");
  EXPECT_EQ(ProgressReporter::format("x", 200, 200, 4.0, false), "x: 200/200 (100.0%) 50.0 img/s ETA 0:00");
  EXPECT_EQ(ProgressReporter::format("x", 10, 7210, 1.0, false), "x: 10/7210 (0.1%) 10.0 img/s ETA 12:00");
  EXPECT_EQ(ProgressReporter::format("x", 0, 10, 0.0, false), "x: 0/10 (0.0%) 0.0 img/s ETA --:--");
  const std::string bar = ProgressReporter::format("x", 50, 200, 10.0, true);
  EXPECT_EQ(bar.rfind("x: [########......................] 50/200", 0), 0u) << bar;
}

TEST(Progress, PlainLinesInLogsAndOneRedrawnLineOnTerminals) {
  std::FILE* log = std::tmpfile();
  ASSERT_NE(log, nullptr);
  {
    ProgressReporter p(log, "run", 3, 0, 0.0);  // plain lines, no rate limit
    p.update(1);
    p.update(2);
    p.finish(3);
  }
  const std::string lines = contents(log);
  EXPECT_EQ(std::count(lines.begin(), lines.end(), '\n'), 3) << lines;
  EXPECT_EQ(lines.find('\r'), std::string::npos);
  EXPECT_NE(lines.find("run: 3/3 (100.0%)"), std::string::npos) << lines;
  std::fclose(log);

  std::FILE* tty = std::tmpfile();
  {
    ProgressReporter p(tty, "run", 3, 1);
    p.update(1);  // within 0.1 s of the start: not drawn
    p.finish(3);
  }
  const std::string bar = contents(tty);
  EXPECT_EQ(std::count(bar.begin(), bar.end(), '\n'), 1) << bar;
  EXPECT_EQ(bar.front(), '\r');
  EXPECT_NE(bar.find("[##############################] 3/3"), std::string::npos) << bar;
  std::fclose(tty);
}

}  // namespace
}  // namespace flsim
