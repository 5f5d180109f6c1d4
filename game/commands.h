// The subcommands of the `gust` executable, one file each. Each registers itself on the CLI11
// app and returns the exit code of the command-line contract (DESIGN.md):
// 0 success, 1 runtime or I/O failure, 2 bad scene or usage, 3 simulation became unstable.
#pragma once

#include <functional>

namespace CLI {
class App;
}

namespace gust::game {

enum ExitCode : int {
    kExitOk = 0,
    kExitFailure = 1,
    kExitBadInput = 2,
    kExitUnstable = 3,
};

/// Each adds its subcommand to `app`; when that subcommand is chosen, `run` is set to the
/// function that carries it out and returns the exit code.
void register_simulate(CLI::App& app, std::function<int()>& run);
void register_bench(CLI::App& app, std::function<int()>& run);
/// Only in builds with the renderer (GUST_WITH_RENDER).
void register_run(CLI::App& app, std::function<int()>& run);
void register_compare(CLI::App& app, std::function<int()>& run);

}  // namespace gust::game
