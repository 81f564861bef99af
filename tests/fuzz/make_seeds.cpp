// Writes the seed corpora of tests/fuzz/corpus/ with pickline's own encoders and writers (valid
// frames, commands, configurations, manifests, images), plus broken variants of each. Run by hand
// from the source root when a format changes, and commit what changed:
//   build/host-release/tests/fuzz/pickline_fuzz_seeds tests/fuzz/corpus
// Inputs kept small (a few KB) so that the corpora stay small and the fuzzers fast.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "algorithms/core/labels.hpp"
#include "drivers/image_io/png.hpp"
#include "drivers/link/candump_log.hpp"
#include "drivers/replay/replay_format.hpp"
#include "firmware/protocol/pickline_protocol.h"

namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

fs::path gOut;

void put(const std::string& target, const std::string& name, const Bytes& bytes) {
    const fs::path dir = gOut / target;
    fs::create_directories(dir);
    std::ofstream f(dir / name, std::ios::binary);
    f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}
void putText(const std::string& target, const std::string& name, const std::string& text) {
    put(target, name, Bytes(text.begin(), text.end()));
}
std::string readFile(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}
Bytes readBytes(const fs::path& p) {
    const std::string s = readFile(p);
    return Bytes(s.begin(), s.end());
}

pl_message command(std::uint8_t code, std::uint8_t arg, std::uint16_t token, std::uint16_t survey = 0) {
    pl_message m{};
    m.type = PL_MSG_COMMAND;
    m.u.command = {code, arg, token, survey};
    return m;
}

// One message of every type, with fields in range.
std::vector<pl_message> everyType() {
    std::vector<pl_message> out;
    pl_message m{};
    m.type = PL_MSG_FAULT;
    m.u.fault = {PL_FAULT_CAMERA_TIMEOUT, 1, 2, 3, 1234, 5};
    out.push_back(m);
    out.push_back(command(PL_CMD_SELECT_PROFILE, PL_PROFILE_LITCHI_BRANCH, 0x1234));
    out.push_back(command(PL_CMD_CLOSE_SHOT, 2, 0x1235, 77));
    m = pl_message{};
    m.type = PL_MSG_ACK;
    m.u.ack = {PL_CMD_PING, PL_ACK_OK, 7};
    out.push_back(m);
    m = pl_message{};
    m.type = PL_MSG_HEARTBEAT;
    m.u.heartbeat = {1000, PL_STATE_RUNNING, PL_PROFILE_LITCHI_BRANCH, 99, PL_FAULT_NONE, 101, 1, 1, 0};
    out.push_back(m);
    m = pl_message{};
    m.type = PL_MSG_FRAME;
    m.u.frame = {42, PL_FRAME_OK, 1, 1400, 2, 0, 0, 12, 0, 0};
    out.push_back(m);
    m.u.frame = {43, PL_FRAME_OK, PL_PROFILE_STEM_CLOSE, 1433, 1, 0, 0, 20, 77, 2};
    out.push_back(m);
    m = pl_message{};
    m.type = PL_MSG_LINE;
    m.u.line = {42, 0, PL_REF_CAMERA, {100, -200, 9000}, {120, -600, 9100}, {118, -560, 9090},
                {4000, -9000, 1700}, 143, 200, 0};
    out.push_back(m);
    m = pl_message{};
    m.type = PL_MSG_FRUIT;
    m.u.fruit = {42, 1, PL_REF_BASE, {10, 20, 8000}, {0, 0, 10000}, 170, PL_NO_BRANCH_ID, 230,
                 PL_FRUIT_NO_BRANCH};
    out.push_back(m);
    m = pl_message{};
    m.type = PL_MSG_BUNCH;
    m.u.bunch = {42, 0, PL_REF_CAMERA, {-500, -500, 9000}, {500, 500, 11000}, {0, 0, 8000}, 12, 0,
                 3, 0, {250, -1800, 700}, {0, 0, 10000}, {600, 450, 300}, {10000, 0, 0}, {0, 10000, 0}};
    out.push_back(m);
    return out;
}

Bytes serialFrame(const pl_message& m, std::uint8_t seq) {
    Bytes out(PL_SERIAL_MAX_FRAME);
    const int n = pl_serial_encode(&m, seq, out.data(), out.size());
    out.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
    return out;
}

