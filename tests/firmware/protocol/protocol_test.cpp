#include "firmware/protocol/pickline_protocol.h"

#include <array>
#include <cstdint>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "algorithms/core/random.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline {
namespace {

pl_vec3 vec(int x, int y, int z) {
    return {static_cast<std::int16_t>(x), static_cast<std::int16_t>(y), static_cast<std::int16_t>(z)};
}

// One filled-in example of every message type.
std::vector<pl_message> examples() {
    std::vector<pl_message> out;
    pl_message m{};
    m.type = PL_MSG_FAULT;
    m.u.fault = {PL_FAULT_CAMERA_LOST, 1, 2, 17, 4242, 19};
    out.push_back(m);
    m = {};
    m.type = PL_MSG_COMMAND;
    m.u.command = {PL_CMD_CLOSE_SHOT, 17, 0x1234, 0xBEEF};
    out.push_back(m);
    m = {};
    m.type = PL_MSG_ACK;
    m.u.ack = {PL_CMD_SELECT_PROFILE, PL_ACK_OK, 0x1234};
    out.push_back(m);
    m = {};
    m.type = PL_MSG_HEARTBEAT;
    m.u.heartbeat = {3600000u, PL_STATE_RUNNING, PL_PROFILE_LITCHI_BRANCH, 99999u, PL_FAULT_NONE, 100002u, 3u, 7u, 0x0010u};
    out.push_back(m);
    m = {};
    m.type = PL_MSG_FRAME;
    m.u.frame = {77u, PL_FRAME_PARTIAL, PL_PROFILE_STEM_CLOSE, 2566u, 6, 0, 0, 41, 0xBEEF, 17};
    out.push_back(m);
    m = {};
    m.type = PL_MSG_LINE;
    m.u.line.frame_id = 77u;
    m.u.line.index = 5;
    m.u.line.ref = PL_REF_BASE | PL_FLAG_SATURATED;
    m.u.line.p0 = vec(-32768, 0, 32767);
    m.u.line.p1 = vec(1, -2, 3);
    m.u.line.pick = vec(1000, -2000, 9000);
    m.u.line.direction = vec(0, -10000, 0);
    m.u.line.support = 812;
    m.u.line.confidence = 201;
    m.u.line.cluster = 3;
    out.push_back(m);
    m = {};
    m.type = PL_MSG_FRUIT;
    m.u.fruit.frame_id = 9u;
    m.u.fruit.index = 1;
    m.u.fruit.centre = vec(-450, 120, 7800);
    m.u.fruit.approach = vec(7071, 0, -7071);
    m.u.fruit.radius = 365;
    m.u.fruit.branch = PL_NO_BRANCH_ID;
    m.u.fruit.confidence = 250;
    m.u.fruit.flags = PL_FRUIT_NO_BRANCH;
    out.push_back(m);
    m = {};
    m.type = PL_MSG_BUNCH;
    m.u.bunch.frame_id = 10u;
    m.u.bunch.box_min = vec(-100, -200, 9000);
    m.u.bunch.box_max = vec(100, 200, 9500);
    m.u.bunch.approach = vec(0, -200, 8000);
    m.u.bunch.fruit_count = 14;
    m.u.bunch.order = 0;
    m.u.bunch.index = 2;
    m.u.bunch.survey_id = 0xFFFE;
    m.u.bunch.flags = PL_BUNCH_BASE_SATURATED;
    m.u.bunch.approach_base = vec(-32768, 32767, -1);
    m.u.bunch.obb_centre = vec(5, -3, 9250);
    m.u.bunch.obb_half = vec(32767, 150, 0);
    m.u.bunch.obb_axis0 = vec(0, 10000, 0);
    m.u.bunch.obb_axis1 = vec(-7071, 0, 7071);
    out.push_back(m);
    return out;
}

bool sameMessage(const pl_message& a, const pl_message& b) {
    std::array<std::uint8_t, PL_MAX_PAYLOAD> pa{}, pb{};
    const int na = pl_encode_payload(&a, pa.data(), pa.size());
    const int nb = pl_encode_payload(&b, pb.data(), pb.size());
    return a.type == b.type && na == nb && na > 0 && pa == pb;
}

TEST(Protocol, PayloadRoundTripEveryType) {
    for (const pl_message& m : examples()) {
        std::array<std::uint8_t, PL_MAX_PAYLOAD> buf{};
        const int n = pl_encode_payload(&m, buf.data(), buf.size());
        ASSERT_EQ(n, static_cast<int>(pl_message_groups(m.type) * PL_GROUP_BYTES));
        pl_message back{};
        ASSERT_EQ(pl_decode_payload(m.type, buf.data(), static_cast<std::size_t>(n), &back), PL_OK);
        EXPECT_TRUE(sameMessage(m, back)) << "type " << int(m.type);
        EXPECT_EQ(pl_decode_payload(m.type, buf.data(), static_cast<std::size_t>(n) - 1, &back),
                  PL_E_LENGTH);
    }
    pl_message bad{};
    bad.type = PL_MSG_TYPE_COUNT;
    std::array<std::uint8_t, PL_MAX_PAYLOAD> buf{};
    EXPECT_EQ(pl_encode_payload(&bad, buf.data(), buf.size()), PL_E_TYPE);
    pl_message line = examples()[5];
    EXPECT_EQ(pl_encode_payload(&line, buf.data(), 10), PL_E_SPACE);
}

TEST(Protocol, FieldLayoutIsLittleEndianAndGrouped) {
    pl_message m{};
    m.type = PL_MSG_FAULT;
    m.u.fault = {0x0102, 1, 2, 0x0304, 0x05060708u, 0x090A};
    std::array<std::uint8_t, 12> buf{};
    ASSERT_EQ(pl_encode_payload(&m, buf.data(), buf.size()), 12);
    const std::array<std::uint8_t, 12> expected = {0x02, 0x01, 1, 2, 0x04, 0x03,
                                                   0x08, 0x07, 0x06, 0x05, 0x0A, 0x09};
    EXPECT_EQ(buf, expected);
}

TEST(Protocol, Crc16CcittFalseCheckValue) {
    const char* text = "123456789";
    EXPECT_EQ(pl_crc16(reinterpret_cast<const std::uint8_t*>(text), 9), 0x29B1);
}

std::vector<std::uint8_t> serialFrame(const pl_message& m, std::uint8_t seq) {
    std::vector<std::uint8_t> out(PL_SERIAL_MAX_FRAME);
    const int n = pl_serial_encode(&m, seq, out.data(), out.size());
    EXPECT_GT(n, 0);
    out.resize(static_cast<std::size_t>(n > 0 ? n : 0));
    return out;
}

struct Decoded {
    std::vector<pl_message> messages;
    std::vector<std::uint8_t> seqs;
    int errors = 0;
};

Decoded feed(pl_serial_decoder& d, const std::vector<std::uint8_t>& bytes) {
    Decoded r;
    for (std::uint8_t b : bytes) {
        pl_message m{};
        std::uint8_t seq = 0;
        const int rc = pl_serial_decoder_push(&d, b, &m, &seq);
        if (rc == 1) {
            r.messages.push_back(m);
            r.seqs.push_back(seq);
        } else if (rc < 0) {
            ++r.errors;
        }
    }
    return r;
}

TEST(ProtocolSerial, RoundTripEveryTypeWithNoZeroInsideFrames) {
    pl_serial_decoder d;
    pl_serial_decoder_init(&d);
    std::vector<std::uint8_t> stream;
    const auto all = examples();
    for (std::size_t i = 0; i < all.size(); ++i) {
        const auto f = serialFrame(all[i], static_cast<std::uint8_t>(i + 40));
        for (std::size_t k = 0; k + 1 < f.size(); ++k) ASSERT_NE(f[k], 0) << "type " << int(all[i].type);
        stream.insert(stream.end(), f.begin(), f.end());
    }
    const Decoded r = feed(d, stream);
    ASSERT_EQ(r.messages.size(), all.size());
    EXPECT_EQ(r.errors, 0);
    for (std::size_t i = 0; i < all.size(); ++i) {
        EXPECT_TRUE(sameMessage(all[i], r.messages[i]));
        EXPECT_EQ(r.seqs[i], i + 40);
    }
    EXPECT_EQ(d.frames_ok, all.size());
}

TEST(ProtocolSerial, GarbledBytesAreCountedAndTheNextFrameStillDecodes) {
    const auto all = examples();
    for (std::size_t flip = 0; flip < 20; ++flip) {
        pl_serial_decoder d;
        pl_serial_decoder_init(&d);
        auto bad = serialFrame(all[5], 1);
        const std::size_t at = flip % (bad.size() - 1);
        bad[at] = static_cast<std::uint8_t>(bad[at] ^ (1u << (flip % 8)));
        if (bad[at] == 0) bad[at] = 0x55;
        auto stream = bad;
        const auto good = serialFrame(all[6], 2);
        stream.insert(stream.end(), good.begin(), good.end());
        const Decoded r = feed(d, stream);
        ASSERT_GE(r.messages.size(), 1u) << "flip " << flip;
        EXPECT_TRUE(sameMessage(r.messages.back(), all[6]));
        EXPECT_EQ(r.messages.size(), 1u) << "a corrupted frame must not decode (flip " << flip << ")";
        EXPECT_EQ(d.crc_errors + d.framing_errors + d.payload_errors + d.version_errors, 1u);
    }
}

TEST(ProtocolSerial, TruncatedFrameAndFloodResynchronise) {
    const auto all = examples();
    pl_serial_decoder d;
    pl_serial_decoder_init(&d);
    auto cut = serialFrame(all[5], 1);
    cut.resize(cut.size() / 2);
    cut.push_back(0);  // the link dropped bytes; the delimiter still arrives
    std::vector<std::uint8_t> flood(5000, 0x7E);  // a long run with no delimiter
    flood.push_back(0);
    std::vector<std::uint8_t> stream = cut;
    stream.insert(stream.end(), flood.begin(), flood.end());
    const auto good = serialFrame(all[3], 9);
    stream.insert(stream.end(), good.begin(), good.end());
    const Decoded r = feed(d, stream);
    ASSERT_EQ(r.messages.size(), 1u);
    EXPECT_TRUE(sameMessage(r.messages[0], all[3]));
    EXPECT_GE(d.framing_errors + d.crc_errors, 2u);
}

TEST(ProtocolSerial, WrongVersionIsRejected) {
    ASSERT_EQ(PL_PROTOCOL_VERSION, 3u);
    for (const std::uint8_t version : {std::uint8_t{1}, static_cast<std::uint8_t>(PL_PROTOCOL_VERSION + 1)}) {
        auto f = serialFrame(examples()[0], 1);
        // Re-encode by hand with another version (version 1's peer, or a later one): decode the
        // COBS, change, fix CRC, re-encode.
        std::vector<std::uint8_t> raw;
        std::size_t r = 0;
        while (r + 1 < f.size()) {
            const std::uint8_t code = f[r++];
            for (std::uint8_t i = 1; i < code; ++i) raw.push_back(f[r++]);
            if (code != 0xFF && r + 1 < f.size()) raw.push_back(0);
        }
        raw[0] = version;
        const std::uint16_t crc = pl_crc16(raw.data(), raw.size() - 2);
        raw[raw.size() - 2] = static_cast<std::uint8_t>(crc >> 8);
        raw[raw.size() - 1] = static_cast<std::uint8_t>(crc & 0xFF);
        std::vector<std::uint8_t> enc(1, 0);
        std::size_t codeAt = 0;
        std::uint8_t code = 1;
        for (std::uint8_t b : raw) {
            if (b == 0) {
                enc[codeAt] = code;
                codeAt = enc.size();
                enc.push_back(0);
                code = 1;
            } else {
                enc.push_back(b);
                ++code;
            }
        }
        enc[codeAt] = code;
        enc.push_back(0);
        pl_serial_decoder d;
        pl_serial_decoder_init(&d);
        const Decoded out = feed(d, enc);
        EXPECT_TRUE(out.messages.empty());
        EXPECT_EQ(d.version_errors, 1u);
    }
}

TEST(ProtocolSerial, RandomBytesNeverDecodeWrongAndNeverAllocate) {
    Random rng(2024);
    pl_serial_decoder d;
    pl_serial_decoder_init(&d);
    std::vector<std::uint8_t> noise(200000);
    for (auto& b : noise) b = static_cast<std::uint8_t>(rng.below(256));
    test::AllocationGuard guard;
    int messages = 0;
    for (std::uint8_t b : noise) {
        pl_message m{};
        std::uint8_t seq = 0;
        if (pl_serial_decoder_push(&d, b, &m, &seq) == 1) ++messages;
    }
    EXPECT_EQ(guard.total(), 0u);
    // A random frame passes CRC-16, length, version and type checks with odds far below 1e-6.
    EXPECT_EQ(messages, 0);
}

TEST(ProtocolCan, ClassicAndFdRoundTripEveryType) {
    for (int fd = 0; fd <= 1; ++fd) {
        pl_can_decoder d;
        pl_can_decoder_init(&d, 0x300);
        std::uint8_t seq = 0;
        for (const pl_message& m : examples()) {
            std::array<pl_can_frame, PL_MAX_GROUPS> frames{};
            const int n = pl_can_encode(&m, ++seq, 0x300, fd, frames.data(), frames.size());
            ASSERT_EQ(n, fd ? 1 : static_cast<int>(pl_message_groups(m.type)));
            int done = 0;
            pl_message back{};
            std::uint8_t gotSeq = 0;
            for (int i = 0; i < n; ++i) {
                EXPECT_EQ(frames[static_cast<std::size_t>(i)].id,
                          0x300u + (fd ? PL_CAN_FD_OFFSET : 0u) + m.type);
                const int rc = pl_can_decoder_push(&d, &frames[static_cast<std::size_t>(i)], &back, &gotSeq);
                ASSERT_GE(rc, 0);
                done += rc;
            }
            ASSERT_EQ(done, 1);
            EXPECT_TRUE(sameMessage(m, back));
            EXPECT_EQ(gotSeq, seq);
        }
        EXPECT_EQ(d.messages_ok, examples().size());
    }
}

TEST(ProtocolCan, OutOfOrderMixedAndForeignFrames) {
    const pl_message line = examples()[5];
    std::array<pl_can_frame, PL_MAX_GROUPS> a{}, b{};
    ASSERT_EQ(pl_can_encode(&line, 1, 0x300, 0, a.data(), a.size()), 6);
    ASSERT_EQ(pl_can_encode(&line, 2, 0x300, 0, b.data(), b.size()), 6);
    pl_can_decoder d;
    pl_can_decoder_init(&d, 0x300);
    pl_message out{};
    std::uint8_t seq = 0;
    EXPECT_EQ(pl_can_decoder_push(&d, &a[0], &out, &seq), 0);
    EXPECT_EQ(pl_can_decoder_push(&d, &a[1], &out, &seq), 0);
    EXPECT_EQ(pl_can_decoder_push(&d, &b[2], &out, &seq), PL_E_SEQUENCE);  // from another message
    pl_can_frame foreign{};
    foreign.id = 0x123;
    foreign.length = 8;
    EXPECT_EQ(pl_can_decoder_push(&d, &foreign, &out, &seq), 0);
    EXPECT_EQ(d.foreign_frames, 1u);
    int done = 0;
    for (const auto& f : b) done += pl_can_decoder_push(&d, &f, &out, &seq);
    EXPECT_EQ(done, 1);
    EXPECT_EQ(seq, 2);
    EXPECT_EQ(d.sequence_errors, 1u);
    pl_can_frame shortFrame = a[0];
    shortFrame.length = 5;
    EXPECT_EQ(pl_can_decoder_push(&d, &shortFrame, &out, &seq), PL_E_LENGTH);
}

TEST(ProtocolCan, FdLengths) {
    EXPECT_EQ(pl_can_fd_length(8), 8);
    EXPECT_EQ(pl_can_fd_length(9), 12);
    EXPECT_EQ(pl_can_fd_length(38), 48);
    EXPECT_EQ(pl_can_fd_length(64), 64);
    EXPECT_EQ(pl_can_fd_length(65), 0);
}

}  // namespace
}  // namespace pickline

