// Runs the real `gust` executable in tests: a child process with its exit code and output.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace gust::test {

struct ProcessResult {
    int exit_code = -1;  // -1 when the process did not exit normally
    std::string output;  // stdout and stderr together
};

/// Starts argv[0] with argv, stdout and stderr to `log`; returns the pid, or -1.
inline pid_t spawn_process(const std::vector<std::string>& argv, const std::string& log) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    std::vector<char*> args;
    for (const std::string& a : argv)
        args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    pid_t pid = -1;
    if (posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ) != 0)
        pid = -1;
    posix_spawn_file_actions_destroy(&actions);
    return pid;
}

inline std::string read_text(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

/// Runs to completion.
inline ProcessResult run_process(const std::vector<std::string>& argv) {
    char log[] = "/tmp/gust_test_log_XXXXXX";
    const int fd = mkstemp(log);
    if (fd >= 0)
        close(fd);
    ProcessResult result;
    const pid_t pid = spawn_process(argv, log);
    if (pid > 0) {
        int status = 0;
        waitpid(pid, &status, 0);
        if (WIFEXITED(status))
            result.exit_code = WEXITSTATUS(status);
    }
    result.output = read_text(log);
    std::remove(log);
    return result;
}

}  // namespace gust::test
