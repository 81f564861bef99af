// Fuzz target: CAN frames from the bus as the firmware's CanLink::poll takes them from the socket
// driver (a CanFrame, classic or FD, at most 64 bytes) into the multi-frame / FD decoder, with the
// link's rule that only commands are delivered. SocketCAN needs an interface that a build machine
// does not have, so the frames are handed over here the way CanLink does it.
// Each frame of the input is [flags: bit 0 FD, bit 1 extended; id (2 bytes, little-endian; 29 bits
// with the next 2 when extended); length; data], lengths clipped to 64 as the driver does.
// Properties beyond "no crash": the decoder's state stays in range; every message it completes
// re-encodes and decodes back to itself; its counters count the completed messages.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "drivers/link/can_frame.hpp"
#include "firmware/protocol/pickline_protocol.h"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

// CanLink::poll's conversion of a received frame.
pl_can_frame fromCanFrame(const pickline::CanFrame& in) noexcept {
    pl_can_frame f{};
    f.id = in.id;
    f.fd = in.fd ? 1 : 0;
    f.length = in.length;
    std::memcpy(f.data, in.data, in.length);
    return f;
}

void checkRoundTrip(const pl_message& m, std::uint8_t seq) {
    std::uint8_t first[PL_MAX_PAYLOAD] = {}, second[PL_MAX_PAYLOAD] = {};
    PICKLINE_FUZZ_CHECK(pl_encode_payload(&m, first, sizeof first) > 0);
    for (int fd = 0; fd < 2; ++fd) {
        pl_can_frame frames[PL_MAX_GROUPS];
        const int n = pl_can_encode(&m, seq, PL_CAN_DEFAULT_BASE_ID, fd, frames, PL_MAX_GROUPS);
        PICKLINE_FUZZ_CHECK(n > 0);
        pl_can_decoder d;
        pl_can_decoder_init(&d, PL_CAN_DEFAULT_BASE_ID);
        pl_message back{};
        std::uint8_t backSeq = 0;
        int rc = 0;
        for (int i = 0; i < n; ++i) rc = pl_can_decoder_push(&d, &frames[i], &back, &backSeq);
        PICKLINE_FUZZ_CHECK(rc == 1 && backSeq == seq);
        PICKLINE_FUZZ_CHECK(pl_encode_payload(&back, second, sizeof second) > 0);
        PICKLINE_FUZZ_CHECK(std::memcmp(first, second, sizeof first) == 0);
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    pickline::fuzz::Bytes in(data, size);
    pl_can_decoder decoder;
    pl_can_decoder_init(&decoder, PL_CAN_DEFAULT_BASE_ID);
    std::uint32_t completed = 0;
    while (in.remaining() >= 4) {
        pickline::CanFrame f;
        const std::uint8_t flags = in.u8();
        f.fd = (flags & 1u) != 0;
        f.extended = (flags & 2u) != 0;
        f.id = in.u16();
        if (f.extended) f.id = (f.id | (static_cast<std::uint32_t>(in.u16()) << 16)) & 0x1FFFFFFFu;
        else f.id &= 0x7FFu;
        const std::uint8_t length = in.u8();
        f.length = length > 64 ? std::uint8_t{64} : length;
        const std::size_t n = in.remaining() < f.length ? in.remaining() : f.length;
        std::memcpy(f.data, in.here(), n);
        in.skip(n);
        const pl_can_frame frame = fromCanFrame(f);
        pl_message m{};
        std::uint8_t seq = 0;
        const int rc = pl_can_decoder_push(&decoder, &frame, &m, &seq);
        PICKLINE_FUZZ_CHECK(rc <= 1);
        PICKLINE_FUZZ_CHECK(decoder.received < PL_MAX_GROUPS && decoder.received <= decoder.count);
        if (rc == 1) {
            ++completed;
            PICKLINE_FUZZ_CHECK(m.type < PL_MSG_TYPE_COUNT);
            checkRoundTrip(m, seq);
        }
    }
    PICKLINE_FUZZ_CHECK(decoder.messages_ok == completed);
    return 0;
}