// can_link's record: [flags, id lo, id hi, length, data].
void appendCanRecord(Bytes& out, const pl_can_frame& f, bool extended = false) {
    out.push_back(static_cast<std::uint8_t>((f.fd ? 1 : 0) | (extended ? 2 : 0)));
    out.push_back(static_cast<std::uint8_t>(f.id & 0xFF));
    out.push_back(static_cast<std::uint8_t>(f.id >> 8));
    if (extended) {
        out.push_back(0);
        out.push_back(0);
    }
    out.push_back(f.length);
    out.insert(out.end(), f.data, f.data + f.length);
}

Bytes canRecords(const pl_message& m, int fd) {
    pl_can_frame frames[PL_MAX_GROUPS];
    const int n = pl_can_encode(&m, 3, PL_CAN_DEFAULT_BASE_ID, fd, frames, PL_MAX_GROUPS);
    Bytes out;
    for (int i = 0; i < n; ++i) appendCanRecord(out, frames[i]);
    return out;
}

void protocolSeeds() {
    int i = 0;
    for (const pl_message& m : everyType()) {
        // protocol_decoder: mode byte (0 payload, 1 serial, 2 CAN) then the input of that mode.
        Bytes payload = {0, m.type};
        std::uint8_t buf[PL_MAX_PAYLOAD];
        const int n = pl_encode_payload(&m, buf, sizeof buf);
        payload.insert(payload.end(), buf, buf + n);
        put("protocol_decoder", "payload-" + std::to_string(i), payload);
        Bytes serial = {1};
        const Bytes frame = serialFrame(m, static_cast<std::uint8_t>(i));
        serial.insert(serial.end(), frame.begin(), frame.end());
        put("protocol_decoder", "serial-" + std::to_string(i), serial);
        for (int fd = 0; fd < 2; ++fd) {
            Bytes can = {2};
            const Bytes r = canRecords(m, fd);
            can.insert(can.end(), r.begin(), r.end());
            put("protocol_decoder", std::string(fd ? "canfd-" : "can-") + std::to_string(i), can);
        }
        ++i;
    }
    // Broken: a flipped CRC, an overlong frame, a reserved byte set.
    Bytes bad = {1};
    Bytes f = serialFrame(everyType()[5], 9);
    f[f.size() - 2] ^= 0x01;
    bad.insert(bad.end(), f.begin(), f.end());
    put("protocol_decoder", "serial-bad-crc", bad);
    Bytes reserved = {0, PL_MSG_FRAME};
    std::uint8_t buf[PL_MAX_PAYLOAD];
    const int n = pl_encode_payload(&everyType()[4], buf, sizeof buf);
    reserved.insert(reserved.end(), buf, buf + n);
    reserved.back() = 0x80;
    put("protocol_decoder", "payload-reserved-set", reserved);
}

void serialLinkSeeds() {
    // Valid commands, an unknown one, a bad argument, a non-command message, garbage, a flood.
    Bytes all;
    const pl_message cmds[] = {command(PL_CMD_TRIGGER, 0, 1),     command(PL_CMD_SELECT_PROFILE, 1, 2),
                               command(PL_CMD_PAUSE, 0, 3),       command(PL_CMD_RESUME, 0, 4),
                               command(PL_CMD_CLEAR_FAULTS, 0, 5), command(PL_CMD_PING, 0, 6),
                               command(PL_CMD_SURVEY, 0, 7)};
    int i = 0;
    for (const pl_message& m : cmds) {
        const Bytes f = serialFrame(m, static_cast<std::uint8_t>(i));
        put("serial_link", "command-" + std::to_string(m.u.command.command), f);
        all.insert(all.end(), f.begin(), f.end());
        ++i;
    }
    put("serial_link", "all-commands", all);
    put("serial_link", "unknown-command", serialFrame(command(0x7F, 0, 8), 1));
    put("serial_link", "bad-profile", serialFrame(command(PL_CMD_SELECT_PROFILE, 0xEE, 9), 1));
    put("serial_link", "bad-argument", serialFrame(command(PL_CMD_TRIGGER, 3, 10), 1));
    put("serial_link", "not-a-command", serialFrame(everyType()[3], 1));
    Bytes garbage = {0x13, 0x37, 0x00, 0xFF, 0xFE, 0x00, 0x02, 0x01, 0x00};
    const Bytes ping = serialFrame(command(PL_CMD_PING, 0, 11), 2);
    garbage.insert(garbage.end(), ping.begin(), ping.end());
    put("serial_link", "garbage-then-ping", garbage);
    Bytes flood(600, 0x55);
    flood.push_back(0);
    flood.insert(flood.end(), ping.begin(), ping.end());
    put("serial_link", "flood-then-ping", flood);
}

