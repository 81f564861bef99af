// A serial line through termios: raw 8N1, no flow control, non-blocking with poll() timeouts.
// Used for the link to the end-effector controller and by the protocol monitor; works the same on
// a UART, a USB serial adapter or a pseudo-terminal.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "algorithms/core/error.hpp"

namespace pickline {

class SerialPort {
public:
    SerialPort() noexcept = default;
    ~SerialPort();
    SerialPort(SerialPort&& other) noexcept;
    SerialPort& operator=(SerialPort&& other) noexcept;
    SerialPort(const SerialPort&) = delete;
    SerialPort& operator=(const SerialPort&) = delete;

    // Opens and configures `path`. Baud rates from 1200 to 4000000 that termios names.
    static Expected<SerialPort> open(const char* path, int baud) noexcept;
    // Takes an already open descriptor (a pty end in tests); configures it the same way.
    static Expected<SerialPort> adopt(int fd, int baud, const char* name) noexcept;

    // Writes every byte or fails: kTimeout when the line stays full for `timeout_ms`,
    // kDevice (errno kept) when the peer is gone.
    Status writeAll(std::span<const std::uint8_t> bytes, int timeout_ms) noexcept;
    // Reads what is there, waiting up to `timeout_ms` for the first byte; 0 bytes on timeout.
    Expected<std::size_t> read(std::span<std::uint8_t> out, int timeout_ms) noexcept;

    bool isOpen() const noexcept { return fd_ >= 0; }
    int fd() const noexcept { return fd_; }
    void close() noexcept;

private:
    explicit SerialPort(int fd) noexcept : fd_(fd) {}
    int fd_ = -1;
};

}  // namespace pickline
