// A small tmpfs for the tests of full and read-only disks, mounted in a mount namespace of the
// test process's own: no other process sees it, and it is gone when the process ends, killed or
// not. Threads and children started after it (the writers, the `gust` under test) see it too.
//
// As root (CAP_SYS_ADMIN) the process unshares its mount namespace; otherwise it first enters a
// user namespace that maps its user to root, where the kernel allows that (and the process has a
// single thread). Where neither works, error() says why: report it with GUST_SKIP, never pass.
#pragma once

#include <fcntl.h>
#include <sched.h>
#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>
#include <utility>

namespace gust::test {

class TmpfsMount {
public:
    /// Mounts a tmpfs of `bytes` at `dir` (created), read-only and empty when `read_only`.
    TmpfsMount(std::filesystem::path dir, std::size_t bytes, bool read_only = false)
        : dir_(std::move(dir)) {
        std::error_code ec;
        std::filesystem::create_directories(dir_, ec);
        if (ec) {
            error_ = "cannot create " + dir_.string() + ": " + ec.message();
            return;
        }
        error_ = enter_private_mount_namespace();
        if (!error_.empty())
            return;
        const std::string options = "size=" + std::to_string(bytes) + ",mode=0755";
        const unsigned long flags = read_only ? MS_RDONLY : 0;
        if (mount("tmpfs", dir_.c_str(), "tmpfs", flags, options.c_str()) != 0) {
            error_ = "mount -t tmpfs -o " + options + " on " + dir_.string() + ": " +
                     std::strerror(errno);
            return;
        }
        mounted_ = true;
    }
    ~TmpfsMount() {
        if (mounted_)
            umount2(dir_.c_str(), MNT_DETACH);
    }
    TmpfsMount(const TmpfsMount&) = delete;
    TmpfsMount& operator=(const TmpfsMount&) = delete;

    /// Empty once mounted; otherwise why not.
    const std::string& error() const { return error_; }
    const std::filesystem::path& path() const { return dir_; }

private:
    static std::string write_proc(const char* path, const std::string& text) {
        const int fd = open(path, O_WRONLY | O_CLOEXEC);
        if (fd < 0)
            return std::string(path) + ": " + std::strerror(errno);
        const bool whole = write(fd, text.data(), text.size()) == ssize_t(text.size());
        const int err = errno;
        close(fd);
        return whole ? std::string() : std::string(path) + ": " + std::strerror(err);
    }

    static std::string enter_private_mount_namespace() {
        if (unshare(CLONE_NEWNS) != 0) {
            if (errno != EPERM)
                return std::string("unshare(CLONE_NEWNS): ") + std::strerror(errno);
            const uid_t uid = geteuid();
            const gid_t gid = getegid();
            if (unshare(CLONE_NEWUSER | CLONE_NEWNS) != 0) {
                return std::string(
                           "unshare(CLONE_NEWNS): Operation not permitted, and "
                           "unshare(CLONE_NEWUSER | CLONE_NEWNS): ") +
                       std::strerror(errno);
            }
            for (const auto& [path, text] :
                 {std::pair{"/proc/self/setgroups", std::string("deny")},
                  std::pair{"/proc/self/uid_map", "0 " + std::to_string(uid) + " 1"},
                  std::pair{"/proc/self/gid_map", "0 " + std::to_string(gid) + " 1"}}) {
                if (std::string why = write_proc(path, text); !why.empty())
                    return why;
            }
        }
        // Mounts made from here on must not propagate back to the namespace we came from.
        if (mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0)
            return std::string("mount --make-rprivate /: ") + std::strerror(errno);
        return {};
    }

    std::filesystem::path dir_;
    std::string error_;
    bool mounted_ = false;
};

}  // namespace gust::test