void canLinkSeeds() {
    Bytes all;
    for (std::uint8_t code = PL_CMD_TRIGGER; code <= PL_CMD_SURVEY; ++code) {
        const pl_message m = command(code, code == PL_CMD_SELECT_PROFILE ? 6 : 0, code);
        const Bytes classic = canRecords(m, 0);
        put("can_link", "command-" + std::to_string(code), classic);
        put("can_link", "command-fd-" + std::to_string(code), canRecords(m, 1));
        all.insert(all.end(), classic.begin(), classic.end());
    }
    put("can_link", "all-commands", all);
    put("can_link", "unknown-command", canRecords(command(0x40, 0, 1), 0));
    put("can_link", "line-multi-frame", canRecords(everyType()[5], 0));
    // The same command on an extended identifier (another node's) and a foreign identifier.
    pl_can_frame frames[PL_MAX_GROUPS];
    pl_can_encode(&everyType()[1], 1, PL_CAN_DEFAULT_BASE_ID, 0, frames, PL_MAX_GROUPS);
    Bytes ext;
    appendCanRecord(ext, frames[0], true);
    frames[0].id = 0x123;
    appendCanRecord(ext, frames[0]);
    put("can_link", "extended-and-foreign", ext);
}

void candumpSeeds() {
    std::string text;
    int i = 0;
    for (const pl_message& m : everyType()) {
        for (int fd = 0; fd < 2; ++fd) {
            pl_can_frame frames[PL_MAX_GROUPS];
            const int n = pl_can_encode(&m, 1, PL_CAN_DEFAULT_BASE_ID, fd, frames, PL_MAX_GROUPS);
            for (int k = 0; k < n; ++k) {
                pickline::CanFrame f;
                f.id = frames[k].id;
                f.fd = frames[k].fd != 0;
                f.length = frames[k].length;
                std::memcpy(f.data, frames[k].data, f.length);
                char line[192];
                const std::size_t len = pickline::formatCandumpLine(f, 1700000000123456LL + i, "can0", line, sizeof line);
                text.append(line, len);
                ++i;
            }
        }
    }
    putText("candump_line", "every-type.log", text);
    putText("candump_line", "extended-and-remote.log",
            "(1700000000.000001) vcan0 12345678#DEADBEEF\n(1700000000.000002) can1 301#R\n"
            "(1700000000.000003) can0 7FF#\n");
    putText("candump_line", "broken.log",
            "(1700000000.00001) can0 301#00\n(99999999999999.000000) can0 301#0102\n"
            "(1.000000) can0 800#00\n(1.000000) can0 325##1000102\n(1.000000) interface-too-long 301#00\n");
}

