#include "drivers/gpio/gpio_lines.hpp"

#include <string>

#include <gtest/gtest.h>

namespace pickline {
namespace {

TEST(GpioLines, NoChipGivesTheQuietFake) {
    auto lines = openGpioLines({});
    ASSERT_TRUE(lines) << lines.error().message();
    EXPECT_TRUE((*lines)->setReady(true));
    EXPECT_TRUE((*lines)->setFault(false));
    EXPECT_FALSE((*lines)->hasTrigger());
    auto w = (*lines)->waitTrigger(1);
    ASSERT_TRUE(w);
    EXPECT_EQ(*w, TriggerWait::kTimeout);
}

TEST(GpioLines, MissingChipIsAClearError) {
    GpioOptions o;
    o.chip = "pickline-no-such-gpiochip";
    o.readyLine = 3;
    auto lines = openGpioLines(o);
    ASSERT_FALSE(lines);
    EXPECT_NE(std::string(lines.error().message()).find("pickline-no-such-gpiochip"), std::string::npos)
        << lines.error().message();
}

TEST(FakeGpioLines, RecordsOutputsAndDeliversInjectedTriggers) {
    FakeGpioLines fake;
    fake.setHasTrigger(true);
    ASSERT_TRUE(fake.setReady(true));
    ASSERT_TRUE(fake.setFault(true));
    ASSERT_TRUE(fake.setFault(false));
    EXPECT_TRUE(fake.ready());
    EXPECT_FALSE(fake.fault());
    EXPECT_EQ(fake.faultChanges(), 2);
    fake.injectTrigger();
    fake.injectTrigger();
    EXPECT_EQ(*fake.waitTrigger(0), TriggerWait::kTriggered);
    EXPECT_EQ(*fake.waitTrigger(0), TriggerWait::kTriggered);
    EXPECT_EQ(*fake.waitTrigger(0), TriggerWait::kTimeout);
}

}  // namespace
}  // namespace pickline
