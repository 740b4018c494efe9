// Occlusion test of thesis 3.4.4: the four configurations of Figure 3.3, the combined case of
// Figure 3.4, the height test, the region's length, orientation, and bad input.
#include <gtest/gtest.h>

#include <vector>

#include "comms/error.h"
#include "world/vision/occlusion_test.h"

using namespace gp::vision;

namespace {

// The eye looks along +z at a target 10 m away that is 1 m wide (w = 0.5) and 1 m tall.
const glm::vec3 kEye(0.0f, 1.6f, 0.0f);
const OcclusionTarget kTarget{glm::vec3(0.0f, 0.0f, 10.0f), 0.5f, 1.0f};

// A yaw-0 box standing at (x, 0, z), `halfX` wide across the line of sight, 2 m tall.
OrientedBox wallAt(float x, float z, float halfX, float height = 2.0f, float halfZ = 0.1f) {
  return OrientedBox::fromYaw(glm::vec3(x, 0.0f, z), 0.0f, glm::vec3(halfX, 0.5f * height, halfZ));
}

}  // namespace

TEST(VisionOcclusion, Figure33aOccluderBesideTheRegionIsRejected) {
  const std::vector<OrientedBox> occ{wallAt(3.0f, 5.0f, 0.5f)};
  const auto r = testOcclusion(kEye, kTarget, occ);
  EXPECT_FALSE(r.occluded);
  EXPECT_EQ(r.reason, OcclusionReason::Visible);
  EXPECT_TRUE(r.spans.empty()) << "case (a) must be rejected, not kept as a partial span";
}

TEST(VisionOcclusion, Figure33bWideOccluderAcrossTheRegionOccludes) {
  const std::vector<OrientedBox> occ{wallAt(3.0f, 5.0f, 0.5f), wallAt(0.2f, 5.0f, 2.0f)};
  const auto r = testOcclusion(kEye, kTarget, occ);
  EXPECT_TRUE(r.occluded);
  EXPECT_EQ(r.reason, OcclusionReason::FullyOccluded);
  EXPECT_EQ(r.occluder, 1);
  const std::vector<std::string> names{"bin", "wall"};
  EXPECT_EQ(describe(r, names), "fully occluded by wall");
}

TEST(VisionOcclusion, Figure33cSmallOccluderInsideTheRegionLeavesTheTargetVisible) {
  const std::vector<OrientedBox> occ{wallAt(0.0f, 5.0f, 0.2f)};
  const auto r = testOcclusion(kEye, kTarget, occ);
  EXPECT_FALSE(r.occluded);
  ASSERT_EQ(r.spans.size(), 1u);
  EXPECT_NEAR(r.spans[0].min, -0.2f, 1e-5f);
  EXPECT_NEAR(r.spans[0].max, 0.2f, 1e-5f);
}

TEST(VisionOcclusion, Figure33dOffCentreOccluderIsOnlyPartial) {
  const std::vector<OrientedBox> occ{wallAt(0.6f, 5.0f, 0.5f)};
  const auto r = testOcclusion(kEye, kTarget, occ);
  EXPECT_FALSE(r.occluded);
  ASSERT_EQ(r.spans.size(), 1u);
  // Looking along +z, the across axis points to +x, so the span is [0.1, 1.1].
  EXPECT_NEAR(r.spans[0].min, 0.1f, 1e-5f);
  EXPECT_NEAR(r.spans[0].max, 1.1f, 1e-5f);
}

