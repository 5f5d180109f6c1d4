#include "bench/csv_writer.h"

#include <unistd.h>
#include <cassert>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace gust::bench {

CsvField::CsvField(double value) {
    if (std::isnan(value)) {
        text_ = "nan";
    } else if (std::isinf(value)) {
        text_ = value > 0 ? "inf" : "-inf";
    } else {
        char buffer[32];
        std::snprintf(buffer, sizeof buffer, "%.17g", value);
        text_ = buffer;
    }
}

CsvWriter::CsvWriter(std::string path, std::initializer_list<std::string_view> columns)
    : path_(std::move(path)), columns_(columns.size()) {
    temp_ = path_ + ".tmp-" + std::to_string(::getpid());
    file_ = std::fopen(temp_.c_str(), "wb");
    if (file_ == nullptr) {
        error_ = "cannot write '" + path_ + "': " + std::strerror(errno);
        temp_.clear();
        return;
    }
    bool first = true;
    for (std::string_view c : columns) {
        std::fprintf(file_, "%s%.*s", first ? "" : ",", int(c.size()), c.data());
        first = false;
    }
    std::fputc('\n', file_);
}

CsvWriter::~CsvWriter() {
    if (file_ != nullptr)
        std::fclose(file_);
    if (!temp_.empty())
        std::remove(temp_.c_str());
}

void CsvWriter::row(std::initializer_list<CsvField> fields) {
    assert(fields.size() == columns_ && "a CSV row needs one field per column");
    if (file_ == nullptr)
        return;
    bool first = true;
    for (const CsvField& f : fields) {
        std::fprintf(file_, "%s%s", first ? "" : ",", f.text().c_str());
        first = false;
    }
    std::fputc('\n', file_);
}

bool CsvWriter::commit() {
    if (file_ == nullptr)
        return committed_;
    const bool written = std::fflush(file_) == 0 && !std::ferror(file_);
    const int write_errno = errno;
    const bool closed = std::fclose(file_) == 0;
    file_ = nullptr;
    if (!written || !closed) {
        error_ = "cannot write '" + path_ + "': " + std::strerror(write_errno);
        return false;
    }
    if (std::rename(temp_.c_str(), path_.c_str()) != 0) {
        error_ = "cannot rename '" + temp_ + "' to '" + path_ + "': " + std::strerror(errno);
        return false;
    }
    temp_.clear();
    committed_ = true;
    return true;
}

std::vector<std::vector<std::string>> read_csv(const std::string& path) {
    std::vector<std::vector<std::string>> rows;
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
        std::vector<std::string> fields;
        std::size_t start = 0;
        while (true) {
            const std::size_t comma = line.find(',', start);
            fields.push_back(line.substr(start, comma - start));
            if (comma == std::string::npos)
                break;
            start = comma + 1;
        }
        rows.push_back(std::move(fields));
    }
    return rows;
}

bool make_directories(const std::string& dir, std::string& error) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) {
        error = "cannot create directory '" + dir + "': " + ec.message();
        return false;
    }
    return true;
}

}  // namespace gust::bench
