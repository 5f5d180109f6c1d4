// Files of approved values in the source tree (state hashes, golden-image digests) that the
// tests read and that UPDATE_GOLDENS=1 rewrites (tests/README.md).
//
// CTest runs each test case as its own process, several at a time, and many of them record into
// one file. Every read-modify-write therefore holds an exclusive flock(2) on the file itself, and
// every read a shared one, so that no update is lost and no reader sees half a file. The file is
// rewritten in place (not renamed) because the lock belongs to the inode.
#pragma once

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cerrno>
#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>

namespace gust::test {

/// True when the environment asks the tests to rewrite what they compare against. Under CI=true
/// the request fails the test instead: CI checks the committed values and never rewrites them
/// (a rewrite there would pass whatever the code computes).
inline bool update_goldens() {
    const char* v = std::getenv("UPDATE_GOLDENS");
    if (v == nullptr || std::strcmp(v, "1") != 0)
        return false;
    if (const char* ci = std::getenv("CI"); ci != nullptr && std::strcmp(ci, "true") == 0)
        FAIL(
            "UPDATE_GOLDENS=1 with CI=true: CI compares against the committed goldens and "
            "hashes and never rewrites them; re-bless on a workstation (tests/README.md)");
    return true;
}

/// "0x" and 16 lower-case hex digits.
inline std::string hex64(std::uint64_t v) {
    char text[24];
    std::snprintf(text, sizeof text, "0x%016" PRIx64, v);
    return text;
}

/// Parses what hex64 writes; nullopt for anything else.
inline std::optional<std::uint64_t> parse_hex64(const std::string& text) {
    if (text.size() != 18 || text[0] != '0' || text[1] != 'x')
        return std::nullopt;
    std::uint64_t v = 0;
    for (std::size_t i = 2; i < text.size(); ++i) {
        const char c = text[i];
        const int d = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
        if (d < 0)
            return std::nullopt;
        v = v << 4 | std::uint64_t(d);
    }
    return v;
}

namespace detail {

class LockedFile {
public:
    LockedFile(const std::string& path, bool exclusive) : path_(path) {
        fd_ = ::open(path.c_str(), exclusive ? O_RDWR | O_CREAT : O_RDONLY, 0644);
        if (fd_ < 0) {
            if (!exclusive && errno == ENOENT)
                return;  // a missing file reads as empty
            throw std::runtime_error(path + ": error: cannot open: " + std::strerror(errno));
        }
        if (::flock(fd_, exclusive ? LOCK_EX : LOCK_SH) != 0)
            throw std::runtime_error(path + ": error: cannot lock: " + std::strerror(errno));
    }
    ~LockedFile() {
        if (fd_ >= 0)
            ::close(fd_);  // releases the lock
    }
    LockedFile(const LockedFile&) = delete;
    LockedFile& operator=(const LockedFile&) = delete;

    std::string read() const {
        std::string text;
        if (fd_ < 0)
            return text;
        char buffer[4096];
        for (off_t offset = 0;;) {
            const ssize_t n = ::pread(fd_, buffer, sizeof buffer, offset);
            if (n < 0)
                throw std::runtime_error(path_ + ": error: cannot read: " + std::strerror(errno));
            if (n == 0)
                break;
            text.append(buffer, std::size_t(n));
            offset += n;
        }
        return text;
    }

    void write(const std::string& text) const {
        if (::ftruncate(fd_, 0) != 0)
            throw std::runtime_error(path_ + ": error: cannot truncate: " + std::strerror(errno));
        for (std::size_t done = 0; done < text.size();) {
            const ssize_t n = ::pwrite(fd_, text.data() + done, text.size() - done, off_t(done));
            if (n <= 0)
                throw std::runtime_error(path_ + ": error: cannot write: " + std::strerror(errno));
            done += std::size_t(n);
        }
        if (::fsync(fd_) != 0)
            throw std::runtime_error(path_ + ": error: cannot sync: " + std::strerror(errno));
    }

private:
    std::string path_;
    int fd_ = -1;
};

}  // namespace detail

/// The file's text under a shared lock; "" when it does not exist.
inline std::string read_approved(const std::string& path) {
    return detail::LockedFile(path, false).read();
}

/// Replaces the file's text by edit(old text) under an exclusive lock; creates a missing file.
inline void rewrite_approved(const std::string& path,
                             const std::function<std::string(const std::string&)>& edit) {
    const detail::LockedFile file(path, true);
    file.write(edit(file.read()));
}

}  // namespace gust::test
