#include "firmware/app/profile_registry.hpp"

#include <set>
#include <string>

#include <gtest/gtest.h>

namespace pickline {
namespace {

TEST(ProfileRegistry, InspectIsBuiltIn) {
    const ProfileEntry* e = findProfile("inspect");
    ASSERT_NE(e, nullptr);
    auto p = e->make(ProfileSettings{});
    ASSERT_NE(p, nullptr);
    EXPECT_STREQ(p->name(), "inspect");
    EXPECT_FALSE(p->needsLabels());
}

TEST(ProfileRegistry, UnknownNamesAreNotFound) {
    EXPECT_EQ(findProfile("no_such_profile"), nullptr);
    EXPECT_EQ(findProfile(""), nullptr);
    EXPECT_EQ(findProfile("inspec"), nullptr);
}

TEST(ProfileRegistry, EveryEntryMakesTheProfileItNames) {
    std::set<std::string> names;
    for (const ProfileEntry& e : profileRegistry()) {
        SCOPED_TRACE(e.name);
        EXPECT_TRUE(names.insert(e.name).second) << "registered twice";
        EXPECT_NE(std::string(e.summary), "");
        auto p = e.make(ProfileSettings{});
        ASSERT_NE(p, nullptr);
        EXPECT_STREQ(p->name(), e.name);
        EXPECT_EQ(p->outputs() & ~(kTargetLines | kTargetFruits | kTargetBunches), 0u);
        EXPECT_EQ(findProfile(e.name), &e);
    }
    EXPECT_GE(names.size(), 1u);
}

}  // namespace
}  // namespace pickline
