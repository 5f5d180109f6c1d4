// The settings every `gust bench` benchmark takes (docs/benchmarks.md).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace gust::bench {

struct BenchOptions {
    std::string out_dir;  // where the CSV files, plots and summaries go; created if missing
    /// A seconds-long smoke configuration (CTest): fewer step sizes, steps and repeats, small N.
    /// Checks the same invariants; its timings mean nothing.
    bool quick = false;
    /// Timed runs per measurement after one warm-up run; the median is reported. 0: the
    /// benchmark's default (7 for accuracy and throughput, 1 in quick mode).
    int repeats = 0;
    /// Throughput particle counts; empty: 10k, 100k, 1M, 10M (1k and 10k in quick mode). The
    /// implicit benchmark's cloths (about these counts); empty: 400, 10k, 100k.
    std::vector<std::size_t> sizes;
    /// Throughput scenes (throughput_scenes()); empty: all of them.
    std::vector<std::string> scenes;
    /// Accuracy problems (accuracy_problem_names()); empty: all of them.
    std::vector<std::string> problems;
    /// Accuracy: particles in each problem's batch; 0: kDefaultBatch (64).
    std::size_t batch = 0;
    /// Throughput thread counts (WorldSettings::threads); empty: 1 and 2.
    std::vector<unsigned> threads;
    bool plots = true;    // draw the PNG plots with gnuplot (when it is on PATH)
    bool verbose = true;  // progress and the summary tables on stdout
};

/// Exit codes, as the command-line contract gives them (DESIGN.md).
enum BenchStatus : int {
    kBenchOk = 0,
    kBenchIoFailure = 1,
    kBenchBadUsage = 2,
};

}  // namespace gust::bench
