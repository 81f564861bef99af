// Runs the built `pickline` on replay folders and checks exit codes, targets and profile files.
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "firmware/protocol/pickline_protocol.h"
#include "tests/drivers/replay/replay_fixture.hpp"
#include "tests/support/files.hpp"
#include "tests/support/notify_socket.hpp"

namespace pickline {
namespace {

using Json = nlohmann::json;

struct RunResult {
    int exitCode = -1;
    std::string out;
    std::string err;
};

// The emulator prefix of a cross build ("qemu-aarch64|-L|/usr/aarch64-linux-gnu"), then pickline.
std::vector<std::string> commandPrefix() {
    std::vector<std::string> argv;
    std::stringstream emulator(PICKLINE_EMULATOR);
    for (std::string part; std::getline(emulator, part, '|');) {
        if (!part.empty()) argv.push_back(part);
    }
    argv.push_back(PICKLINE_EXECUTABLE);
    return argv;
}

class PicklineRunTest : public ::testing::Test {
protected:
    void SetUp() override {
        // qemu-user's fork emulation was seen to hang the child before exec on a loaded host;
        // the cross build runs every unit test, and these run on the host and sanitizer builds.
        if (std::strlen(PICKLINE_EMULATOR) != 0 && std::getenv("PICKLINE_RUN_UNDER_EMULATOR") == nullptr) {
            GTEST_SKIP() << "end-to-end runs need fork+exec; set PICKLINE_RUN_UNDER_EMULATOR=1 to try under "
                         << PICKLINE_EMULATOR;
        }
        replay_ = dir_.file("scene");
        config_ = dir_.file("pickline.toml");
        test::writeTextFile(config_, "[pipeline]\nprofile = \"inspect\"\nsegmenter = \"truth\"\n");
    }
    void writeScene() { test::writeReplayFixture(replay_, spec_); }

    // Starts pickline with `args`; stdout and stderr go to files in the test folder.
    pid_t start(const std::vector<std::string>& args) {
        std::vector<std::string> all = commandPrefix();
        all.insert(all.end(), args.begin(), args.end());
        const std::string outPath = dir_.file("stdout.txt");
        const std::string errPath = dir_.file("stderr.txt");
        const pid_t pid = ::fork();
        if (pid == 0) {
            std::FILE* o = std::freopen(outPath.c_str(), "w", stdout);
            std::FILE* e = std::freopen(errPath.c_str(), "w", stderr);
            if (o == nullptr || e == nullptr) ::_exit(127);
            std::vector<char*> argv;
            for (std::string& a : all) argv.push_back(a.data());
            argv.push_back(nullptr);
            ::execvp(argv[0], argv.data());
            ::_exit(127);
        }
        return pid;
    }
    RunResult finish(pid_t pid) {
        RunResult r;
        int status = 0;
        if (::waitpid(pid, &status, 0) == pid && WIFEXITED(status)) r.exitCode = WEXITSTATUS(status);
        r.out = test::readFile(dir_.file("stdout.txt"));
        r.err = test::readFile(dir_.file("stderr.txt"));
        return r;
    }
    RunResult run(const std::vector<std::string>& args) { return finish(start(args)); }

    std::vector<Json> targets(const std::string& path) {
        std::vector<Json> lines;
        std::istringstream in(test::readFile(path));
        for (std::string l; std::getline(in, l);) {
            Json j = Json::parse(l, nullptr, false);
            EXPECT_FALSE(j.is_discarded()) << l;
            lines.push_back(j);
        }
        return lines;
    }
    std::string framePath(int f, const char* kind) {
        char name[64];
        std::snprintf(name, sizeof name, "/frames/%06d.%s.png", f, kind);
        return replay_ + name;
    }

