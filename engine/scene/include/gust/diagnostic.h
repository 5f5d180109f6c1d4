// Located messages about a scene file: `path:line:col: error: message`, the form compilers use,
// so editors and scripts can jump to the place.
#pragma once

#include <cstdint>
#include <string>

namespace gust::scene {

/// A place in a scene file. Lines and columns count from 1 (columns in UTF-8 code points, as
/// toml++ counts them); line 0 means "not from the file" (a default value, a command-line
/// override).
struct Location {
    std::uint32_t line = 0;
    std::uint32_t column = 0;

    bool known() const { return line != 0; }
    friend bool operator==(const Location&, const Location&) = default;
    friend auto operator<=>(const Location&, const Location&) = default;
};

enum class Severity {
    Error,    // the scene is rejected
    Warning,  // the scene loads, but probably does not do what its author meant
    Note,     // more about the diagnostic before it
};

struct Diagnostic {
    Severity severity = Severity::Error;
    std::string path;   // the file, as given to load_scene / parse_scene
    Location location;  // where in it; unknown locations print as line 1, column 1
    std::string message;

    /// "path:line:col: error: message" (one line, no newline).
    std::string to_string() const;
};

/// "error", "warning", "note".
const char* severity_name(Severity severity);

}  // namespace gust::scene
