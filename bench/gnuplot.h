// Plots through gnuplot (Debian gnuplot-nox), run as a subprocess on a script the benchmark
// writes next to its data. The CSV files never depend on it: without gnuplot the benchmarks
// say so and still write every CSV.
#pragma once

#include <string>

namespace gust::bench {

/// The gnuplot executable found on PATH; empty when there is none.
std::string find_gnuplot();

/// Runs `gnuplot script` with the working directory unchanged. Returns an empty string on
/// success, else why it failed (not found, could not start, exit status).
std::string run_gnuplot(const std::string& script);

/// Quotes a string for a gnuplot script (single quotes; no escapes are interpreted).
std::string gnuplot_quote(const std::string& text);

}  // namespace gust::bench