    test::TempDir dir_;
    test::ReplayFixtureSpec spec_;
    std::string replay_;
    std::string config_;
};

TEST_F(PicklineRunTest, GoodSceneGivesOneOkLinePerFrameAndAProfile) {
    spec_.frames = 6;
    writeScene();
    const std::string t = dir_.file("targets.jsonl");
    const std::string p = dir_.file("profile.json");
    const RunResult r = run({"--config", config_, "--replay", replay_, "--targets-out", t, "--profile-out", p});
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("arena: "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("in one allocation"), std::string::npos);
    EXPECT_NE(r.out.find("profile inspect, segmenter truth"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("source: replay " + replay_), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("frame 5 ok: depth valid"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("6 frames captured, 6 processed, 0 errors, 0 dropped"), std::string::npos) << r.out;
    const auto lines = targets(t);
    ASSERT_EQ(lines.size(), 6u);
    for (std::size_t f = 0; f < lines.size(); ++f) {
        const Json& j = lines[f];
        EXPECT_EQ(j["frame"], f);
        EXPECT_EQ(j["t_us"], static_cast<std::int64_t>(f) * spec_.period_us);
        EXPECT_EQ(j["profile"], "inspect");
        EXPECT_EQ(j["status"], "ok");
        // inspect produces no targets: those keys are omitted (REPLAY-FORMAT.md).
        EXPECT_EQ(j.size(), 5u) << j.dump();
        ASSERT_TRUE(j["stage_us"].is_object());
        for (const char* stage : {"capture", "depth_stats", "label_histogram", "total"}) {
            EXPECT_TRUE(j["stage_us"].contains(stage)) << stage;
        }
    }
    const Json prof = Json::parse(test::readFile(p), nullptr, false);
    ASSERT_FALSE(prof.is_discarded());
    EXPECT_EQ(prof["frames"]["captured"], 6);
    EXPECT_EQ(prof["frames"]["processed"], 6);
    EXPECT_EQ(prof["frames"]["errors"], 0);
    EXPECT_EQ(prof["frames"]["dropped"], 0);
    for (const char* stage : {"capture", "depth_stats", "total"}) {
        const Json& s = prof["stages"][stage];
        EXPECT_EQ(s["count"], 6) << stage;
        EXPECT_LE(s["min_us"].get<int>(), s["median_us"].get<int>());
        EXPECT_LE(s["median_us"].get<int>(), s["p99_us"].get<int>());
        EXPECT_LE(s["p99_us"].get<int>(), s["max_us"].get<int>());
    }
}

TEST_F(PicklineRunTest, CorruptFrameInTheMiddleIsAnErrorLineAndTheRestAreOk) {
    spec_.frames = 7;
    writeScene();
    const std::string colour = test::readFile(framePath(3, "colour"));
    test::writeTextFile(framePath(3, "colour"), colour.substr(0, colour.size() - 30));  // truncated
    const std::string t = dir_.file("targets.jsonl");
    const std::string p = dir_.file("profile.json");
    const RunResult r = run({"--config", config_, "--replay", replay_, "--targets-out", t, "--profile-out", p});
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
    const auto lines = targets(t);
    ASSERT_EQ(lines.size(), 7u);
    for (std::size_t f = 0; f < lines.size(); ++f) {
        EXPECT_EQ(lines[f]["frame"], f);
        if (f == 3) {
            EXPECT_EQ(lines[f]["status"], "error");
            const std::string e = lines[f]["error"];
            EXPECT_EQ(e.rfind("frame 3: ", 0), 0u) << e;
            EXPECT_NE(e.find("000003.colour.png"), std::string::npos) << e;
            EXPECT_EQ(lines[f]["t_us"], 3 * spec_.period_us);
        } else {
            EXPECT_EQ(lines[f]["status"], "ok") << lines[f].dump();
        }
    }
    EXPECT_NE(r.out.find("frame 3 error: frame 3: "), std::string::npos) << r.out;
    const Json prof = Json::parse(test::readFile(p), nullptr, false);
    EXPECT_EQ(prof["frames"]["errors"], 1);
    EXPECT_EQ(prof["frames"]["processed"], 7);
}

TEST_F(PicklineRunTest, LibcameraWithNoCameraSaysSoAndFails) {
    if (std::filesystem::exists("/dev/media0")) GTEST_SKIP() << "a media controller exists here";
    test::writeTextFile(config_, "[camera]\nsource = \"libcamera\"\n[pipeline]\nprofile = \"inspect\"\n"
                                 "segmenter = \"gmm\"\n");
    const RunResult r = run({"--config", config_});
    EXPECT_NE(r.exitCode, 0) << r.out << r.err;
#if PICKLINE_HAVE_LIBCAMERA
    EXPECT_NE(r.err.find("libcamera: no camera found"), std::string::npos) << r.err;
#else
    EXPECT_NE(r.err.find("built without libcamera"), std::string::npos) << r.err;
#endif
}

TEST_F(PicklineRunTest, V4l2WithoutItsCalibrationFailsNamingTheKey) {
    test::writeTextFile(config_, "[camera]\nsource = \"v4l2\"\ncalibration_file = \"" + dir_.file("none.json") +
                                     "\"\n[pipeline]\nprofile = \"inspect\"\nsegmenter = \"gmm\"\n");
    const RunResult r = run({"--config", config_});
    EXPECT_NE(r.exitCode, 0) << r.out << r.err;
    EXPECT_NE(r.err.find("camera.calibration_file: "), std::string::npos) << r.err;
}

// The controller's end of a serial link over a pseudo-terminal: commands out, messages in.
struct PtyController {
    int master = -1;
    int slave = -1;
    std::string slaveName;
    pl_serial_decoder decoder{};
    std::vector<pl_message> received;
    std::uint8_t seq = 0;

    PtyController() {
        char name[256];
        if (::openpty(&master, &slave, name, nullptr, nullptr) == 0) slaveName = name;
        pl_serial_decoder_init(&decoder);
    }
    ~PtyController() {
        if (master >= 0) ::close(master);
        if (slave >= 0) ::close(slave);
    }
    void command(std::uint8_t code, std::uint16_t token, std::uint8_t arg = 0, std::uint16_t survey = 0) {
        pl_message m{};
        m.type = PL_MSG_COMMAND;
        m.u.command = {code, arg, token, survey};
        std::uint8_t frame[PL_SERIAL_MAX_FRAME];
        const int n = pl_serial_encode(&m, seq++, frame, sizeof frame);
        ASSERT_GT(n, 0);
        ASSERT_EQ(::write(master, frame, static_cast<std::size_t>(n)), n);
    }
    // Reads until `done` holds or `timeout_ms` passes.
    template <typename Done>
    bool readUntil(Done done, int timeout_ms) {
        for (int waited = 0; !done() && waited < timeout_ms; waited += 20) {
            pollfd p{master, POLLIN, 0};
            if (::poll(&p, 1, 20) <= 0) continue;
            std::uint8_t buf[512];
            const ssize_t n = ::read(master, buf, sizeof buf);
            for (ssize_t i = 0; i < n; ++i) {
                pl_message m{};
                std::uint8_t s = 0;
                if (pl_serial_decoder_push(&decoder, buf[i], &m, &s) == 1) received.push_back(m);
            }
        }
        return done();
    }
    std::size_t count(std::uint8_t type) const {
        std::size_t n = 0;
        for (const pl_message& m : received) n += m.type == type ? 1 : 0;
        return n;
    }
};

TEST_F(PicklineRunTest, CommandTriggerOverASerialLinkTakesOneFramePerTrigger) {
    spec_.frames = 4;
    writeScene();
    PtyController ctl;
    ASSERT_FALSE(ctl.slaveName.empty());
    test::writeTextFile(config_, "[pipeline]\nprofile = \"inspect\"\nsegmenter = \"truth\"\n"
                                 "[link]\nkind = \"serial\"\nserial_device = \"" + ctl.slaveName +
                                     "\"\nheartbeat_ms = 50\n[trigger]\nmode = \"command\"\n");
    const std::string t = dir_.file("targets.jsonl");
    const pid_t pid = start({"--config", config_, "--replay", replay_, "--targets-out", t});
    ASSERT_GT(pid, 0);
    // The first heartbeat says the line is open (and raw); then the controller asks for frames.
    ASSERT_TRUE(ctl.readUntil([&] { return ctl.count(PL_MSG_HEARTBEAT) > 0; }, 10000));
    ctl.command(PL_CMD_PING, 11);
    ctl.command(PL_CMD_TRIGGER, 12);
    ctl.command(PL_CMD_TRIGGER, 13);
    ctl.command(0x66, 14);  // unknown: answered, not acted on
    const bool got = ctl.readUntil([&] { return ctl.count(PL_MSG_FRAME) >= 2 && ctl.count(PL_MSG_ACK) >= 4; }, 10000);
    // No third trigger: no third frame, however long the controller listens.
    ctl.readUntil([] { return false; }, 300);
    ASSERT_EQ(::kill(pid, SIGTERM), 0);
    const RunResult r = finish(pid);
    ASSERT_TRUE(got) << r.out << r.err;
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
    EXPECT_EQ(ctl.count(PL_MSG_FRAME), 2u);
    std::vector<pl_ack> acks;
    for (const pl_message& m : ctl.received) {
        if (m.type == PL_MSG_ACK) acks.push_back(m.u.ack);
    }
    ASSERT_EQ(acks.size(), 4u);
    EXPECT_EQ(acks[0].token, 11);
    EXPECT_EQ(acks[1].token, 12);
    EXPECT_EQ(acks[2].token, 13);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(acks[static_cast<std::size_t>(i)].result, PL_ACK_OK);
    EXPECT_EQ(acks[3].token, 14);
    EXPECT_EQ(acks[3].result, PL_ACK_UNKNOWN_COMMAND);
    EXPECT_EQ(targets(t).size(), 2u);
    EXPECT_NE(r.out.find("trigger command"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("4 frames captured, 2 processed"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("2 frames skipped"), std::string::npos) << r.out;
}

// The survey half of the two-stage protocol over a serial line: SURVEY switches to bunch_survey
// (the tiny seeded detector), takes one frame and answers with ACK, FRAME (survey id 1) and its
// bunches, each with the robot-frame viewpoint of [hand_eye] (300 mm up: z + 3000 in 0.1 mm).
TEST_F(PicklineRunTest, SurveyOverASerialLinkAnswersWithTheBunchList) {
    spec_.frames = 3;
    writeScene();
    PtyController ctl;
    ASSERT_FALSE(ctl.slaveName.empty());
    const std::string model = test::sourcePath("tests/data/detection/tiny_det.onnx");
    test::writeTextFile(config_, "[pipeline]\nprofile = \"inspect\"\nsegmenter = \"truth\"\n"
                                 "[link]\nkind = \"serial\"\nserial_device = \"" + ctl.slaveName +
                                     "\"\nheartbeat_ms = 50\nprofiles = \"bunch_survey\"\n"
                                     "[bunch_survey]\ndetector_model = \"" + model + "\"\n"
                                     "[hand_eye]\nto = \"base\"\nz_mm = 300.0\n[trigger]\nmode = \"command\"\n");
    const pid_t pid = start({"--config", config_, "--replay", replay_});
    ASSERT_GT(pid, 0);
    ASSERT_TRUE(ctl.readUntil([&] { return ctl.count(PL_MSG_HEARTBEAT) > 0; }, 10000));
    ctl.command(PL_CMD_SURVEY, 31);
    const pl_frame* frame = nullptr;
    const bool got = ctl.readUntil(
        [&] {
            for (const pl_message& m : ctl.received) {
                if (m.type == PL_MSG_FRAME) frame = &m.u.frame;
            }
            return frame != nullptr && ctl.count(PL_MSG_BUNCH) >= std::size_t{frame->bunch_count};
        },
        10000);
    ctl.readUntil([] { return false; }, 200);  // nothing more comes: one survey, one frame
    ASSERT_EQ(::kill(pid, SIGTERM), 0);
    const RunResult r = finish(pid);
    ASSERT_TRUE(got) << r.out << r.err;
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
    std::vector<pl_ack> acks;
    std::vector<pl_frame> frames;
    std::vector<pl_bunch> bunches;
    for (const pl_message& m : ctl.received) {
        if (m.type == PL_MSG_ACK) acks.push_back(m.u.ack);
        if (m.type == PL_MSG_FRAME) frames.push_back(m.u.frame);
        if (m.type == PL_MSG_BUNCH) bunches.push_back(m.u.bunch);
    }
    ASSERT_EQ(acks.size(), 1u);
    EXPECT_EQ(acks[0].command, PL_CMD_SURVEY);
    EXPECT_EQ(acks[0].result, PL_ACK_OK);
    EXPECT_EQ(acks[0].token, 31);
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_EQ(frames[0].profile, PL_PROFILE_BUNCH_SURVEY);
    EXPECT_EQ(frames[0].status, PL_FRAME_OK) << r.out;
    EXPECT_EQ(frames[0].survey_id, 1);
    ASSERT_EQ(bunches.size(), std::size_t{frames[0].bunch_count});
    EXPECT_GT(bunches.size(), 0u) << r.out;  // the seeded detector finds fruits in the fixture
    for (std::size_t i = 0; i < bunches.size(); ++i) {
        EXPECT_EQ(bunches[i].survey_id, 1);
        EXPECT_EQ(bunches[i].frame_id, frames[0].frame_id);
        EXPECT_EQ(std::size_t{bunches[i].index}, i);
        EXPECT_EQ(std::size_t{bunches[i].order}, i);
        EXPECT_EQ(bunches[i].flags, 0);
        EXPECT_EQ(bunches[i].approach_base.x, bunches[i].approach.x);
        EXPECT_EQ(bunches[i].approach_base.y, bunches[i].approach.y);
        EXPECT_NEAR(bunches[i].approach_base.z - bunches[i].approach.z, 3000, 1);
    }
    EXPECT_NE(r.out.find("3 frames captured, 1 processed"), std::string::npos) << r.out;
}

// The two-stage protocol through the real binary: SURVEY, then CLOSE_SHOT of a bunch of that
// survey (answered by stem_close, FRAME naming the survey and the bunch), and of a bunch the
// survey did not send (refused at once with FAULT unknown_bunch).
TEST_F(PicklineRunTest, CloseShotOverASerialLinkNamesTheSurveysBunch) {
    spec_.frames = 4;
    writeScene();
    PtyController ctl;
    ASSERT_FALSE(ctl.slaveName.empty());
    const std::string model = test::sourcePath("tests/data/detection/tiny_det.onnx");
    test::writeTextFile(config_, "[pipeline]\nprofile = \"inspect\"\nsegmenter = \"truth\"\n"
                                 "[link]\nkind = \"serial\"\nserial_device = \"" + ctl.slaveName +
                                     "\"\nheartbeat_ms = 50\nprofiles = \"bunch_survey,stem_close\"\n"
                                     "[bunch_survey]\ndetector_model = \"" + model + "\"\n"
                                     "[trigger]\nmode = \"command\"\n");
    const pid_t pid = start({"--config", config_, "--replay", replay_});
    ASSERT_GT(pid, 0);
    ASSERT_TRUE(ctl.readUntil([&] { return ctl.count(PL_MSG_HEARTBEAT) > 0; }, 10000));
    ctl.command(PL_CMD_SURVEY, 51);
    std::size_t bunchCount = 0;
    bool surveyed = ctl.readUntil(
        [&] {
            for (const pl_message& m : ctl.received) {
                if (m.type == PL_MSG_FRAME) {
                    bunchCount = m.u.frame.bunch_count;
                    return ctl.count(PL_MSG_BUNCH) >= bunchCount;
                }
            }
            return false;
        },
        10000);
    ASSERT_TRUE(surveyed);
    ASSERT_GT(bunchCount, 0u);
    ctl.command(PL_CMD_CLOSE_SHOT, 52, 0, 1);                                          // bunch 0 of survey 1
    ctl.command(PL_CMD_CLOSE_SHOT, 53, static_cast<std::uint8_t>(bunchCount), 1);      // past the list
    const bool answered = ctl.readUntil([&] { return ctl.count(PL_MSG_FRAME) >= 2 && ctl.count(PL_MSG_ACK) >= 3; },
                                        10000);
    ctl.readUntil([] { return false; }, 200);
    ASSERT_EQ(::kill(pid, SIGTERM), 0);
    const RunResult r = finish(pid);
    ASSERT_TRUE(answered) << r.out << r.err;
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
    std::vector<pl_ack> acks;
    std::vector<pl_frame> frames;
    bool unknownBunch = false;
    for (const pl_message& m : ctl.received) {
        if (m.type == PL_MSG_ACK) acks.push_back(m.u.ack);
        if (m.type == PL_MSG_FRAME) frames.push_back(m.u.frame);
        if (m.type == PL_MSG_FAULT && m.u.fault.code == PL_FAULT_UNKNOWN_BUNCH && m.u.fault.active == 1 &&
            m.u.fault.detail == 1) {
            unknownBunch = true;
        }
    }
    ASSERT_EQ(acks.size(), 3u);
    EXPECT_EQ(acks[1].token, 52);
    EXPECT_EQ(acks[1].result, PL_ACK_OK);
    EXPECT_EQ(acks[2].token, 53);
    EXPECT_EQ(acks[2].result, PL_ACK_BAD_ARGUMENT);
    EXPECT_TRUE(unknownBunch);
    ASSERT_EQ(frames.size(), 2u);  // the survey's and the one close shot's
    EXPECT_EQ(frames[1].profile, PL_PROFILE_STEM_CLOSE);
    EXPECT_EQ(frames[1].status, PL_FRAME_OK) << r.out;
    EXPECT_EQ(frames[1].survey_id, 1);
    EXPECT_EQ(frames[1].bunch_index, 0);
    EXPECT_NE(r.out.find("CLOSE_SHOT of bunch " + std::to_string(bunchCount) +
                         " of survey 1 refused: the last survey sent is 1 with " + std::to_string(bunchCount) +
                         " bunches"),
              std::string::npos)
        << r.out;
}

TEST_F(PicklineRunTest, CheckPrintsTheSurveyDetectorAndItsCard) {
    spec_.frames = 1;
    writeScene();
    const std::string model = test::sourcePath("tests/data/detection/tiny_det.onnx");
    test::writeTextFile(config_, "[pipeline]\nprofile = \"bunch_survey\"\nsegmenter = \"truth\"\n"
                                 "[bunch_survey]\ndetector_model = \"" + model + "\"\n");
    const RunResult r = run({"--config", config_, "--replay", replay_, "--check"});
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("  profile bunch_survey:\n    detector: dnn-detector " + model), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("model card 1 (detection): tiny_det.onnx, sha256 "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("output yolov5 [1, "), std::string::npos) << r.out;
}

TEST_F(PicklineRunTest, SurveyWithoutTheSurveyProfileIsRefusedOverASerialLink) {
    spec_.frames = 2;
    writeScene();
    PtyController ctl;
    ASSERT_FALSE(ctl.slaveName.empty());
    test::writeTextFile(config_, "[pipeline]\nprofile = \"inspect\"\nsegmenter = \"truth\"\n"
                                 "[link]\nkind = \"serial\"\nserial_device = \"" + ctl.slaveName +
                                     "\"\nheartbeat_ms = 50\n[trigger]\nmode = \"command\"\n");
    const pid_t pid = start({"--config", config_, "--replay", replay_});
    ASSERT_GT(pid, 0);
    ASSERT_TRUE(ctl.readUntil([&] { return ctl.count(PL_MSG_HEARTBEAT) > 0; }, 10000));
    ctl.command(PL_CMD_SURVEY, 41);
    const bool got = ctl.readUntil([&] { return ctl.count(PL_MSG_ACK) >= 1; }, 10000);
    ctl.readUntil([] { return false; }, 200);
    ASSERT_EQ(::kill(pid, SIGTERM), 0);
    const RunResult r = finish(pid);
    ASSERT_TRUE(got) << r.out << r.err;
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
    pl_ack ack{};
    bool badCommand = false;
    for (const pl_message& m : ctl.received) {
        if (m.type == PL_MSG_ACK) ack = m.u.ack;
        if (m.type == PL_MSG_FAULT && m.u.fault.code == PL_FAULT_BAD_COMMAND && m.u.fault.active == 1) badCommand = true;
    }
    EXPECT_EQ(ack.command, PL_CMD_SURVEY);
    EXPECT_EQ(ack.result, PL_ACK_REFUSED);
    EXPECT_EQ(ack.token, 41);
    EXPECT_TRUE(badCommand);
    EXPECT_EQ(ctl.count(PL_MSG_FRAME), 0u);
    EXPECT_EQ(ctl.count(PL_MSG_BUNCH), 0u);
}

TEST_F(PicklineRunTest, FramesFlagStopsAfterN) {
    writeScene();
    const std::string t = dir_.file("targets.jsonl");
    const RunResult r = run({"--config", config_, "--replay", replay_, "--targets-out", t, "--frames", "2", "--loop"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(targets(t).size(), 2u);
}

TEST_F(PicklineRunTest, PacedReplayTakesTheRecordedTime) {
    spec_.frames = 5;
    spec_.period_us = 60000;
    writeScene();
    timespec a{}, b{};
    clock_gettime(CLOCK_MONOTONIC, &a);
    const RunResult r = run({"--config", config_, "--replay", replay_, "--paced"});
    clock_gettime(CLOCK_MONOTONIC, &b);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const double seconds = static_cast<double>(b.tv_sec - a.tv_sec) + static_cast<double>(b.tv_nsec - a.tv_nsec) * 1e-9;
    EXPECT_GE(seconds, 0.24);  // frame 4 is due 240 ms after frame 0
    EXPECT_NE(r.out.find("5 frames captured, 5 processed"), std::string::npos) << r.out;
}

// Under systemd (board/systemd/pickline.service: Type=notify, WatchdogSec): READY=1 once started,
// the profile as STATUS=, WATCHDOG=1 while frames come (every half watchdog period), STOPPING=1
// at the end. The test is the service manager: a datagram socket named by NOTIFY_SOCKET.
TEST_F(PicklineRunTest, UnderSystemdItSaysReadyFeedsTheWatchdogAndSaysStopping) {
    spec_.frames = 5;
    spec_.period_us = 60000;
    writeScene();
    test::NotifySocket manager(dir_.file("notify.sock"), "40000");  // fed every 20 ms; the paced run takes 240 ms
    ASSERT_TRUE(manager.ok());
    const RunResult r = run({"--config", config_, "--replay", replay_, "--paced"});
    test::NotifySocket::unsetEnvironment();
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
    const std::vector<std::string> got = manager.received();
    ASSERT_GE(got.size(), 4u);
    EXPECT_EQ(got.front(), "READY=1");
    EXPECT_EQ(got[1], "STATUS=running profile inspect");
    EXPECT_EQ(got.back(), "STOPPING=1");
    std::size_t feeds = 0;
    for (const std::string& g : got) feeds += g == "WATCHDOG=1" ? 1u : 0u;
    EXPECT_GE(feeds, 3u) << "the frame loop fed the watchdog " << feeds << " times in 240 ms";
    EXPECT_EQ(feeds + 3, got.size());
}

TEST_F(PicklineRunTest, SigtermEndsALoopingRunCleanlyWithTheSummary) {
    spec_.period_us = 20000;
    writeScene();
    const std::string t = dir_.file("targets.jsonl");
    const std::string p = dir_.file("profile.json");
    const pid_t pid = start({"--config", config_, "--replay", replay_, "--paced", "--loop", "--targets-out", t,
                             "--profile-out", p});
    ASSERT_GT(pid, 0);
    // Wait until it is running (a few lines written), then stop it.
    for (int i = 0; i < 300 && targets(t).size() < 3; ++i) ::usleep(20000);
    ASSERT_EQ(::kill(pid, SIGTERM), 0);
    const RunResult r = finish(pid);
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("stopped by SIGTERM"), std::string::npos) << r.out;
    const Json prof = Json::parse(test::readFile(p), nullptr, false);
    ASSERT_FALSE(prof.is_discarded());
    const auto lines = targets(t);
    EXPECT_GE(lines.size(), 3u);
    EXPECT_EQ(prof["frames"]["processed"], lines.size());
    EXPECT_EQ(prof["frames"]["captured"].get<std::size_t>(),
              lines.size() + prof["frames"]["dropped"].get<std::size_t>());
}

TEST_F(PicklineRunTest, CheckStartsUpAndExitsWithoutRunning) {
    writeScene();
    const std::string t = dir_.file("targets.jsonl");
    const RunResult r = run({"--config", config_, "--replay", replay_, "--targets-out", t, "--check"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("configuration OK"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("arena: "), std::string::npos);
    EXPECT_FALSE(std::filesystem::exists(t));
}

TEST_F(PicklineRunTest, BadCommandLinesExitWithTwo) {
    writeScene();
    const std::vector<std::vector<std::string>> bad = {
        {},
        {"--replay", replay_},
        {"--config", config_, "--bogus"},
        {"--config", config_, "--segmenter", "sam"},
        {"--config", config_, "--frames", "0"},
        {"--config", config_, "--frames"},
        {"--config", config_, "extra"},
    };
    for (const auto& args : bad) {
        const RunResult r = run(args);
        EXPECT_EQ(r.exitCode, 2) << r.err;
        EXPECT_NE(r.err.find("pickline: "), std::string::npos) << r.err;
        EXPECT_NE(r.err.find("--help"), std::string::npos) << r.err;
    }
    const RunResult help = run({"--help"});
    EXPECT_EQ(help.exitCode, 0);
    EXPECT_NE(help.out.find("usage: pickline --config FILE"), std::string::npos);
}

TEST_F(PicklineRunTest, StartUpErrorsExitWithOneAndSayWhy) {
    writeScene();
    struct Case {
        std::vector<std::string> args;
        const char* expect;
    };
    const std::string future = dir_.file("future");
    test::writeReplayFixture(future, spec_);
    std::string m = test::readFile(future + "/manifest.json");
    m.replace(m.find("\"version\": 1"), 12, "\"version\": 2");
    test::writeTextFile(future + "/manifest.json", m);
    const Case cases[] = {
        {{"--config", dir_.file("missing.toml"), "--replay", replay_}, "missing.toml"},
        {{"--config", config_, "--replay", dir_.file("nowhere")}, "nowhere/manifest.json"},
        {{"--config", config_, "--replay", replay_, "--profile", "no_such"}, "unknown profile 'no_such'"},
        {{"--config", config_, "--replay", future}, "replay format version 2 is newer than this pickline (1)"},
        // An output under a regular file: its folder cannot be made. Both are found at start-up.
        {{"--config", config_, "--replay", replay_, "--targets-out", config_ + "/t.jsonl"}, "--targets-out"},
        {{"--config", config_, "--replay", replay_, "--profile-out", config_ + "/p.json"}, "output.profile_out"},
    };
    for (const Case& c : cases) {
        const RunResult r = run(c.args);
        EXPECT_EQ(r.exitCode, 1) << c.expect << "\n" << r.out << r.err;
        EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
        EXPECT_EQ(r.out.find("frame 0"), std::string::npos) << c.expect << ": ran before failing\n" << r.out;
    }
}

TEST_F(PicklineRunTest, OutputFilesGetTheirFoldersMade) {
    spec_.frames = 2;
    writeScene();
    const std::string t = dir_.file("new/targets/t.jsonl");
    const std::string p = dir_.file("new/profile/p.json");
    const RunResult r = run({"--config", config_, "--replay", replay_, "--targets-out", t, "--profile-out", p});
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
    EXPECT_EQ(targets(t).size(), 2u);
    const std::string profile = test::readFile(p);
    EXPECT_NE(profile.find("\"stages\""), std::string::npos) << profile;
}


// The tiny test model of tests/data/dnn (tools/segtrain/make_test_models.py), from the source root.
std::string testModel(const char* name) {
    return std::filesystem::absolute(std::string("tests/data/dnn/") + name).string();
}

std::string dnnConfig(const std::string& model) {
    return "[pipeline]\nprofile = \"litchi_branch\"\nsegmenter = \"dnn\"\nmodel_path = \"" + model + "\"\n";
}

TEST_F(PicklineRunTest, DnnSegmenterRunsEndToEndAndCheckPrintsItsCard) {
    spec_.frames = 3;
    writeScene();
    test::writeTextFile(config_, dnnConfig(testModel("tiny_seg.onnx")));
    const RunResult check = run({"--config", config_, "--replay", replay_, "--check"});
    ASSERT_EQ(check.exitCode, 0) << check.out << check.err;
    EXPECT_NE(check.out.find("segmenter: dnn " + testModel("tiny_seg.onnx")), std::string::npos) << check.out;
    EXPECT_NE(check.out.find("model card 1 (segmentation): tiny_seg.onnx, sha256 "), std::string::npos) << check.out;
    EXPECT_NE(check.out.find("input 64x48 rgb"), std::string::npos) << check.out;
    EXPECT_NE(check.out.find("output 32x24 nchw, classes [background, fruit, twig], argmax"), std::string::npos);
    EXPECT_NE(check.out.find("trained on: nothing: seeded random weights"), std::string::npos) << check.out;
    EXPECT_NE(check.out.find("configuration OK"), std::string::npos);

    const RunResult r = run({"--config", config_, "--replay", replay_});
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("3 frames captured, 3 processed"), std::string::npos) << r.out;
    // The segment stage ran once a frame (a failed segmentation would show as an error line).
    std::istringstream lines(r.out);
    bool segmentRow = false;
    for (std::string l; std::getline(lines, l);) {
        if (l.rfind("segment ", 0) == 0) {
            segmentRow = true;
            EXPECT_NE(l.find(" 3 "), std::string::npos) << l;
        }
        EXPECT_EQ(l.find("dnn:"), std::string::npos) << l;
    }
    EXPECT_TRUE(segmentRow) << r.out;
}

TEST_F(PicklineRunTest, DnnModelOrCardProblemsExitWithOneAndSayWhy) {
    writeScene();
    const std::string noCard = dir_.file("nocard.onnx");
    std::filesystem::copy_file(testModel("tiny_seg.onnx"), noCard);
    // A model whose bytes changed after its card was written.
    const std::string corrupt = dir_.file("tiny_seg.onnx");
    std::filesystem::copy_file(testModel("tiny_seg.onnx"), corrupt);
    std::filesystem::copy_file(testModel("tiny_seg.card.toml"), dir_.file("tiny_seg.card.toml"));
    std::string bytes = test::readFile(corrupt);
    bytes[bytes.size() - 9] = static_cast<char>(bytes[bytes.size() - 9] ^ 1);
    test::writeTextFile(corrupt, bytes);
    struct Case {
        std::string model;
        std::string expect;
    };
    const Case cases[] = {
        {dir_.file("absent.onnx"), dir_.file("absent.card.toml") + ": cannot open the model card"},
        {noCard, dir_.file("nocard.card.toml") + ": cannot open the model card"},
        {corrupt, corrupt + ": sha256 "},
        {testModel("tiny_seg_two_classes.onnx"),
         testModel("tiny_seg_two_classes.onnx") + ": output [1, 2, 24, 32] does not match its card"},
        {testModel("tiny_seg_wrong_size.onnx"),
         testModel("tiny_seg_wrong_size.onnx") + ": output [1, 3, 48, 64] does not match its card"},
    };
    for (const Case& c : cases) {
        test::writeTextFile(config_, dnnConfig(c.model));
        for (const char* mode : {"--check", "--frames"}) {
            std::vector<std::string> args = {"--config", config_, "--replay", replay_, mode};
            if (std::string(mode) == "--frames") args.push_back("1");
            const RunResult r = run(args);
            EXPECT_EQ(r.exitCode, 1) << c.expect << "\n" << r.out << r.err;
            EXPECT_NE(r.err.find("pickline: " + c.expect), std::string::npos) << r.err;
        }
    }
}

// --wait-for-fix: start-up that fails on the configuration (invalid after a restart) or on a model
// file (corrupt) is told to the controller over the link (FAULT with the code, heartbeats in state
// fault), PINGs are answered meanwhile, and once the file is fixed the fault clears by itself
// (FAULT active = 0) and the run begins.
class WaitForFixTest : public PicklineRunTest {
protected:
    // The FAULT messages of `code` the controller has read, in order.
    static std::vector<pl_fault> faults(const PtyController& ctl, std::uint16_t code) {
        std::vector<pl_fault> out;
        for (const pl_message& m : ctl.received) {
            if (m.type == PL_MSG_FAULT && m.u.fault.code == code) out.push_back(m.u.fault);
        }
        return out;
    }
    void holdThenFix(const std::string& broken, std::uint16_t code, const std::string& fixPath,
                     const std::string& fixText, const std::string& expectReason) {
        writeScene();
        PtyController ctl;
        ASSERT_FALSE(ctl.slaveName.empty());
        test::writeTextFile(config_, broken);
        const pid_t pid = start({"--config", config_, "--replay", replay_, "--serial", ctl.slaveName, "--frames", "2",
                                 "--wait-for-fix", "--retry-ms", "100"});
        ASSERT_GT(pid, 0);
        const bool raised = ctl.readUntil([&] { return !faults(ctl, code).empty(); }, 10000);
        ctl.command(PL_CMD_PING, 21);
        ctl.command(PL_CMD_TRIGGER, 22);
        const bool answered = ctl.readUntil([&] { return ctl.count(PL_MSG_ACK) >= 2; }, 5000);
        test::writeTextFile(fixPath, fixText);
        const bool cleared = ctl.readUntil(
            [&] { return faults(ctl, code).size() >= 2 && ctl.count(PL_MSG_FRAME) >= 2; }, 15000);
        const RunResult r = finish(pid);
        ASSERT_TRUE(raised) << r.out << r.err;
        ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
        const auto f = faults(ctl, code);
        ASSERT_GE(f.size(), 2u) << r.out;
        EXPECT_EQ(f.front().active, 1);
        EXPECT_EQ(f.front().severity, 2);
        EXPECT_EQ(f.back().active, 0);
        EXPECT_TRUE(answered) << r.out;
        EXPECT_TRUE(cleared) << r.out;
        std::vector<pl_ack> acks;
        for (const pl_message& m : ctl.received) {
            if (m.type == PL_MSG_ACK) acks.push_back(m.u.ack);
        }
        ASSERT_GE(acks.size(), 2u);
        EXPECT_EQ(acks[0].token, 21);
        EXPECT_EQ(acks[0].result, PL_ACK_OK);
        EXPECT_EQ(acks[1].token, 22);
        EXPECT_EQ(acks[1].result, PL_ACK_REFUSED);  // nothing to trigger while start-up fails
        EXPECT_NE(r.out.find(expectReason), std::string::npos) << r.out;
        EXPECT_NE(r.out.find(std::string("pickline: fault ") + (code == PL_FAULT_CONFIG ? "config" : "model") +
                             " cleared"),
                  std::string::npos)
            << r.out;
        EXPECT_NE(r.out.find("2 frames captured, 2 processed"), std::string::npos) << r.out;
    }
};

TEST_F(WaitForFixTest, InvalidConfigurationOnRestartIsReportedUntilFixed) {
    const std::string good = "[pipeline]\nprofile = \"inspect\"\nsegmenter = \"truth\"\n";
    holdThenFix(good + "[camera]\nframe_timeout_ms = 0\n", PL_FAULT_CONFIG, config_, good,
                "camera.frame_timeout_ms = 0 ms is out of range");
}

TEST_F(WaitForFixTest, CorruptGmmModelIsReportedUntilReplaced) {
    const std::string models = test::sourcePath("models/gmm/litchi.gmm");
    const std::string model = dir_.file("litchi.gmm");
    test::writeTextFile(model, "not a gmm file\n\x01\x02");
    const std::string cfg = "[pipeline]\nprofile = \"litchi_branch\"\nsegmenter = \"gmm\"\n[gmm]\npath = \"" + model +
                            "\"\n";
    holdThenFix(cfg, PL_FAULT_MODEL, model, test::readFile(models), "not a pickline GMM file");
}

TEST_F(WaitForFixTest, CorruptSvmModelIsReportedUntilReplaced) {
    const std::string models = test::sourcePath("models/citrus/citrus-svm.txt");
    const std::string model = dir_.file("citrus-svm.txt");
    test::writeTextFile(model, "svm 3\ngamma nan\n");
    const std::string cfg = "[pipeline]\nprofile = \"citrus_fruit\"\nsegmenter = \"truth\"\n[citrus_fruit]\nsvm_path = \"" +
                            model + "\"\n";
    holdThenFix(cfg, PL_FAULT_MODEL, model, test::readFile(models), "citrus-svm.txt");
}

TEST_F(PicklineRunTest, WithoutWaitForFixABadConfigurationStillExitsWithOne) {
    writeScene();
    test::writeTextFile(config_, "[camera]\nframe_timeout_ms = 0\n");
    const RunResult r = run({"--config", config_, "--replay", replay_});
    EXPECT_EQ(r.exitCode, 1) << r.out << r.err;
}

// --inject-faults: a looped replay with seeded faults runs to the end, every injected bad frame is
// a reported frame error and the counters add up.
TEST_F(PicklineRunTest, InjectedFaultsAreAllReportedAndTheRunCompletes) {
    writeScene();
    const std::string p = dir_.file("profile.json");
    const std::string log = dir_.file("can.log");
    const RunResult r = run({"--config", config_, "--replay", replay_, "--loop", "--frames", "300", "--profile-out", p,
                             "--candump-out", log, "--inject-faults", "11", "--fault-rate", "0.1"});
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("faults injected on purpose: seed 11"), std::string::npos) << r.out;
    const Json prof = Json::parse(test::readFile(p), nullptr, false);
    ASSERT_FALSE(prof.is_discarded());
    EXPECT_EQ(prof["frames"]["captured"], 300);
    EXPECT_EQ(prof["frames"]["processed"], 300);
    unsigned long long stalls = 0, corrupt = 0, shortFrames = 0, vanishings = 0, lost = 0;
    const std::size_t at = r.out.find("faults injected: ");
    ASSERT_NE(at, std::string::npos) << r.out;
    ASSERT_EQ(std::sscanf(r.out.c_str() + at,
                          "faults injected: %llu stalls, %llu corrupt, %llu short, %llu vanishings (%llu grabs lost)",
                          &stalls, &corrupt, &shortFrames, &vanishings, &lost),
              5)
        << r.out;
    EXPECT_GT(corrupt + shortFrames + lost, 0u);
    EXPECT_EQ(prof["frames"]["errors"].get<unsigned long long>(), corrupt + shortFrames + lost);
    EXPECT_NE(r.out.find(std::to_string(stalls) + " timeouts"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("pickline: fault camera_lost cleared"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace pickline
