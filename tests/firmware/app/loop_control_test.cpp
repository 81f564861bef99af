// The frame loop's control half (loop_control.cpp): commands from the controller answered with
// ACK/NACK, the trigger modes, pause and resume, the heartbeat, the ready and fault lines,
// targets in the base frame, and link failures reported while the loop goes on.
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "drivers/replay/replay_source.hpp"
#include "firmware/app/frame_loop.hpp"
#include "firmware/app/profiles/inspect_profile.hpp"
#include "tests/drivers/replay/replay_fixture.hpp"
#include "tests/firmware/app/configure_loop.hpp"
#include "tests/firmware/app/fake_controller_link.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline {
namespace {

// One fruit per frame at a fixed camera-frame point, for the base-frame messages.
class OneFruitProfile final : public Profile {
public:
    const char* name() const noexcept override { return "citrus_fruit"; }
    unsigned outputs() const noexcept override { return kTargetFruits; }
    bool needsLabels() const noexcept override { return false; }
    Status configure(const Config&, const Calibration&, Arena&) override { return {}; }
    Status process(const RgbdFrame&, ConstLabelView, FrameTargets& targets, StageTimer& timer) noexcept override {
        FruitPose f;
        f.id = 0;
        f.centre_mm = Eigen::Vector3f(100.0f, -20.0f, 800.0f);
        f.radius_mm = 30.0f;
        f.confidence = 1.0f;
        (void)targets.fruits.push(f);
        timer.record("fruit", 1);
        return {};
    }
};

// The survey profile's output without its detector: two bunches per frame, in picking order,
// their close-range viewpoints in the camera frame and, through a hand-eye transform (90 degrees
// about z, then 250 mm along y and 400 mm up), in the robot frame.
class TwoBunchSurveyProfile final : public Profile {
public:
    TwoBunchSurveyProfile() {
        robotFromCamera.rotation << 0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0;
        robotFromCamera.translation_mm = Eigen::Vector3d(0.0, 250.0, 400.0);
    }
    const char* name() const noexcept override { return "bunch_survey"; }
    unsigned outputs() const noexcept override { return kTargetBunches; }
    bool needsLabels() const noexcept override { return false; }
    Status configure(const Config&, const Calibration&, Arena&) override { return {}; }
    Status process(const RgbdFrame&, ConstLabelView, FrameTargets& targets, StageTimer& timer) noexcept override {
        for (int k = 0; k < 2; ++k) {
            BunchTarget b;
            b.id = 5 - k;
            b.order = k;
            b.fruitCount = static_cast<std::uint32_t>(12 - 4 * k);
            b.boxMin_mm = Eigen::Vector3f(-80.0f + 200.0f * static_cast<float>(k), -50.0f, 1100.0f);
            b.boxMax_mm = b.boxMin_mm + Eigen::Vector3f(120.0f, 90.0f, 70.0f);
            b.approach_mm = Eigen::Vector3f(b.boxMin_mm.x() + 60.0f, -50.0f, 1000.0f);
            b.approachRobot_mm = robotFromCamera.apply(b.approach_mm.cast<double>()).cast<float>();
            b.hasRobotFrame = true;
            b.obbCentre_mm = 0.5f * (b.boxMin_mm + b.boxMax_mm);
            b.obbHalfExtent_mm = Eigen::Vector3f(60.0f, 45.0f, 35.0f);
            targets.bunches.push(b);
        }
        timer.record("survey", 1);
        return {};
    }
    RigidTransform robotFromCamera;
};

// The close shot's output without its segmenter: one positioning line, its top end the picking point.
class OneLineStemProfile final : public Profile {
public:
    const char* name() const noexcept override { return "stem_close"; }
    unsigned outputs() const noexcept override { return kTargetLines; }
    bool needsLabels() const noexcept override { return false; }
    Status configure(const Config&, const Calibration&, Arena&) override { return {}; }
    Status process(const RgbdFrame&, ConstLabelView, FrameTargets& targets, StageTimer& timer) noexcept override {
        PickingLine l;
        l.p0_mm = Eigen::Vector3f(10.0f, 40.0f, 130.0f);
        l.p1_mm = Eigen::Vector3f(12.0f, -20.0f, 128.0f);
        l.pickingPoint_mm = l.p1_mm;
        l.direction = (l.p1_mm - l.p0_mm).normalized();
        l.confidence = 0.9f;
        l.support = 60;
        (void)targets.lines.push(l);
        timer.record("stem", 1);
        return {};
    }
};

// A replay whose camera can be unplugged: grab() then fails as a live source does.
class UnpluggableSource final : public CameraSource {
public:
    explicit UnpluggableSource(CameraSource& inner) : inner_(inner) {}
    const char* description() const noexcept override { return "unpluggable"; }
    Expected<CameraFormat> configure(Arena& arena) noexcept override { return inner_.configure(arena); }
    GrabResult grab(RgbdFrame& frame, int timeout_ms) noexcept override {
        if (!unplugged) return inner_.grab(frame, timeout_ms);
        frame.status = FrameStatus::kError;
        return GrabResult::failed(Error::make(ErrorCode::kDevice, "v4l2: camera lost, reconnecting in 100 ms"));
    }
    bool unplugged = false;

private:
    CameraSource& inner_;
};

class LoopControlTest : public ::testing::Test {
protected:
    void SetUp() override {
        spec_.frames = 6;
        test::writeReplayFixture(dir_.path(), spec_);
        options_.link = &link_;
        options_.gpio = &gpio_;
        options_.dropWhenFull = false;
        options_.ringSlots = 8;  // every frame of the replay fits
        options_.heartbeat_ms = 0;
    }
    void TearDown() override {
        if (consoleFd_ >= 0) ::close(consoleFd_);
    }
    void start(std::vector<Profile*> profiles = {}) {
        if (profiles.empty()) profiles = {&inspect_};
        ReplayOptions ro;
        ro.maxPngBytes = 1u << 20;
        auto s = ReplaySource::open(dir_.path(), ro);
        ASSERT_TRUE(s) << s.error().message();
        source_ = std::move(*s);
        unpluggable_ = std::make_unique<UnpluggableSource>(*source_);
        consoleFd_ = ::open(dir_.file("console.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        options_.consoleFd = consoleFd_;
        loop_ = std::make_unique<FrameLoop>();
        ASSERT_TRUE(test::configureLoop(*loop_, config_, options_, *unpluggable_, profiles, arena_));
    }
    void captureAll() {
        while (loop_->captureStep(1000) == CaptureStep::kHandedOver) {
        }
    }
    int processAll() {
        int n = 0;
        while (loop_->processStep()) ++n;
        return n;
    }
    std::string console() { return test::readFile(dir_.file("console.txt")); }

    test::TempDir dir_;
    test::ReplayFixtureSpec spec_;
    Config config_;
    FrameLoopOptions options_;
    InspectProfile inspect_;
    test::FakeLink link_;
    FakeGpioLines gpio_;
    std::unique_ptr<ReplaySource> source_;
    std::unique_ptr<UnpluggableSource> unpluggable_;
    std::unique_ptr<FrameLoop> loop_;
    std::unique_ptr<Arena> arena_;
    int consoleFd_ = -1;
};

TEST_F(LoopControlTest, EveryCommandIsAnsweredWithItsToken) {
    start();
    link_.command(PL_CMD_PING, 0, 0x1234);
    loop_->serviceControl();
    EXPECT_EQ(link_.lastAck().command, PL_CMD_PING);
    EXPECT_EQ(link_.lastAck().result, PL_ACK_OK);
    EXPECT_EQ(link_.lastAck().token, 0x1234);

    link_.command(PL_CMD_PAUSE, 0, 1);
    loop_->serviceControl();
    EXPECT_TRUE(loop_->paused());
    EXPECT_EQ(link_.lastAck().result, PL_ACK_OK);
    link_.command(PL_CMD_RESUME, 0, 2);
    loop_->serviceControl();
    EXPECT_FALSE(loop_->paused());
    EXPECT_EQ(link_.lastAck().token, 2);

    // A trigger in free-run mode is not acted on: refused, with its token.
    link_.command(PL_CMD_TRIGGER, 0, 3);
    loop_->serviceControl();
    EXPECT_EQ(link_.lastAck().result, PL_ACK_REFUSED);
    EXPECT_EQ(link_.lastAck().token, 3);

    // Unknown codes and bad arguments are refused by the intake before the loop sees them.
    link_.command(0x7E, 0, 4);
    loop_->serviceControl();
    EXPECT_EQ(link_.lastAck().result, PL_ACK_UNKNOWN_COMMAND);
    EXPECT_EQ(link_.lastAck().token, 4);
    link_.command(PL_CMD_PAUSE, 9, 5);
    loop_->serviceControl();
    EXPECT_EQ(link_.lastAck().result, PL_ACK_BAD_ARGUMENT);
    EXPECT_FALSE(loop_->paused());

    EXPECT_EQ(loop_->controlCounts().commands, 3u);  // ping, pause, resume
    EXPECT_EQ(loop_->controlCounts().refused, 1u);   // the free-run trigger
    EXPECT_EQ(loop_->controlCounts().badCommands, 2u);  // the unknown code, the bad argument
    EXPECT_NE(loop_->faultBits() & PL_FAULT_BIT(PL_FAULT_BAD_COMMAND), 0u);
    EXPECT_EQ(link_.ofType(PL_MSG_ACK).size(), 6u);
}

TEST_F(LoopControlTest, SelectProfileSwitchesBetweenConfiguredProfiles) {
    OneFruitProfile fruit;
    start({&inspect_, &fruit});
    EXPECT_STREQ(loop_->activeProfile().name(), "inspect");
    link_.command(PL_CMD_SELECT_PROFILE, PL_PROFILE_CITRUS_FRUIT, 10);
    loop_->serviceControl();
    EXPECT_EQ(link_.lastAck().result, PL_ACK_OK);
    EXPECT_STREQ(loop_->activeProfile().name(), "citrus_fruit");
    EXPECT_EQ(loop_->heartbeat().profile, PL_PROFILE_CITRUS_FRUIT);
    // A protocol profile this pickline did not configure: a bad argument, the profile stays.
    link_.command(PL_CMD_SELECT_PROFILE, PL_PROFILE_LITCHI_BRANCH, 11);
    loop_->serviceControl();
    EXPECT_EQ(link_.lastAck().result, PL_ACK_BAD_ARGUMENT);
    EXPECT_STREQ(loop_->activeProfile().name(), "citrus_fruit");
    captureAll();
    ASSERT_GT(processAll(), 0);
    const auto frames = link_.ofType(PL_MSG_FRAME);
    ASSERT_FALSE(frames.empty());
    EXPECT_EQ(frames.back().u.frame.profile, PL_PROFILE_CITRUS_FRUIT);
    EXPECT_EQ(frames.back().u.frame.fruit_count, 1);
}

TEST_F(LoopControlTest, CommandTriggerTakesOneFramePerTrigger) {
    options_.trigger = TriggerKind::kCommand;
    start();
    captureAll();
    loop_->serviceControl();
    EXPECT_EQ(processAll(), 0);  // no trigger yet: the replay frames wait in the ring
    EXPECT_EQ(loop_->waiting(), 6u);
    link_.command(PL_CMD_TRIGGER, 0, 1);
    link_.command(PL_CMD_TRIGGER, 0, 2);
    loop_->serviceControl();
    EXPECT_EQ(link_.lastAck().result, PL_ACK_OK);
    EXPECT_EQ(processAll(), 2);
    EXPECT_EQ(loop_->counts().processed, 2u);
    EXPECT_EQ(loop_->waiting(), 4u);
    // Paused, a trigger is refused and nothing is processed.
    link_.command(PL_CMD_PAUSE, 0, 3);
    link_.command(PL_CMD_TRIGGER, 0, 4);
    loop_->serviceControl();
    EXPECT_EQ(link_.lastAck().result, PL_ACK_REFUSED);
    EXPECT_EQ(processAll(), 0);
    // More triggers than the loop keeps are answered BUSY.
    link_.command(PL_CMD_RESUME, 0, 5);
    for (std::uint16_t t = 0; t < 9; ++t) link_.command(PL_CMD_TRIGGER, 0, static_cast<std::uint16_t>(100 + t));
    loop_->serviceControl();
    EXPECT_EQ(link_.lastAck().result, PL_ACK_BUSY);
    EXPECT_EQ(link_.lastAck().token, 108);
    EXPECT_EQ(processAll(), 4);  // the frames left
    loop_->abandonWaiting();
    EXPECT_EQ(loop_->counts().skipped, 0u);
}

// The survey half of the two-stage protocol: SURVEY selects bunch_survey, takes the next frame and
// answers with its ACK, then FRAME and BUNCH messages (picking order) naming the survey, each
// bunch with its viewpoint in the camera and the robot frame and its PCA box.
TEST_F(LoopControlTest, SurveyAnswersWithTheBunchListInRobotFrame) {
    TwoBunchSurveyProfile survey;
    options_.trigger = TriggerKind::kCommand;
    start({&inspect_, &survey});
    captureAll();
    EXPECT_STREQ(loop_->activeProfile().name(), "inspect");
    link_.command(PL_CMD_SURVEY, 0, 0x5151);
    loop_->serviceControl();
    EXPECT_EQ(link_.lastAck().command, PL_CMD_SURVEY);
    EXPECT_EQ(link_.lastAck().result, PL_ACK_OK);
    EXPECT_EQ(link_.lastAck().token, 0x5151);
    EXPECT_STREQ(loop_->activeProfile().name(), "bunch_survey");
    EXPECT_EQ(processAll(), 1);  // the one frame the survey asked for
    // A plain trigger afterwards: the same profile, but no survey id.
    link_.command(PL_CMD_TRIGGER, 0, 2);
    link_.command(PL_CMD_SURVEY, 0, 3);
    loop_->serviceControl();
    EXPECT_EQ(processAll(), 2);

    const auto frames = link_.ofType(PL_MSG_FRAME);
    ASSERT_EQ(frames.size(), 3u);
    EXPECT_EQ(frames[0].u.frame.profile, PL_PROFILE_BUNCH_SURVEY);
    EXPECT_EQ(frames[0].u.frame.bunch_count, 2);
    EXPECT_EQ(frames[0].u.frame.survey_id, 1);
    EXPECT_EQ(frames[1].u.frame.survey_id, 0);
    EXPECT_EQ(frames[2].u.frame.survey_id, 2);
    const auto bunches = link_.ofType(PL_MSG_BUNCH);
    ASSERT_EQ(bunches.size(), 6u);  // two per frame, once each (both frames in one message)
    // The first survey's list follows its FRAME, in picking order.
    std::size_t frameAt = 0, firstBunchAt = 0;
    for (std::size_t i = 0; i < link_.sent.size(); ++i) {
        if (link_.sent[i].type == PL_MSG_FRAME && frameAt == 0) frameAt = i + 1;
        if (link_.sent[i].type == PL_MSG_BUNCH && firstBunchAt == 0) firstBunchAt = i + 1;
    }
    EXPECT_LT(frameAt, firstBunchAt);
    for (int k = 0; k < 2; ++k) {
        const pl_bunch& b = bunches[static_cast<std::size_t>(k)].u.bunch;
        EXPECT_EQ(b.survey_id, 1);
        EXPECT_EQ(b.frame_id, frames[0].u.frame.frame_id);
        EXPECT_EQ(b.index, k);
        EXPECT_EQ(b.order, k);
        EXPECT_EQ(b.fruit_count, 12 - 4 * k);
        EXPECT_EQ(b.ref, PL_REF_CAMERA);
        EXPECT_EQ(b.flags, 0);
        // Camera (x, y, z) = (-20 + 200k, -50, 1000) mm; robot = (50, 230 + 200k, 1400) mm.
        EXPECT_EQ(b.approach.x, -200 + 2000 * k);
        EXPECT_EQ(b.approach.y, -500);
        EXPECT_EQ(b.approach.z, 10000);
        EXPECT_EQ(b.approach_base.x, 500);
        EXPECT_EQ(b.approach_base.y, 2300 + 2000 * k);
        EXPECT_EQ(b.approach_base.z, 14000);
        EXPECT_EQ(b.obb_half.x, 600);
        EXPECT_EQ(b.obb_axis0.x, 10000);
        EXPECT_EQ(b.obb_axis1.y, 10000);
    }
    EXPECT_EQ(bunches[2].u.bunch.survey_id, 0);
    EXPECT_EQ(bunches[4].u.bunch.survey_id, 2);
    // A pause forgets the pending survey with the triggers.
    link_.command(PL_CMD_SURVEY, 0, 4);
    link_.command(PL_CMD_PAUSE, 0, 5);
    link_.command(PL_CMD_RESUME, 0, 6);
    link_.command(PL_CMD_TRIGGER, 0, 7);
    loop_->serviceControl();
    EXPECT_EQ(processAll(), 1);
    EXPECT_EQ(link_.ofType(PL_MSG_FRAME).back().u.frame.survey_id, 0);
}

TEST_F(LoopControlTest, SurveyWithoutTheSurveyProfileIsRefused) {
    OneFruitProfile fruit;
    options_.trigger = TriggerKind::kCommand;
    start({&inspect_, &fruit});
    captureAll();
    link_.command(PL_CMD_SURVEY, 0, 0x77);
    loop_->serviceControl();
    EXPECT_EQ(link_.lastAck().command, PL_CMD_SURVEY);
    EXPECT_EQ(link_.lastAck().result, PL_ACK_REFUSED);
    EXPECT_EQ(link_.lastAck().token, 0x77);
    EXPECT_STREQ(loop_->activeProfile().name(), "inspect");
    EXPECT_EQ(processAll(), 0);  // no frame taken
    EXPECT_NE(loop_->faultBits() & PL_FAULT_BIT(PL_FAULT_BAD_COMMAND), 0u);
    const auto faults = link_.ofType(PL_MSG_FAULT);
    ASSERT_FALSE(faults.empty());
    EXPECT_EQ(faults.back().u.fault.code, PL_FAULT_BAD_COMMAND);
    EXPECT_EQ(faults.back().u.fault.detail, PL_CMD_SURVEY);
}

// The close half: CLOSE_SHOT names a bunch of the last survey by (survey id, index); stem_close
// takes the next frame, and FRAME names the survey and the bunch before the line.
TEST_F(LoopControlTest, CloseShotAnswersWithTheLineOfTheNamedBunch) {
    TwoBunchSurveyProfile survey;
    OneLineStemProfile stem;
    options_.trigger = TriggerKind::kCommand;
    start({&inspect_, &survey, &stem});
    captureAll();
    link_.command(PL_CMD_SURVEY, 0, 1);
    loop_->serviceControl();
    ASSERT_EQ(processAll(), 1);
    link_.sent.clear();
    link_.command(PL_CMD_CLOSE_SHOT, 1, 0x0C05, 1);  // bunch 1 (the second in picking order) of survey 1
    loop_->serviceControl();
    EXPECT_EQ(link_.lastAck().command, PL_CMD_CLOSE_SHOT);
    EXPECT_EQ(link_.lastAck().result, PL_ACK_OK);
    EXPECT_EQ(link_.lastAck().token, 0x0C05);
    {
        test::AllocationGuard guard;
        EXPECT_EQ(processAll(), 1);
        EXPECT_EQ(guard.total(), 0u);
    }
    EXPECT_STREQ(loop_->activeProfile().name(), "stem_close");
    ASSERT_GE(link_.sent.size(), 3u);
    EXPECT_EQ(link_.sent[0].type, PL_MSG_ACK);
    ASSERT_EQ(link_.sent[1].type, PL_MSG_FRAME);
    const pl_frame& f = link_.sent[1].u.frame;
    EXPECT_EQ(f.profile, PL_PROFILE_STEM_CLOSE);
    EXPECT_EQ(f.survey_id, 1);
    EXPECT_EQ(f.bunch_index, 1);
    EXPECT_EQ(f.line_count, 1);
    EXPECT_EQ(f.bunch_count, 0);
    ASSERT_EQ(link_.sent[2].type, PL_MSG_LINE);
    EXPECT_EQ(link_.sent[2].u.line.frame_id, f.frame_id);
    EXPECT_EQ(link_.sent[2].u.line.pick.y, -200);  // the top end, 0.1 mm
    EXPECT_EQ(link_.sent[2].u.line.pick.z, 1280);
    // Both bunches of that survey may be asked for, in any order and again.
    link_.command(PL_CMD_CLOSE_SHOT, 0, 2, 1);
    link_.command(PL_CMD_CLOSE_SHOT, 1, 3, 1);
    loop_->serviceControl();
    EXPECT_EQ(processAll(), 2);
    const auto frames = link_.ofType(PL_MSG_FRAME);
    ASSERT_EQ(frames.size(), 3u);
    EXPECT_EQ(frames[1].u.frame.bunch_index, 0);
    EXPECT_EQ(frames[2].u.frame.bunch_index, 1);
    // A plain trigger after it: stem_close stays selected, the frame names no survey.
    link_.command(PL_CMD_TRIGGER, 0, 4);
    loop_->serviceControl();
    EXPECT_EQ(processAll(), 1);
    EXPECT_EQ(link_.ofType(PL_MSG_FRAME).back().u.frame.survey_id, 0);
    EXPECT_EQ(link_.ofType(PL_MSG_FRAME).back().u.frame.bunch_index, 0);
    EXPECT_EQ(loop_->faultBits(), 0u);
}

// A bunch the last survey did not send is refused at once with a fault that names the survey
// asked for; the next close shot accepted clears it.
TEST_F(LoopControlTest, CloseShotOfAnUnknownBunchIsAFaultNotAWait) {
    TwoBunchSurveyProfile survey;
    OneLineStemProfile stem;
    options_.trigger = TriggerKind::kCommand;
    start({&inspect_, &survey, &stem});
    captureAll();
    const auto expectRefused = [&](std::uint8_t index, std::uint16_t surveyId) {
        link_.sent.clear();
        link_.command(PL_CMD_CLOSE_SHOT, index, 0x99, surveyId);
        loop_->serviceControl();
        EXPECT_EQ(link_.lastAck().result, PL_ACK_BAD_ARGUMENT) << int{index} << " of " << surveyId;
        const auto faults = link_.ofType(PL_MSG_FAULT);
        ASSERT_EQ(faults.size(), 1u);
        EXPECT_EQ(faults[0].u.fault.code, PL_FAULT_UNKNOWN_BUNCH);
        EXPECT_EQ(faults[0].u.fault.active, 1);
        EXPECT_EQ(faults[0].u.fault.detail, surveyId);
        EXPECT_EQ(processAll(), 0);  // nothing waits for a frame
    };
    expectRefused(0, 1);  // no survey yet
    link_.command(PL_CMD_SURVEY, 0, 1);
    loop_->serviceControl();
    ASSERT_EQ(processAll(), 1);  // survey 1: two bunches
    expectRefused(2, 1);         // past its list
    expectRefused(0, 2);         // a survey that was never sent
    EXPECT_NE(loop_->faultBits() & PL_FAULT_BIT(PL_FAULT_UNKNOWN_BUNCH), 0u);
    EXPECT_NE(console().find("CLOSE_SHOT of bunch 0 of survey 2 refused: the last survey sent is 1 with 2 bunches"),
              std::string::npos)
        << console();
    link_.sent.clear();
    link_.command(PL_CMD_CLOSE_SHOT, 1, 5, 1);
    loop_->serviceControl();
    EXPECT_EQ(link_.lastAck().result, PL_ACK_OK);
    EXPECT_EQ(loop_->faultBits() & PL_FAULT_BIT(PL_FAULT_UNKNOWN_BUNCH), 0u);
    const auto cleared = link_.ofType(PL_MSG_FAULT);
    ASSERT_EQ(cleared.size(), 1u);
    EXPECT_EQ(cleared[0].u.fault.code, PL_FAULT_UNKNOWN_BUNCH);
    EXPECT_EQ(cleared[0].u.fault.active, 0);
    EXPECT_EQ(processAll(), 1);
    // A newer survey replaces the list: survey 1's bunches are unknown from then on.
    link_.command(PL_CMD_SURVEY, 0, 6);
    loop_->serviceControl();
    ASSERT_EQ(processAll(), 1);
    expectRefused(0, 1);
}

TEST_F(LoopControlTest, CloseShotWithoutTheStemProfileIsRefused) {
    TwoBunchSurveyProfile survey;
    options_.trigger = TriggerKind::kCommand;
    start({&inspect_, &survey});
    captureAll();
    link_.command(PL_CMD_SURVEY, 0, 1);
    loop_->serviceControl();
    ASSERT_EQ(processAll(), 1);
    link_.sent.clear();
    link_.command(PL_CMD_CLOSE_SHOT, 0, 0x31, 1);
    loop_->serviceControl();
    EXPECT_EQ(link_.lastAck().result, PL_ACK_REFUSED);
    const auto faults = link_.ofType(PL_MSG_FAULT);
    ASSERT_EQ(faults.size(), 1u);
    EXPECT_EQ(faults[0].u.fault.code, PL_FAULT_BAD_COMMAND);
    EXPECT_EQ(faults[0].u.fault.detail, PL_CMD_CLOSE_SHOT);
    EXPECT_EQ(processAll(), 0);
    EXPECT_STREQ(loop_->activeProfile().name(), "bunch_survey");
}

// A request the camera gives no frame for is not waited for forever: after
// link.request_timeout_ms it is dropped and FAULT request_timeout names the command; plain
// triggers keep waiting. The next request answered clears the fault.
TEST_F(LoopControlTest, RequestsWithoutAFrameTimeOut) {
    TwoBunchSurveyProfile survey;
    OneLineStemProfile stem;
    options_.trigger = TriggerKind::kCommand;
    options_.requestTimeout_ms = 40;
    start({&inspect_, &survey, &stem});
    ASSERT_EQ(loop_->captureStep(1000), CaptureStep::kHandedOver);
    link_.command(PL_CMD_SURVEY, 0, 1);
    loop_->serviceControl();
    ASSERT_EQ(processAll(), 1);  // survey 1, answered
    link_.sent.clear();
    link_.command(PL_CMD_CLOSE_SHOT, 0, 2, 1);  // no frame captured for it
    link_.command(PL_CMD_TRIGGER, 0, 3);
    loop_->serviceControl();
    EXPECT_EQ(processAll(), 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(60));
    loop_->serviceControl();
    auto faults = link_.ofType(PL_MSG_FAULT);
    ASSERT_EQ(faults.size(), 1u);
    EXPECT_EQ(faults[0].u.fault.code, PL_FAULT_REQUEST_TIMEOUT);
    EXPECT_EQ(faults[0].u.fault.active, 1);
    EXPECT_EQ(faults[0].u.fault.detail, PL_CMD_CLOSE_SHOT);
    EXPECT_NE(console().find("a CLOSE_SHOT got no frame in 40 ms; dropped"), std::string::npos) << console();
    // The close shot is gone; the plain trigger still takes the next frame.
    ASSERT_EQ(loop_->captureStep(1000), CaptureStep::kHandedOver);
    EXPECT_EQ(processAll(), 1);
    EXPECT_EQ(link_.ofType(PL_MSG_FRAME).back().u.frame.survey_id, 0);
    EXPECT_NE(loop_->faultBits() & PL_FAULT_BIT(PL_FAULT_REQUEST_TIMEOUT), 0u);
    link_.command(PL_CMD_CLOSE_SHOT, 1, 4, 1);
    loop_->serviceControl();
    ASSERT_EQ(loop_->captureStep(1000), CaptureStep::kHandedOver);
    EXPECT_EQ(processAll(), 1);
    EXPECT_EQ(link_.ofType(PL_MSG_FRAME).back().u.frame.bunch_index, 1);
    EXPECT_EQ(loop_->faultBits() & PL_FAULT_BIT(PL_FAULT_REQUEST_TIMEOUT), 0u);
    faults = link_.ofType(PL_MSG_FAULT);
    EXPECT_EQ(faults.back().u.fault.code, PL_FAULT_REQUEST_TIMEOUT);
    EXPECT_EQ(faults.back().u.fault.active, 0);
}

TEST_F(LoopControlTest, SurveyFollowsTheTriggerModeRules) {
    TwoBunchSurveyProfile survey;
    start({&inspect_, &survey});  // free_run: triggers are not the controller's
    link_.command(PL_CMD_SURVEY, 0, 9);
    loop_->serviceControl();
    EXPECT_EQ(link_.lastAck().result, PL_ACK_REFUSED);
    EXPECT_STREQ(loop_->activeProfile().name(), "inspect");
}

TEST_F(LoopControlTest, LiveTriggerSkipsFramesGrabbedBeforeIt) {
    options_.trigger = TriggerKind::kGpio;
    options_.dropWhenFull = true;  // a camera: frames grabbed before the trigger are stale
    start();
    ASSERT_EQ(loop_->captureStep(1000), CaptureStep::kHandedOver);
    ASSERT_EQ(loop_->captureStep(1000), CaptureStep::kHandedOver);
    loop_->serviceControl();
    EXPECT_FALSE(loop_->processStep());  // no trigger: stale frames go back to the capture
    EXPECT_EQ(loop_->counts().skipped, 2u);
    ASSERT_EQ(loop_->captureStep(1000), CaptureStep::kHandedOver);  // grabbed before the edge
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    gpio_.injectTrigger();
    loop_->serviceControl();
    EXPECT_TRUE(loop_->processStep());   // the stale one is skipped ...
    EXPECT_EQ(loop_->counts().processed, 0u);
    EXPECT_EQ(loop_->counts().skipped, 3u);
    ASSERT_EQ(loop_->captureStep(1000), CaptureStep::kHandedOver);
    EXPECT_TRUE(loop_->processStep());   // ... and the one after the edge is processed
    EXPECT_EQ(loop_->counts().processed, 1u);
    EXPECT_FALSE(loop_->processStep());  // one edge, one frame
}

TEST_F(LoopControlTest, ReadyAndFaultLinesFollowTheLoop) {
    test::writeTextFile(dir_.file("frames/000005.depth.png"), "garbage");
    start();
    loop_->serviceControl();
    EXPECT_TRUE(gpio_.ready());
    EXPECT_FALSE(gpio_.fault());
    captureAll();
    processAll();
    EXPECT_TRUE(gpio_.ready());
    EXPECT_TRUE(gpio_.fault());  // the last frame failed: a bad-frame fault is latched
    EXPECT_NE(loop_->faultBits() & PL_FAULT_BIT(PL_FAULT_BAD_FRAME), 0u);
    EXPECT_EQ(loop_->heartbeat().active_fault, PL_FAULT_BAD_FRAME);
    link_.command(PL_CMD_PAUSE, 0, 1);
    loop_->serviceControl();
    EXPECT_FALSE(gpio_.ready());
    EXPECT_EQ(loop_->heartbeat().state, PL_STATE_PAUSED);
    link_.command(PL_CMD_CLEAR_FAULTS, 0, 2);
    link_.command(PL_CMD_RESUME, 0, 3);
    loop_->serviceControl();
    EXPECT_FALSE(gpio_.fault());
    EXPECT_TRUE(gpio_.ready());
    EXPECT_EQ(loop_->faultBits(), 0u);
    // The clear is told to the controller: a FAULT with active = 0 for the code.
    const auto faults = link_.ofType(PL_MSG_FAULT);
    ASSERT_GE(faults.size(), 2u);
    EXPECT_EQ(faults.back().u.fault.code, PL_FAULT_BAD_FRAME);
    EXPECT_EQ(faults.back().u.fault.active, 0);
}

TEST_F(LoopControlTest, UnpluggedCameraIsAnErrorLevelFaultAndTheLoopGoesOn) {
    start();
    ASSERT_EQ(loop_->captureStep(1000), CaptureStep::kHandedOver);
    ASSERT_TRUE(loop_->processStep());
    unpluggable_->unplugged = true;
    ASSERT_EQ(loop_->captureStep(1000), CaptureStep::kHandedOver);  // an error frame, not the end
    ASSERT_TRUE(loop_->processStep());
    EXPECT_EQ(loop_->counts().errors, 1u);
    EXPECT_NE(loop_->faultBits() & PL_FAULT_BIT(PL_FAULT_CAMERA_LOST), 0u);
    EXPECT_EQ(loop_->heartbeat().state, PL_STATE_FAULT);
    EXPECT_EQ(loop_->heartbeat().active_fault, PL_FAULT_CAMERA_LOST);
    const auto faults = link_.ofType(PL_MSG_FAULT);
    ASSERT_EQ(faults.size(), 1u);
    EXPECT_EQ(faults[0].u.fault.code, PL_FAULT_CAMERA_LOST);
    EXPECT_EQ(faults[0].u.fault.severity, 2);
    EXPECT_TRUE(gpio_.fault());
    unpluggable_->unplugged = false;  // back: frames are processed again
    ASSERT_EQ(loop_->captureStep(1000), CaptureStep::kHandedOver);
    ASSERT_TRUE(loop_->processStep());
    EXPECT_EQ(loop_->counts().processed, 3u);
    EXPECT_EQ(loop_->counts().errors, 1u);
}

TEST_F(LoopControlTest, HeartbeatCarriesTheCounts) {
    options_.heartbeat_ms = 1;
    start();
    captureAll();
    processAll();
    loop_->serviceControl();
    std::this_thread::sleep_for(std::chrono::milliseconds(3));
    loop_->serviceControl();
    const auto beats = link_.ofType(PL_MSG_HEARTBEAT);
    ASSERT_GE(beats.size(), 2u);
    const pl_heartbeat& h = beats.back().u.heartbeat;
    EXPECT_EQ(h.state, PL_STATE_RUNNING);
    EXPECT_EQ(h.profile, PL_PROFILE_INSPECT);
    EXPECT_EQ(h.frames_captured, 6u);
    EXPECT_EQ(h.frames_processed, 6u);
    EXPECT_EQ(h.frame_errors, 0u);
    EXPECT_EQ(h.frames_dropped, 0u);
    EXPECT_GT(h.uptime_ms + 1, 0u);
    EXPECT_EQ(loop_->controlCounts().heartbeats, beats.size());
}

TEST_F(LoopControlTest, TargetsGoInTheCameraAndTheBaseFrame) {
    RigidTransform baseFromCamera;
    baseFromCamera.rotation = Eigen::Matrix3d::Identity();
    baseFromCamera.translation_mm = Eigen::Vector3d(0.0, 500.0, 1000.0);
    options_.baseFromCamera = &baseFromCamera;
    OneFruitProfile fruit;
    start({&fruit});
    ASSERT_EQ(loop_->captureStep(1000), CaptureStep::kHandedOver);
    ASSERT_TRUE(loop_->processStep());
    const auto fruits = link_.ofType(PL_MSG_FRUIT);
    ASSERT_EQ(fruits.size(), 2u);
    EXPECT_EQ(fruits[0].u.fruit.ref & 0x7F, PL_REF_CAMERA);
    EXPECT_EQ(fruits[0].u.fruit.centre.z, 8000);  // 0.1 mm
    EXPECT_EQ(fruits[1].u.fruit.ref & 0x7F, PL_REF_BASE);
    EXPECT_EQ(fruits[1].u.fruit.centre.x, 1000);
    EXPECT_EQ(fruits[1].u.fruit.centre.y, 4800);
    EXPECT_EQ(fruits[1].u.fruit.centre.z, 18000);
}

TEST_F(LoopControlTest, BrokenControllerFramesRaiseABadCommandFault) {
    start();
    link_.garbage = 3;
    loop_->serviceControl();
    EXPECT_EQ(loop_->controlCounts().badCommands, 3u);
    EXPECT_NE(loop_->faultBits() & PL_FAULT_BIT(PL_FAULT_BAD_COMMAND), 0u);
    // The intake answers once per poll, however many frames were broken.
    const auto faults = link_.ofType(PL_MSG_FAULT);
    ASSERT_EQ(faults.size(), 1u);
    EXPECT_EQ(faults[0].u.fault.code, PL_FAULT_BAD_COMMAND);
    EXPECT_EQ(faults[0].u.fault.count, 3u);
    EXPECT_TRUE(gpio_.fault());
}

TEST_F(LoopControlTest, LinkWriteFailuresAreFaultsAndTheLoopGoesOn) {
    start();
    link_.failSends = true;
    captureAll();
    EXPECT_EQ(processAll(), 6);  // every frame processed although nothing could be sent
    loop_->serviceControl();
    EXPECT_EQ(loop_->counts().processed, 6u);
    EXPECT_GE(loop_->controlCounts().linkFailures, 6u);
    EXPECT_EQ(loop_->controlCounts().linkOutages, 1u);
    EXPECT_NE(loop_->faultBits() & PL_FAULT_BIT(PL_FAULT_LINK_WRITE), 0u);
    EXPECT_TRUE(gpio_.fault());
    EXPECT_NE(console().find("pickline: link fake: "), std::string::npos) << console();
    EXPECT_NE(console().find("fake link: write failed"), std::string::npos) << console();
    // The link comes back: after the retry wait the controller hears what it missed.
    link_.failSends = false;
    std::this_thread::sleep_for(std::chrono::milliseconds(120));
    link_.command(PL_CMD_PING, 0, 77);
    loop_->serviceControl();
    const auto faults = link_.ofType(PL_MSG_FAULT);
    ASSERT_FALSE(faults.empty());
    EXPECT_EQ(faults.front().u.fault.code, PL_FAULT_LINK_WRITE);
    EXPECT_GE(faults.front().u.fault.detail, 6u);
    EXPECT_EQ(link_.lastAck().token, 77);
    EXPECT_NE(console().find("pickline: link fake is back"), std::string::npos) << console();
}

TEST_F(LoopControlTest, ServingTheControllerAllocatesNothing) {
    options_.heartbeat_ms = 1;
    options_.trigger = TriggerKind::kCommand;
    start();
    captureAll();
    test::AllocationGuard guard;
    for (int i = 0; i < 6; ++i) {
        link_.command(PL_CMD_TRIGGER, 0, static_cast<std::uint16_t>(i));
        link_.command(PL_CMD_PING, 0, 0);
        link_.command(0x55, 0, 0);
        loop_->serviceControl();
        processAll();
    }
    EXPECT_EQ(guard.total(), 0u);
    EXPECT_EQ(loop_->counts().processed, 6u);
}

TEST_F(LoopControlTest, SurveysAndTheirBunchListsAllocateNothing) {
    TwoBunchSurveyProfile survey;
    options_.trigger = TriggerKind::kCommand;
    start({&inspect_, &survey});
    captureAll();
    link_.sent.clear();
    test::AllocationGuard guard;
    for (int i = 0; i < 6; ++i) {
        link_.command(PL_CMD_SURVEY, 0, static_cast<std::uint16_t>(i));
        loop_->serviceControl();
        processAll();
    }
    EXPECT_EQ(guard.total(), 0u);
    EXPECT_EQ(loop_->counts().processed, 6u);
    EXPECT_EQ(link_.ofType(PL_MSG_BUNCH).size(), 12u);
    EXPECT_EQ(link_.ofType(PL_MSG_BUNCH).back().u.bunch.survey_id, 6);
}

// Every command the wire can carry (each code 0..255 with each argument 0..255) reaches the loop
// through the intake: each is answered with its token, only the known commands with a valid
// argument are acted on (SURVEY and CLOSE_SHOT are refused here: no bunch_survey or stem_close
// profile), and none of them opens a file, allocates or leaves the loop in a state the protocol
// does not name. (A command is code, argument, token and survey id; no command can name a path,
// and the loop reads no file after start-up.)
TEST_F(LoopControlTest, NoCommandOfTheWholeCommandSpaceOpensAFileOrAllocates) {
    OneFruitProfile fruit;
    options_.trigger = TriggerKind::kCommand;
    start({&inspect_, &fruit});
    const auto openFiles = [] {
        std::size_t n = 0;
        for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator("/proc/self/fd")) ++n;
        return n;
    };
    const std::size_t filesBefore = openFiles();
    link_.sent.clear();
    std::size_t asked = 0;
    std::size_t answered = 0;
    std::size_t ok = 0;
    {
        test::AllocationGuard guard;
        for (int code = 0; code < 256; ++code) {
            for (int arg = 0; arg < 256; arg += 4) {
                // Four per poll: the intake answers at most four refusals per poll.
                for (int k = 0; k < 4; ++k) {
                    link_.command(static_cast<std::uint8_t>(code), static_cast<std::uint8_t>(arg + k),
                                  static_cast<std::uint16_t>(code * 256 + arg + k));
                }
                asked += 4;
                loop_->serviceControl();
                for (const pl_message& m : link_.sent) {
                    if (m.type != PL_MSG_ACK) continue;
                    ++answered;
                    ok += m.u.ack.result == PL_ACK_OK;
                    EXPECT_EQ(m.u.ack.token >> 8, code);
                }
                link_.sent.clear();
                link_.command(PL_CMD_RESUME, 0, 0);  // undo a PAUSE, so later triggers are taken
                loop_->serviceControl();
                link_.sent.clear();
            }
        }
        EXPECT_EQ(guard.total(), 0u);
    }
    EXPECT_EQ(openFiles(), filesBefore);
    EXPECT_EQ(answered, asked);
    // Acted on: TRIGGER, PAUSE, RESUME, CLEAR_FAULTS and PING with argument 0, and SELECT_PROFILE
    // of the two configured profiles (the other protocol profiles are refused by the loop).
    EXPECT_EQ(ok, 5u + 2u);
    EXPECT_FALSE(loop_->paused());
    const char* active = loop_->activeProfile().name();
    EXPECT_TRUE(std::string(active) == "inspect" || std::string(active) == "citrus_fruit") << active;
    EXPECT_EQ(loop_->controlCounts().badCommands + loop_->controlCounts().refused + loop_->controlCounts().commands,
              asked + 256 * 64);  // the RESUMEs too
}

}  // namespace
}  // namespace pickline