TEST(VisionOcclusion, Figure34TwoPartialOccludersTogetherOcclude) {
  const std::vector<OrientedBox> occ{wallAt(0.6f, 5.0f, 0.5f), wallAt(-0.3f, 7.0f, 0.5f)};
  // Each alone leaves the target visible.
  EXPECT_FALSE(testOcclusion(kEye, kTarget, std::span(occ).subspan(0, 1)).occluded);
  EXPECT_FALSE(testOcclusion(kEye, kTarget, std::span(occ).subspan(1, 1)).occluded);
  const auto r = testOcclusion(kEye, kTarget, occ);
  EXPECT_TRUE(r.occluded);
  EXPECT_EQ(r.reason, OcclusionReason::SpansCover);
  EXPECT_EQ(r.cover.occluders, (std::vector<int>{0, 1}));
  EXPECT_NEAR(r.cover.min, -0.8f, 1e-5f);
  EXPECT_NEAR(r.cover.max, 1.1f, 1e-5f);
  const std::vector<std::string> names{"hedge", "car"};
  EXPECT_EQ(describe(r, names).rfind("occluded by spans of hedge, car", 0), 0u) << describe(r, names);
}

TEST(VisionOcclusion, DisjointSpansAreNotMergedAcrossTheGap) {
  // The printed test (newMin < oldMax OR newMax > oldMin) would merge these two spans into one
  // covering [-1.1, 1.1]; they leave a gap from -0.2 to 0.1 through which the target is seen.
  const std::vector<OrientedBox> occ{wallAt(0.6f, 5.0f, 0.5f), wallAt(-0.65f, 6.0f, 0.45f)};
  const auto r = testOcclusion(kEye, kTarget, occ);
  EXPECT_FALSE(r.occluded);
  EXPECT_EQ(r.spans.size(), 2u);
}

TEST(VisionOcclusion, ABridgingSpanJoinsTwoEarlierSpans) {
  const std::vector<OrientedBox> occ{wallAt(-0.6f, 4.0f, 0.3f), wallAt(0.6f, 5.0f, 0.3f), wallAt(0.0f, 6.0f, 0.4f)};
  EXPECT_FALSE(testOcclusion(kEye, kTarget, std::span(occ).subspan(0, 2)).occluded);
  const auto r = testOcclusion(kEye, kTarget, occ);
  EXPECT_TRUE(r.occluded);
  EXPECT_EQ(r.reason, OcclusionReason::SpansCover);
  EXPECT_EQ(r.cover.occluders, (std::vector<int>{0, 1, 2}));
}

TEST(VisionOcclusion, ShorterOccluderCannotOcclude) {
  const std::vector<OrientedBox> low{wallAt(0.0f, 5.0f, 2.0f, 0.99f)};
  EXPECT_FALSE(testOcclusion(kEye, kTarget, low).occluded);
  const std::vector<OrientedBox> same{wallAt(0.0f, 5.0f, 2.0f, 1.0f)};
  EXPECT_TRUE(testOcclusion(kEye, kTarget, same).occluded);
  // The comparison is of tops: a target on a 1 m table is taller than a 1.5 m wall on the floor.
  const OcclusionTarget raised{glm::vec3(0.0f, 1.0f, 10.0f), 0.5f, 1.0f};
  const std::vector<OrientedBox> wall{wallAt(0.0f, 5.0f, 2.0f, 1.5f)};
  EXPECT_FALSE(testOcclusion(kEye, raised, wall).occluded);
}

TEST(VisionOcclusion, OccludersBehindTheEyeOrBeyondTheTargetDoNotOcclude) {
  const std::vector<OrientedBox> behind{wallAt(0.0f, -2.0f, 5.0f)};
  EXPECT_FALSE(testOcclusion(kEye, kTarget, behind).occluded);
  const std::vector<OrientedBox> beyond{wallAt(0.0f, 12.0f, 5.0f)};
  EXPECT_FALSE(testOcclusion(kEye, kTarget, beyond).occluded);
  // A wall straddling the target's centre is partly between: it hides it.
  const std::vector<OrientedBox> straddling{wallAt(0.0f, 10.0f, 5.0f, 2.0f, 1.0f)};
  EXPECT_TRUE(testOcclusion(kEye, kTarget, straddling).occluded);
}

