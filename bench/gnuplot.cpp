#include "bench/gnuplot.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string_view>

extern char** environ;

namespace gust::bench {

std::string find_gnuplot() {
    const char* path = std::getenv("PATH");
    if (path == nullptr)
        return {};
    std::string_view rest(path);
    while (true) {
        const std::size_t colon = rest.find(':');
        const std::string_view dir = rest.substr(0, colon);  // empty: the current directory
        std::string candidate(dir.empty() ? std::string_view(".") : dir);
        candidate += "/gnuplot";
        if (::access(candidate.c_str(), X_OK) == 0)
            return candidate;
        if (colon == std::string_view::npos)
            return {};
        rest.remove_prefix(colon + 1);
    }
}

std::string run_gnuplot(const std::string& script) {
    const std::string exe = find_gnuplot();
    if (exe.empty())
        return "gnuplot not found on PATH (Debian: apt-get install gnuplot-nox)";
    std::string arg0 = exe;
    std::string arg1 = script;
    char* argv[] = {arg0.data(), arg1.data(), nullptr};
    pid_t pid = 0;
    const int spawned = ::posix_spawn(&pid, exe.c_str(), nullptr, nullptr, argv, environ);
    if (spawned != 0)
        return "cannot start " + exe + ": " + std::strerror(spawned);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0) {
        if (errno != EINTR)
            return "waitpid on gnuplot failed: " + std::string(std::strerror(errno));
    }
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0)
        return {};
    if (WIFEXITED(status))
        return "gnuplot " + script + " exited with status " + std::to_string(WEXITSTATUS(status));
    return "gnuplot " + script + " was killed by signal " + std::to_string(WTERMSIG(status));
}

std::string gnuplot_quote(const std::string& text) {
    std::string out = "'";
    for (char c : text) {
        if (c == '\'')
            out += "''";  // gnuplot's escape for a quote inside single quotes
        else
            out += c;
    }
    return out + "'";
}

}  // namespace gust::bench