void textSeeds(const fs::path& source) {
    const std::string hostToml = readFile(source / "board/host-replay/pickline.toml");
    putText("config", "host-replay.toml", hostToml);
    putText("config", "generic-aarch64.toml", readFile(source / "board/generic-aarch64/pickline.toml"));
    putText("config", "truncated.toml", hostToml.substr(0, hostToml.size() / 2));
    putText("config", "litchi-section.toml",
            "[camera]\nsource = \"replay\"\nreplay_dir = \"scene\"\n[link]\nkind = \"serial\"\n"
            "serial_device = \"/dev/ttyUSB0\"\nserial_baud = 921600\n[litchi_branch]\n"
            "geometry = \"depth_aligned\"\ncore_rule = \"at_least\"\nmax_k = 60\nknn_cell_mm = 25.5\n");
    putText("config", "wrong-types.toml",
            "[limits]\nmax_lines = \"many\"\nmax_points = -1\n[camera]\nsource = 3\n[nope]\nx = 1\n");

    const std::string manifest = readFile(source / "scenes/litchi-kinect-v2/manifest.json");
    // The first two frames only: the same structure in under 1 KB.
    const std::size_t third = manifest.find("{", manifest.find("\"index\": 2") - 40);
    std::string small = manifest.substr(0, manifest.rfind("}", third) + 1) + "\n  ]\n}\n";
    putText("replay_manifest", "two-frames.json", small);
    putText("replay_manifest", "truncated.json", small.substr(0, small.size() / 2));
    putText("replay_manifest", "newer-version.json",
            "{\"format\": \"pickline-replay\", \"version\": 2, \"crop\": \"litchi\", \"sensor\": \"x\", "
            "\"view\": \"far\", \"generator\": \"\", \"calibration\": \"c.json\", \"frames\": []}");
    putText("replay_manifest", "decreasing-time.json",
            "{\"format\": \"pickline-replay\", \"version\": 1, \"crop\": \"guava\", \"sensor\": \"d435i\", "
            "\"view\": \"close\", \"generator\": \"g\", \"calibration\": \"c.json\", \"frames\": ["
            "{\"index\": 0, \"t_us\": 5, \"colour\": \"a.png\", \"depth\": \"b.png\"},"
            "{\"index\": 1, \"t_us\": 5, \"colour\": \"a.png\", \"depth\": \"b.png\", \"truth\": \"\"}]}");

    const std::string calibration = readFile(source / "scenes/litchi-kinect-v2/calibration.json");
    putText("replay_calibration", "kinect-v2.json", calibration);
    putText("replay_calibration", "d435i.json", readFile(source / "scenes/guava-d435i/calibration.json"));
    putText("replay_calibration", "truncated.json", calibration.substr(0, calibration.size() * 2 / 3));
    std::string skewed = calibration;
    const std::size_t r = skewed.find("\"rotation\"");
    if (r != std::string::npos) skewed.replace(skewed.find("1.0", r), 3, "1e308");
    putText("replay_calibration", "bad-rotation.json", skewed);

    // Truth: a few objects of each kind from a generated frame of each crop (one object per
    // line in the generator's files), closed into a valid file.
    for (const char* scene : {"litchi-kinect-v2", "guava-d435i", "citrus-d435i"}) {
        const std::string truth = readFile(source / "scenes" / scene / "frames/000000.truth.json");
        std::string head = truth.substr(0, truth.find('\n') + 1);
        std::string objects;
        int taken[4] = {};
        const char* kinds[4] = {"\"branch\"", "\"fruit\"", "\"bunch\"", "\"stem_bifurcation\""};
        std::size_t at = head.size();
        while (at < truth.size()) {
            const std::size_t end = truth.find('\n', at);
            std::string line = truth.substr(at, end == std::string::npos ? std::string::npos : end - at);
            at = end == std::string::npos ? truth.size() : end + 1;
            for (int k = 0; k < 4; ++k) {
                if (line.find(kinds[k]) == std::string::npos || taken[k] == 2) continue;
                ++taken[k];
                if (!line.empty() && line.back() == ',') line.pop_back();
                objects += (objects.empty() ? "" : ",\n") + line;
                break;
            }
        }
        const std::string text = head + objects + "\n]}\n";
        putText("truth", std::string(scene) + ".json", text);
        if (std::string(scene) == "litchi-kinect-v2") putText("truth", "truncated.json", text.substr(0, text.size() / 2));
    }
    putText("truth", "kinds.json",
            "{\"frame\": 3, \"objects\": [{\"id\": 20, \"kind\": \"bunch\", \"box_min_mm\": [0,0,0], "
            "\"box_max_mm\": [1,2,3], \"fruits\": [7, 8], \"approach_mm\": [0, 0, 500]}, "
            "{\"id\": 30, \"kind\": \"stem_bifurcation\", \"centre_mm\": [1,2,3], \"bunch\": 20}, "
            "{\"id\": 31, \"kind\": \"leaf\"}]}");

    putText("targets_file", "litchi.jsonl",
            "{\"frame\": 0, \"t_us\": 0, \"profile\": \"litchi_branch\", \"status\": \"ok\", \"lines\": "
            "[{\"id\": 0, \"p0_mm\": [1.0, 2.0, 900.0], \"p1_mm\": [3.0, -40.0, 910.0], "
            "\"picking_point_mm\": [3.0, -40.0, 910.0], \"direction\": [0.05, -0.99, 0.2], "
            "\"confidence\": 0.81, \"support\": 143}], \"stage_us\": {\"registration\": 812, \"total\": 9000}}\n"
            "{\"frame\": 1, \"t_us\": 33333, \"profile\": \"litchi_branch\", \"status\": \"error\", "
            "\"error\": \"depth frame 512x424 expected, got 640x480\", \"stage_us\": {}}\n");
    putText("targets_file", "fruits-bunches.jsonl",
            "{\"frame\": 2, \"t_us\": 66666, \"profile\": \"bunch_survey\", \"status\": \"ok\", \"fruits\": "
            "[{\"id\": 0, \"centre_mm\": [0, 0, 800], \"radius_mm\": 17.0, \"pose\": [0, 0, -1], \"branch\": 0, "
            "\"confidence\": 0.93}], \"bunches\": [{\"id\": 0, \"box_min_mm\": [0,0,0], \"box_max_mm\": [1,1,1], "
            "\"fruit_count\": 12, \"order\": 0, \"approach_mm\": [0,0,100]}]}\n"
            "{\"frame\": 2, \"t_us\": 66666, \"profile\": \"x\", \"status\": \"ok\"}\n");
}

