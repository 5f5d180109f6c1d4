#include "gust/diagnostic.h"

namespace gust::scene {

const char* severity_name(Severity severity) {
    switch (severity) {
        case Severity::Error:
            return "error";
        case Severity::Warning:
            return "warning";
        case Severity::Note:
            return "note";
    }
    return "error";
}

std::string Diagnostic::to_string() const {
    const Location at = location.known() ? location : Location{1, 1};
    std::string text = path;
    text += ':';
    text += std::to_string(at.line);
    text += ':';
    text += std::to_string(at.column);
    text += ": ";
    text += severity_name(severity);
    text += ": ";
    text += message;
    return text;
}

}  // namespace gust::scene