namespace pickline {
namespace {

TEST(Protocol, CommandCheckKnowsEveryCommandAndItsArgument) {
    for (std::uint8_t code :
         {PL_CMD_TRIGGER, PL_CMD_PAUSE, PL_CMD_RESUME, PL_CMD_CLEAR_FAULTS, PL_CMD_PING, PL_CMD_SURVEY}) {
        pl_command c{code, 0, 1, 0};
        EXPECT_EQ(pl_command_check(&c), PL_ACK_OK) << int{code};
        c.arg = 1;
        EXPECT_EQ(pl_command_check(&c), PL_ACK_BAD_ARGUMENT) << int{code};
        c.arg = 0;
        c.survey_id = 1;  // only CLOSE_SHOT names a survey
        EXPECT_EQ(pl_command_check(&c), PL_ACK_BAD_ARGUMENT) << int{code};
    }
    pl_command select{PL_CMD_SELECT_PROFILE, PL_PROFILE_LITCHI_BRANCH, 0, 0};
    EXPECT_EQ(pl_command_check(&select), PL_ACK_OK);
    select.arg = PL_PROFILE_INSPECT;
    EXPECT_EQ(pl_command_check(&select), PL_ACK_OK);
    select.arg = PL_PROFILE_NONE;
    EXPECT_EQ(pl_command_check(&select), PL_ACK_BAD_ARGUMENT);
    select.arg = PL_PROFILE_INSPECT + 1;
    EXPECT_EQ(pl_command_check(&select), PL_ACK_BAD_ARGUMENT);
    select.survey_id = 9;
    select.arg = PL_PROFILE_LITCHI_BRANCH;
    EXPECT_EQ(pl_command_check(&select), PL_ACK_BAD_ARGUMENT);
    // CLOSE_SHOT: any bunch index, and a survey id from 1; which bunches exist is the firmware's
    // to judge (the last survey it sent).
    for (int index : {0, 1, 254, 255}) {
        const pl_command c{PL_CMD_CLOSE_SHOT, static_cast<std::uint8_t>(index), 7, 1};
        EXPECT_EQ(pl_command_check(&c), PL_ACK_OK) << index;
    }
    const pl_command noSurvey{PL_CMD_CLOSE_SHOT, 0, 7, 0};
    EXPECT_EQ(pl_command_check(&noSurvey), PL_ACK_BAD_ARGUMENT);
    for (int code : {0, 9, 0x80, 0xFF}) {
        for (std::uint16_t survey : {std::uint16_t{0}, std::uint16_t{3}}) {
            const pl_command c{static_cast<std::uint8_t>(code), 0, 0, survey};
            EXPECT_EQ(pl_command_check(&c), PL_ACK_UNKNOWN_COMMAND) << code;
        }
    }
}

// Version 3's command and frame: CLOSE_SHOT's survey id in COMMAND bytes 4-5, the close shot's
// bunch index in FRAME byte 16; a version-2 peer's reserved bytes, so it refuses them (not zero).
TEST(Protocol, CloseShotCommandAndFrameLayout) {
    pl_message c{};
    c.type = PL_MSG_COMMAND;
    c.u.command = {PL_CMD_CLOSE_SHOT, 3, 0x0102, 0xA1B2};
    std::uint8_t buf[PL_MAX_PAYLOAD] = {};
    ASSERT_EQ(pl_encode_payload(&c, buf, sizeof buf), 6);
    const std::uint8_t command[6] = {PL_CMD_CLOSE_SHOT, 3, 0x02, 0x01, 0xB2, 0xA1};
    EXPECT_EQ(std::memcmp(buf, command, 6), 0);
    pl_message back{};
    ASSERT_EQ(pl_decode_payload(PL_MSG_COMMAND, buf, 6, &back), PL_OK);
    EXPECT_EQ(back.u.command.survey_id, 0xA1B2);
    EXPECT_EQ(back.u.command.arg, 3);

    pl_message f{};
    f.type = PL_MSG_FRAME;
    f.u.frame = {5u, PL_FRAME_OK, PL_PROFILE_STEM_CLOSE, 10u, 1, 0, 0, 12, 0x0203, 0xC4};
    ASSERT_EQ(pl_encode_payload(&f, buf, sizeof buf), 18);
    EXPECT_EQ(buf[14], 0x03);  // survey_id
    EXPECT_EQ(buf[15], 0x02);
    EXPECT_EQ(buf[16], 0xC4);  // bunch_index
    EXPECT_EQ(buf[17], 0x00);  // reserved
    ASSERT_EQ(pl_decode_payload(PL_MSG_FRAME, buf, 18, &back), PL_OK);
    EXPECT_EQ(back.u.frame.bunch_index, 0xC4);
    EXPECT_EQ(back.u.frame.survey_id, 0x0203);
    buf[17] = 1;
    EXPECT_EQ(pl_decode_payload(PL_MSG_FRAME, buf, 18, &back), PL_E_VALUE);
}

// Version 2's bunch: every field lands where the header says, the decoder refuses what the
// controller could not act on (a robot-frame ref where the camera frame is promised, negative
// half extents, a component beyond a unit vector's, unknown flags).
TEST(Protocol, BunchCarriesSurveyRobotApproachAndOrientedBox) {
    const pl_message m = examples()[7];
    ASSERT_EQ(m.type, PL_MSG_BUNCH);
    std::array<std::uint8_t, PL_MAX_PAYLOAD> buf{};
    ASSERT_EQ(pl_encode_payload(&m, buf.data(), buf.size()), 60);
    EXPECT_EQ(buf[24], 0x00);  // approach_base.x = -32768, group 4
    EXPECT_EQ(buf[25], 0x80);
    EXPECT_EQ(buf[36], 0xFF);  // obb_half.x = 32767, group 6
    EXPECT_EQ(buf[37], 0x7F);
    EXPECT_EQ(buf[54], 14);    // fruit_count, group 9
    EXPECT_EQ(buf[56], 0xFE);  // survey_id
    EXPECT_EQ(buf[57], 0xFF);
    EXPECT_EQ(buf[58], PL_BUNCH_BASE_SATURATED);
    pl_message back{};
    ASSERT_EQ(pl_decode_payload(PL_MSG_BUNCH, buf.data(), 60, &back), PL_OK);
    EXPECT_EQ(back.u.bunch.survey_id, 0xFFFE);
    EXPECT_EQ(back.u.bunch.approach_base.y, 32767);
    EXPECT_EQ(back.u.bunch.obb_axis1.x, -7071);
    EXPECT_EQ(back.u.bunch.obb_half.y, 150);

    const auto refused = [](pl_message bad) {
        std::array<std::uint8_t, PL_MAX_PAYLOAD> b{};
        const int n = pl_encode_payload(&bad, b.data(), b.size());
        pl_message out{};
        return n > 0 && pl_decode_payload(PL_MSG_BUNCH, b.data(), static_cast<std::size_t>(n), &out) == PL_E_VALUE;
    };
    pl_message bad = m;
    bad.u.bunch.ref = PL_REF_BASE;
    EXPECT_TRUE(refused(bad));
    bad = m;
    bad.u.bunch.obb_half.z = -1;
    EXPECT_TRUE(refused(bad));
    bad = m;
    bad.u.bunch.obb_axis0.y = 10001;
    EXPECT_TRUE(refused(bad));
    bad = m;
    bad.u.bunch.obb_axis1.z = -10001;
    EXPECT_TRUE(refused(bad));
    bad = m;
    bad.u.bunch.flags = 0x04;
    EXPECT_TRUE(refused(bad));
    bad = m;
    bad.u.bunch.ref = PL_REF_CAMERA | PL_FLAG_SATURATED;
    EXPECT_FALSE(refused(bad));
}

TEST(Protocol, ReservedBytesMustBeZero) {
    for (std::uint8_t type = 0; type < PL_MSG_TYPE_COUNT; ++type) {
        const std::size_t bytes = pl_message_groups(type) * PL_GROUP_BYTES;
        const std::size_t used = pl_message_used_bytes(type);
        ASSERT_LE(used, bytes) << int{type};
        ASSERT_GT(used, bytes - PL_GROUP_BYTES) << int{type};  // only the last group has slack
        std::vector<std::uint8_t> payload(bytes, 0);
        for (std::size_t i = used; i < bytes; ++i) {
            payload.assign(bytes, 0);
            payload[i] = 1;
            pl_message m{};
            EXPECT_EQ(pl_decode_payload(type, payload.data(), payload.size(), &m), PL_E_VALUE)
                << int{type} << " byte " << i;
        }
    }
}

}  // namespace
}  // namespace pickline