void pngSeeds() {
    const fs::path tmp = fs::temp_directory_path() / "pickline-fuzz-seeds.png";
    const int w = 24, h = 16;
    std::vector<pickline::Rgb8> colour(static_cast<std::size_t>(w * h));
    std::vector<std::uint8_t> grey(static_cast<std::size_t>(w * h));
    std::vector<std::uint16_t> depth(static_cast<std::size_t>(w * h));
    for (int i = 0; i < w * h; ++i) {
        colour[static_cast<std::size_t>(i)] = {static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(i * 3),
                                               static_cast<std::uint8_t>(255 - i)};
        grey[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(i % pickline::kLabelCount);
        depth[static_cast<std::size_t>(i)] = static_cast<std::uint16_t>(i % 7 == 0 ? 0 : 550 + i);
    }
    (void)pickline::writePngRgb8(tmp.c_str(), pickline::ConstColourView::packed(colour.data(), w, h));
    const Bytes rgb = readBytes(tmp);
    put("png", "colour.png", rgb);
    (void)pickline::writePngGrey8(tmp.c_str(), pickline::ConstLabelView::packed(grey.data(), w, h));
    put("png", "labels.png", readBytes(tmp));
    (void)pickline::writePngGrey16(tmp.c_str(), pickline::ConstGrey16View::packed(depth.data(), w, h));
    const Bytes d = readBytes(tmp);
    put("png", "depth.png", d);
    put("png", "depth-truncated.png", Bytes(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2)));
    Bytes flipped = rgb;
    flipped[flipped.size() / 2] ^= 0xFF;
    put("png", "colour-corrupt.png", flipped);
    fs::remove(tmp);
}

void pipelineSeeds() {
    // [setup][mode 1][strokes]: a twig from the upper left down to a fruit bunch, at 900 mm.
    auto strokes = [](std::uint8_t setup) {
        Bytes b = {setup, 1};
        const Bytes twig = {pickline::kLabelTwig, 60, 30, 90, 150, 3, 900 >> 8, 900 & 0xFF};
        const Bytes twig2 = {pickline::kLabelTwig, 170, 40, 160, 160, 2, 880 >> 8, 880 & 0xFF};
        const Bytes fruit = {pickline::kLabelFruit, 90, 170, 92, 172, 14, 890 >> 8, 890 & 0xFF};
        const Bytes fruit2 = {pickline::kLabelFruit, 160, 180, 161, 181, 12, 870 >> 8, 870 & 0xFF};
        const Bytes branch = {pickline::kLabelTwig, 10, 20, 250, 25, 9, 950 >> 8, 950 & 0xFF};
        for (const Bytes* s : {&branch, &twig, &twig2, &fruit, &fruit2}) b.insert(b.end(), s->begin(), s->end());
        return b;
    };
    for (std::uint8_t setup = 0; setup < 9; ++setup) put("pipeline", "strokes-" + std::to_string(setup), strokes(setup));
    Bytes raw = {1, 0};
    for (int i = 0; i < 2000; ++i) raw.push_back(static_cast<std::uint8_t>((i * 37) & 0xFF));
    put("pipeline", "raw-depth", raw);
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: pickline_fuzz_seeds OUT_DIR (run from the source root)\n");
        return 2;
    }
    gOut = argv[1];
    protocolSeeds();
    serialLinkSeeds();
    canLinkSeeds();
    candumpSeeds();
    textSeeds(fs::current_path());
    pngSeeds();
    pipelineSeeds();
    std::printf("seeds written under %s\n", gOut.c_str());
    return 0;
}
