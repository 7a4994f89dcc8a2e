// Progress (coupling/common/progress.h): the terminal line and the quiet batch mode.

#include "coupling/common/progress.h"

#include <gtest/gtest.h>

#include <string>

using namespace viscol;

TEST(Progress, OffATerminalAShortRunPrintsNothing)
{
  testing::internal::CaptureStdout();  // stdout becomes a file: not a terminal
  {
    Progress p("run");
    EXPECT_FALSE(p.enabled());
    p.update(0.5, 1.0, 10);
    p.update(1.0, 2.0, 20);
  }
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "");
}

TEST(Progress, ForcedLineShowsFractionTimeAndEnd)
{
  testing::internal::CaptureStdout();
  {
    Progress p("run", true);
    p.update(0.25, 0.5, -1);
    p.finish();
  }
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("run  25.0%"), std::string::npos) << out;
  EXPECT_NE(out.find("t=0.5 s"), std::string::npos) << out;
  EXPECT_NE(out.find("run done in"), std::string::npos) << out;
}

TEST(Progress, UnknownFractionShowsTheDetailWithoutPercentOrEta)
{
  testing::internal::CaptureStdout();
  {
    Progress p("dem collapse", true);
    p.update(-1, 1.27, -1, "", "settling: fastest network grain 0.035 m/s");
    p.finish();
  }
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("dem collapse  t=1.27 s  settling: fastest network grain 0.035 m/s"),
            std::string::npos)
      << out;
  EXPECT_EQ(out.find('%'), std::string::npos) << out;
  EXPECT_EQ(out.find("ETA"), std::string::npos) << out;
}
