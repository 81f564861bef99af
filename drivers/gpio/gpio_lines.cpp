#include "drivers/gpio/gpio_lines.hpp"

#include <cerrno>
#include <ctime>
#include <new>

#if defined(PICKLINE_HAVE_GPIOD_V1)
#include <gpiod.h>
#endif

namespace pickline {

#if defined(PICKLINE_HAVE_GPIOD_V1)

namespace {

class GpiodV1Lines final : public GpioLines {
public:
    ~GpiodV1Lines() override {
        for (gpiod_line* l : {trigger_, ready_, fault_}) {
            if (l != nullptr) gpiod_line_release(l);
        }
        if (chip_ != nullptr) gpiod_chip_close(chip_);
    }

    Status open(const GpioOptions& o) noexcept {
        chip_ = gpiod_chip_open_lookup(o.chip.c_str());
        if (chip_ == nullptr) {
            return std::unexpected(Error::fromErrno(ErrorCode::kNotFound, errno, "GPIO chip '%s'", o.chip.c_str()));
        }
        if (o.readyLine >= 0) PICKLINE_TRY(requestOutput(o, o.readyLine, "ready", ready_));
        if (o.faultLine >= 0) PICKLINE_TRY(requestOutput(o, o.faultLine, "fault", fault_));
        if (o.triggerLine >= 0) {
            trigger_ = gpiod_chip_get_line(chip_, static_cast<unsigned>(o.triggerLine));
            if (trigger_ == nullptr || gpiod_line_request_rising_edge_events(trigger_, o.consumer) != 0) {
                return std::unexpected(Error::fromErrno(ErrorCode::kDevice, errno, "GPIO %s line %d (trigger)",
                                                        o.chip.c_str(), o.triggerLine));
            }
        }
        return {};
    }

    Status setReady(bool ready) noexcept override { return set(ready_, ready, "ready"); }
    Status setFault(bool fault) noexcept override { return set(fault_, fault, "fault"); }
    bool hasTrigger() const noexcept override { return trigger_ != nullptr; }

    Expected<TriggerWait> waitTrigger(int timeout_ms) noexcept override {
        if (trigger_ == nullptr) return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "no trigger line is wired");
        timespec ts{timeout_ms / 1000, static_cast<long>(timeout_ms % 1000) * 1000000L};
        const int rc = gpiod_line_event_wait(trigger_, &ts);
        if (rc < 0) return std::unexpected(Error::fromErrno(ErrorCode::kDevice, errno, "GPIO trigger wait"));
        if (rc == 0) return TriggerWait::kTimeout;
        gpiod_line_event ev{};
        if (gpiod_line_event_read(trigger_, &ev) != 0) {
            return std::unexpected(Error::fromErrno(ErrorCode::kDevice, errno, "GPIO trigger read"));
        }
        return TriggerWait::kTriggered;
    }

private:
    Status requestOutput(const GpioOptions& o, int offset, const char* what, gpiod_line*& out) noexcept {
        out = gpiod_chip_get_line(chip_, static_cast<unsigned>(offset));
        if (out == nullptr || gpiod_line_request_output(out, o.consumer, 0) != 0) {
            out = nullptr;
            return std::unexpected(Error::fromErrno(ErrorCode::kDevice, errno, "GPIO %s line %d (%s)",
                                                    o.chip.c_str(), offset, what));
        }
        return {};
    }
    static Status set(gpiod_line* line, bool value, const char* what) noexcept {
        if (line == nullptr) return {};
        if (gpiod_line_set_value(line, value ? 1 : 0) != 0) {
            return std::unexpected(Error::fromErrno(ErrorCode::kDevice, errno, "GPIO %s line", what));
        }
        return {};
    }

    gpiod_chip* chip_ = nullptr;
    gpiod_line* trigger_ = nullptr;
    gpiod_line* ready_ = nullptr;
    gpiod_line* fault_ = nullptr;
};

}  // namespace

bool gpioBackendAvailable() noexcept { return true; }

Expected<std::unique_ptr<GpioLines>> openGpioLines(const GpioOptions& options) {
    if (options.chip.empty()) {
        std::unique_ptr<GpioLines> fake(new (std::nothrow) FakeGpioLines());
        if (!fake) return PICKLINE_FAIL(ErrorCode::kCapacity, "GPIO: out of memory at start-up");
        return fake;
    }
    auto lines = std::unique_ptr<GpiodV1Lines>(new (std::nothrow) GpiodV1Lines());
    if (!lines) return PICKLINE_FAIL(ErrorCode::kCapacity, "GPIO: out of memory at start-up");
    PICKLINE_TRY(lines->open(options));
    return std::unique_ptr<GpioLines>(std::move(lines));
}

#else

bool gpioBackendAvailable() noexcept { return false; }

Expected<std::unique_ptr<GpioLines>> openGpioLines(const GpioOptions& options) {
    if (!options.chip.empty()) {
        return PICKLINE_FAIL(ErrorCode::kNotFound,
                             "GPIO chip '%s' configured, but this build has no libgpiod backend",
                             options.chip.c_str());
    }
    std::unique_ptr<GpioLines> fake(new (std::nothrow) FakeGpioLines());
    if (!fake) return PICKLINE_FAIL(ErrorCode::kCapacity, "GPIO: out of memory at start-up");
    return fake;
}

#endif

}  // namespace pickline
