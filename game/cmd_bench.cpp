// `gust bench`: the benchmarks of docs/benchmarks.md (DESIGN.md, "The command-line contract").
//
//   gust bench accuracy|stability|throughput|implicit --out DIR [--quick] [--repeats N]
//              [--sizes N,N,...] [--scenes A,B,...] [--threads N,N,...] [--no-plots] [--quiet]
//
// Exit codes: 0 done; 1 an output file could not be written; 2 bad usage.
#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "bench/accuracy_bench.h"
#include "bench/accuracy_problem.h"
#include "bench/bench_options.h"
#include "bench/implicit_bench.h"
#include "bench/stability_bench.h"
#include "bench/throughput_bench.h"
#include "game/commands.h"

namespace gust::game {
namespace {

struct BenchCommand {
    std::string which;
    bench::BenchOptions options;
    bool no_plots = false;
    bool quiet = false;
};

}  // namespace

void register_bench(CLI::App& app, std::function<int()>& run) {
    auto command = std::make_shared<BenchCommand>();
    CLI::App* sub = app.add_subcommand(
        "bench", "Benchmarks: run time against error, stability limits, throughput (CSV + plots)");
    sub->add_option("benchmark", command->which, "accuracy, stability, throughput or implicit")
        ->required()
        ->check(CLI::IsMember({"accuracy", "stability", "throughput", "implicit"}));
    sub->add_option("--out", command->options.out_dir, "Directory for the CSV files and plots")
        ->required();
    sub->add_flag("--quick", command->options.quick,
                  "Seconds-long smoke configuration (its timings mean nothing)");
    sub->add_option("--repeats", command->options.repeats,
                    "Timed runs per measurement after a warm-up (default 7; 1 with --quick)")
        ->check(CLI::Range(1, 1000));
    sub->add_option("--sizes", command->options.sizes,
                    "Throughput and implicit particle counts (default 10000,100000,1000000,"
                    "10000000; implicit: 400,10000,100000, at most 1000000)")
        ->delimiter(',')
        ->check(CLI::Range(std::size_t{1}, std::size_t{100000000}));
    sub->add_option("--scenes", command->options.scenes,
                    "Throughput scenes (default gravity_only,fountain,tornado,cloth,collisions)")
        ->delimiter(',')
        ->check(CLI::IsMember(bench::throughput_scenes()));
    sub->add_option("--problems", command->options.problems,
                    "Accuracy problems (default: all of them)")
        ->delimiter(',')
        ->check(CLI::IsMember(bench::accuracy_problem_names()));
    sub->add_option("--batch", command->options.batch,
                    "Accuracy: particles in each problem's batch (default 64)")
        ->check(CLI::Range(std::size_t{2}, std::size_t{16384}));
    sub->add_option("--threads", command->options.threads, "Throughput thread counts (default 1,2)")
        ->delimiter(',')
        ->check(CLI::Range(1u, 256u));
    sub->add_flag("--no-plots", command->no_plots, "Write the CSV files only");
    sub->add_flag("--quiet", command->quiet, "No progress or summary on stdout");
    sub->callback([command, &run] {
        run = [command] {
            bench::BenchOptions o = command->options;
            o.plots = !command->no_plots;
            o.verbose = !command->quiet;
            if (command->which == "accuracy")
                return bench::run_accuracy(o);
            if (command->which == "stability")
                return bench::run_stability(o);
            if (command->which == "implicit")
                return bench::run_implicit(o);
            return bench::run_throughput(o);
        };
    });
}

}  // namespace gust::game