TEST(VisionOcclusion, TheOccludersOrientationCounts) {
  // A thin wall 4 m long: across the line of sight it hides the target, along it it does not.
  const glm::vec3 half(2.0f, 1.0f, 0.05f);
  const std::vector<OrientedBox> across{OrientedBox::fromYaw(glm::vec3(0, 0, 5), 30.0f, half)};
  EXPECT_EQ(testOcclusion(kEye, kTarget, across).reason, OcclusionReason::FullyOccluded);
  const std::vector<OrientedBox> along{OrientedBox::fromYaw(glm::vec3(0, 0, 5), 90.0f, half)};
  const auto r = testOcclusion(kEye, kTarget, along);
  EXPECT_FALSE(r.occluded);
  ASSERT_EQ(r.spans.size(), 1u);
  EXPECT_NEAR(r.spans[0].max - r.spans[0].min, 0.1f, 1e-4f);
}

TEST(VisionOcclusion, RegionIsRectangularNotATriangle) {
  // Close to the eye a triangular region would be narrow and this 0.3 m-wide box would cover it;
  // the rectangle keeps the full width there, so the target stays visible.
  const std::vector<OrientedBox> occ{wallAt(0.0f, 0.5f, 0.3f)};
  EXPECT_FALSE(testOcclusion(kEye, kTarget, occ).occluded);
}

TEST(VisionOcclusion, TargetFromBoxUsesTheWidthAcrossTheLineOfSight) {
  const OrientedBox car = OrientedBox::fromYaw(glm::vec3(0, 0, 10), 0.0f, glm::vec3(0.9f, 0.7f, 2.1f));
  EXPECT_NEAR(occlusionTargetFromBox(car, kEye).halfWidth, 0.9f, 1e-5f);
  EXPECT_NEAR(occlusionTargetFromBox(car, kEye).height, 1.4f, 1e-5f);
  // Seen from the side the car is 4.2 m wide.
  EXPECT_NEAR(occlusionTargetFromBox(car, glm::vec3(-10, 1.6f, 10)).halfWidth, 2.1f, 1e-4f);
}

TEST(VisionOcclusion, TargetAtTheEyeIsNeverOccluded) {
  const OcclusionTarget atEye{glm::vec3(0, 0, 0), 0.5f, 1.0f};
  const std::vector<OrientedBox> occ{wallAt(0.0f, 0.0f, 5.0f)};
  const auto r = testOcclusion(kEye, atEye, occ);
  EXPECT_FALSE(r.occluded);
  EXPECT_EQ(r.reason, OcclusionReason::TargetAtEye);
}

TEST(VisionOcclusion, BadInputIsRejected) {
  const std::vector<OrientedBox> ok{wallAt(0.0f, 5.0f, 2.0f)};
  EXPECT_THROW(testOcclusion(glm::vec3(NAN, 1.6f, 0), kTarget, ok), gp::Error);
  EXPECT_THROW(testOcclusion(glm::vec3(INFINITY, 1.6f, 0), kTarget, ok), gp::Error);
  EXPECT_THROW(testOcclusion(kEye, OcclusionTarget{glm::vec3(0, 0, 10), 0.0f, 1.0f}, ok), gp::Error);
  EXPECT_THROW(testOcclusion(kEye, OcclusionTarget{glm::vec3(0, 0, 10), 0.5f, NAN}, ok), gp::Error);
  std::vector<OrientedBox> flat{wallAt(0.0f, 5.0f, 2.0f)};
  flat[0].halfExtents.y = 0.0f;
  try {
    testOcclusion(kEye, kTarget, flat);
    FAIL() << "a zero-size box must be rejected";
  } catch (const gp::Error& e) {
    EXPECT_NE(std::string(e.what()).find("occluder 0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("zero-size"), std::string::npos) << e.what();
  }
  std::vector<OrientedBox> badQuat{wallAt(0.0f, 5.0f, 2.0f)};
  badQuat[0].orientation = glm::quat(0, 0, 0, 0);
  EXPECT_THROW(testOcclusion(kEye, kTarget, badQuat), gp::Error);
}
