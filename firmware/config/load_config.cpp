// loadConfig: reads the file with plain POSIX calls so that every refusal keeps its errno, then
// parses it with relative paths resolved against the file's own folder.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <string>

#include "firmware/config/config.hpp"

namespace pickline {

namespace {

// Larger than any configuration; parseConfig gives the message for sizes in between.
constexpr off_t kMaxReadBytes = 4 << 20;

class FileDescriptor {
public:
    explicit FileDescriptor(int fd) : fd_(fd) {}
    FileDescriptor(const FileDescriptor&) = delete;
    FileDescriptor& operator=(const FileDescriptor&) = delete;
    ~FileDescriptor() {
        if (fd_ >= 0) {
            ::close(fd_);
        }
    }
    int get() const { return fd_; }

private:
    int fd_;
};

const char* fileKind(mode_t mode) {
    if (S_ISDIR(mode)) return "a directory";
    if (S_ISFIFO(mode)) return "a FIFO";
    if (S_ISCHR(mode)) return "a character device";
    if (S_ISBLK(mode)) return "a block device";
    if (S_ISSOCK(mode)) return "a socket";
    return "not a regular file";
}

Expected<std::string> readWhole(int fd, const char* path, off_t size) {
    std::string text(static_cast<std::size_t>(size), '\0');
    std::size_t done = 0;
    while (done < text.size()) {
        const ssize_t n = ::read(fd, text.data() + done, text.size() - done);
        if (n < 0 && errno == EINTR) {
            continue;
        }
        if (n < 0) {
            return std::unexpected(
                Error::fromErrno(ErrorCode::kIo, errno, "%s: cannot read", path));
        }
        if (n == 0) {
            break;  // shrank while reading: parse what is there
        }
        done += static_cast<std::size_t>(n);
    }
    text.resize(done);
    return text;
}

Expected<std::string> readConfigFile(const char* path) {
    // O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused below.
    const FileDescriptor fd(::open(path, O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY));
    if (fd.get() < 0) {
        const int e = errno;
        const ErrorCode code = e == ENOENT ? ErrorCode::kNotFound : ErrorCode::kIo;
        return std::unexpected(Error::fromErrno(code, e, "%s: cannot open configuration", path));
    }
    struct stat st {};
    if (::fstat(fd.get(), &st) != 0) {
        return std::unexpected(Error::fromErrno(ErrorCode::kIo, errno, "%s: cannot stat", path));
    }
    if (!S_ISREG(st.st_mode)) {
        const int e = S_ISDIR(st.st_mode) ? EISDIR : EINVAL;
        return std::unexpected(Error::fromErrno(ErrorCode::kIo, e,
                                                "%s: is %s; give the configuration file itself",
                                                path, fileKind(st.st_mode)));
    }
    if (st.st_size > kMaxReadBytes) {
        return PICKLINE_FAIL(ErrorCode::kFormat,
                             "%s: %lld bytes is too large for a configuration file", path,
                             static_cast<long long>(st.st_size));
    }
    return readWhole(fd.get(), path, st.st_size);
}

}  // namespace

Expected<Config> loadConfig(const char* path, std::span<const SectionBinding> sections) {
    if (path == nullptr || path[0] == '\0') {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "no configuration file given");
    }
    const auto text = readConfigFile(path);
    if (!text) {
        return std::unexpected(text.error());
    }
    const std::string folder = std::filesystem::path(path).parent_path().string();
    ParseOptions options;
    options.baseDir = folder;
    options.sections = sections;
    return parseConfig(*text, path, options);
}

Expected<Config> loadConfig(const char* path) {
    return loadConfig(path, {});
}

}  // namespace pickline
