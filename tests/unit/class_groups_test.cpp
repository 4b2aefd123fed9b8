#include "cort/tracker/class_groups.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

namespace cort {
namespace {

const ClassNames kClasses({"Car", "Van", "Truck", "Pedestrian", "Cyclist"});

TEST(ClassGroups, PerClassIsOneGroupPerClassInOrder) {
  const auto g = ClassGroups::perClass(kClasses);
  ASSERT_EQ(g.size(), 5u);
  for (ClassId c = 0; c < 5; ++c) {
    EXPECT_EQ(g.groupOf(c), c);
    EXPECT_EQ(g.group(static_cast<std::size_t>(c)).name, kClasses.name(c));
  }
}

TEST(ClassGroups, AllIsTheMonolithicBaseline) {
  const auto g = ClassGroups::parse("all", kClasses);
  ASSERT_EQ(g.size(), 1u);
  EXPECT_EQ(g.group(0).name, "all");
  EXPECT_EQ(g.group(0).classes.size(), 5u);
}

TEST(ClassGroups, UnnamedClassesGetTheirOwnGroups) {
  const auto g = ClassGroups::parse("car+van+truck", kClasses);  // case-insensitive names
  ASSERT_EQ(g.size(), 3u);
  EXPECT_EQ(g.group(0).name, "Car+Van+Truck");
  EXPECT_EQ(g.groupOf(0), 0);
  EXPECT_EQ(g.groupOf(2), 0);
  EXPECT_EQ(g.groupOf(3), 1);
  EXPECT_EQ(g.groupOf(4), 2);
  EXPECT_EQ(g.describe(), "Car+Van+Truck | Pedestrian | Cyclist");
}

TEST(ClassGroups, RejectsBadSpecifications) {
  EXPECT_THROW(ClassGroups::parse("car+bus", kClasses), std::invalid_argument);       // unknown
  EXPECT_THROW(ClassGroups::parse("car+van,van", kClasses), std::invalid_argument);   // twice
  EXPECT_THROW(ClassGroups::parse("car,,van", kClasses), std::invalid_argument);      // empty
  EXPECT_THROW(ClassGroups::parse("car++van", kClasses), std::invalid_argument);
  EXPECT_THROW(ClassGroups(kClasses, {{"g", {}}}), std::invalid_argument);
  EXPECT_THROW(ClassGroups(kClasses, {{"g", {"Car"}}, {"g", {"Van"}}}), std::invalid_argument);
  try {
    ClassGroups::parse("car+bus", kClasses);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'bus'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("Pedestrian"), std::string::npos);  // lists known ones
  }
}

}  // namespace
}  // namespace cort
