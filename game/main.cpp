// gust: the command-line front end (DESIGN.md, "The command-line contract").
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <functional>

#include "game/commands.h"
#include "gust/isa.h"

int main(int argc, char** argv) {
    CLI::App app{"gust: a particle-dynamics engine and headless game-loop demo"};
    app.require_subcommand(1);
    std::function<int()> run;
    gust::game::register_simulate(app, run);
    gust::game::register_bench(app, run);
#ifdef GUST_WITH_RENDER
    gust::game::register_run(app, run);
    gust::game::register_compare(app, run);
#endif
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        app.exit(e);
        return gust::game::kExitBadInput;
    }
    // Before any work: a GUST_ISA this build or CPU cannot honour is bad input.
    const gust::IsaChoice isa = gust::choose_isa(std::getenv("GUST_ISA"));
    if (!isa.error.empty()) {
        std::fprintf(stderr, "gust: error: %s\n", isa.error.c_str());
        return gust::game::kExitBadInput;
    }
    return run ? run() : gust::game::kExitBadInput;
}
