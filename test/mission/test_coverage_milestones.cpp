// CoverageMilestones: the first crossing of 90 / 95 / 99 % is kept, later samples never move it.
#include <gtest/gtest.h>

#include <random>

#include <nlohmann/json.hpp>

#include "hilbert_explorer/mission/coverage_milestones.h"
#include "hilbert_explorer/mission/report.h"

namespace he = hilbert_explorer;

TEST(CoverageMilestones, KeepsTheFirstSampleAtOrAboveEachLevel) {
  he::CoverageMilestones m;
  m.observe(0.50, 10.0, 5.0);
  EXPECT_FALSE(m.path_m_90);
  m.observe(0.90, 20.0, 9.0);  // exactly at the level counts
  m.observe(0.89, 21.0, 9.5);  // coverage can dip (the map changes its mind); the first crossing stays
  m.observe(0.93, 22.0, 10.0);
  ASSERT_TRUE(m.path_m_90 && m.time_s_90);
  EXPECT_EQ(*m.path_m_90, 20.0);
  EXPECT_EQ(*m.time_s_90, 9.0);
  EXPECT_FALSE(m.path_m_95);
  m.observe(1.0, 30.0, 12.0);  // one jump past two levels sets both at this sample
  EXPECT_EQ(*m.path_m_95, 30.0);
  EXPECT_EQ(*m.path_m_99, 30.0);
  EXPECT_EQ(*m.time_s_99, 12.0);
  EXPECT_EQ(*m.path_m_90, 20.0);
}

TEST(CoverageMilestones, AreOrderedAlongAnyRun) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> step(0.0, 0.02), dip(-0.01, 0.0);
  for (int run = 0; run < 50; ++run) {
    he::CoverageMilestones m;
    double c = 0.0, path = 0.0, t = 0.0;
    for (int k = 0; k < 200; ++k) {
      c = std::min(1.0, std::max(0.0, c + step(rng) + dip(rng)));
      path += 0.3;
      t += 0.1;
      m.observe(c, path, t);
    }
    if (m.path_m_95) {
      ASSERT_TRUE(m.path_m_90);
      EXPECT_LE(*m.path_m_90, *m.path_m_95);
      EXPECT_LE(*m.time_s_90, *m.time_s_95);
    }
    if (m.path_m_99) {
      ASSERT_TRUE(m.path_m_95);
      EXPECT_LE(*m.path_m_95, *m.path_m_99);
    }
  }
}

TEST(CoverageMilestones, WriteSixKeysWithNullForLevelsNotReached) {
  he::CoverageMilestones m;
  m.observe(0.96, 40.0, 20.0);
  nlohmann::json j;
  he::addMilestones(m, j);
  EXPECT_EQ(j.size(), 6u);
  EXPECT_EQ(j["path_m_90"], 40.0);
  EXPECT_EQ(j["time_s_95"], 20.0);
  EXPECT_TRUE(j["path_m_99"].is_null());
  EXPECT_TRUE(j["time_s_99"].is_null());
}
