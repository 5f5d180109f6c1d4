// CSV output for the benchmarks: a header, rows of numbers and names, written under a
// temporary name and renamed into place on commit(), so a CSV file that exists is whole.
#pragma once

#include <cstdio>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

namespace gust::bench {

/// One field of a row: a name, or a number printed with round-trip precision (%.17g; `inf`,
/// `-inf` and `nan` where not finite).
class CsvField {
public:
    CsvField(std::string_view text) : text_(text) {}                 // NOLINT: implicit on purpose
    CsvField(const char* text) : text_(text) {}                      // NOLINT
    CsvField(const std::string& text) : text_(text) {}               // NOLINT
    CsvField(double value);                                          // NOLINT
    CsvField(int value) : text_(std::to_string(value)) {}            // NOLINT
    CsvField(unsigned long value) : text_(std::to_string(value)) {}  // NOLINT
    CsvField(unsigned long long value) : text_(std::to_string(value)) {}  // NOLINT
    const std::string& text() const { return text_; }

private:
    std::string text_;
};

class CsvWriter {
public:
    /// Opens `path` (through a temporary file next to it) and writes the header line.
    CsvWriter(std::string path, std::initializer_list<std::string_view> columns);
    ~CsvWriter();
    CsvWriter(const CsvWriter&) = delete;
    CsvWriter& operator=(const CsvWriter&) = delete;

    /// False when the file could not be created (error() says why).
    bool ok() const { return file_ != nullptr || committed_; }
    const std::string& error() const { return error_; }
    const std::string& path() const { return path_; }

    /// Appends a row; it must have one field per column (asserted).
    void row(std::initializer_list<CsvField> fields);
    /// Flushes, closes and renames into place. False on a write error (error() says why).
    [[nodiscard]] bool commit();

private:
    std::string path_;
    std::string temp_;
    std::size_t columns_ = 0;
    std::FILE* file_ = nullptr;
    bool committed_ = false;
    std::string error_;
};

/// The rows of a CSV file as strings (the first row is the header); empty when unreadable.
/// For the smoke tests and the summaries; no quoting (gust's CSV files need none).
std::vector<std::vector<std::string>> read_csv(const std::string& path);

/// Creates `dir` and its parents if missing. False (with the reason in `error`) on failure.
bool make_directories(const std::string& dir, std::string& error);

}  // namespace gust::bench
