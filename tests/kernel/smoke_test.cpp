#include <gtest/gtest.h>

#include "agents/timeline.h"

TEST(Kernel, Builds) {
  gp::Timeline t;
  auto& c = t.root().child("a").addConst<double>("x", 1.0);
  EXPECT_EQ(c.get(), 1.0);
}
