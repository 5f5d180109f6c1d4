// toml++'s implementation, compiled here with the remedies of engine/scene/toml.h, and
// parse_toml: the depth check that toml++ 3.3 lacks for dotted keys (toml.h, defect 3).
//
// The check scans the text once, the way TOML reads it (strings, comments, table headers, keys,
// brackets), and bounds the depth every value will have:
//   - a header [k1.k2...ks] or [[k1...ks]] opens a table at depth 2s at most (each segment
//     can name an array of tables, whose last element is one more level);
//   - a key k1...ks = v in a table at depth d puts v at depth d + s;
//   - an array at depth d holds its elements at depth d + 1, an inline table its keys as a
//     table at depth d does.
// It does not check the syntax: on text toml++ rejects, the bound holds for the part before
// toml++'s first error, which is all that toml++ builds. parse_toml reports whichever comes
// first in the file, the syntax error or the depth, so a file's first error stays its first.
#define TOML_IMPLEMENTATION
#include "engine/scene/toml.h"

#include <memory>
#include <string>
#include <vector>

namespace gust::scene {
namespace {

/// The text, a byte at a time, with toml++'s line and column (a column per code point).
class Cursor {
public:
    /// A UTF-8 byte order mark at the start is skipped, as toml++ skips it (before 1:1).
    explicit Cursor(std::string_view text)
        : text_(text), pos_(text.starts_with("\xEF\xBB\xBF") ? 3 : 0) {}

    bool done() const { return pos_ >= text_.size(); }
    char peek(std::size_t ahead = 0) const {
        return pos_ + ahead < text_.size() ? text_[pos_ + ahead] : '\0';
    }
    void advance() {
        const char c = text_[pos_++];
        if (c == '\n') {
            ++line_;
            column_ = 1;
        } else if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) {
            ++column_;  // not a UTF-8 continuation byte: a new code point
        }
    }
    TomlNesting here(std::size_t depth) const { return {depth, line_, column_, pos_}; }

private:
    std::string_view text_;
    std::size_t pos_;
    std::uint32_t line_ = 1;
    std::uint32_t column_ = 1;
};

class NestingScan {
public:
    NestingScan(std::string_view text, std::size_t limit) : at_(text), limit_(limit) {}

    TomlNesting run() {
        while (!at_.done() && !over()) {
            switch (context_) {
                case Context::LineStart:
                    line_start();
                    break;
                case Context::Key:
                    key();
                    break;
                case Context::Value:
                    value();
                    break;
            }
        }
        return deepest_;
    }

private:
    enum class Context { LineStart, Key, Value };
    enum class Bracket { Array, InlineTable };
    struct Open {
        Bracket kind;
        std::size_t depth;  // of the array or inline table itself
    };

    bool over() const { return deepest_.depth > limit_; }
    /// Notes that something at `depth` starts at the cursor.
    void reach(std::size_t depth) {
        if (depth > deepest_.depth)
            deepest_ = at_.here(depth);
    }
    static bool blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

    void line_start() {
        const char c = at_.peek();
        if (blank(c) || c == '\n') {
            at_.advance();
        } else if (c == '#') {
            comment();
        } else if (c == '[') {
            header();
        } else {
            start_key(table_depth_);
        }
    }

    /// [a.b] or [[a.b]]: counts the segments, then skips the rest of the line.
    void header() {
        at_.advance();
        if (at_.peek() == '[')
            at_.advance();  // [[array of tables]]: 2s bounds it too
        std::size_t segments = 0;
        bool expect_segment = true;
        while (!at_.done() && !over()) {
            const char c = at_.peek();
            if (c == ']' || c == '\n')
                break;
            if (blank(c)) {
                at_.advance();
            } else if (c == '.') {
                expect_segment = true;
                at_.advance();
            } else {
                if (expect_segment) {
                    ++segments;
                    reach(2 * segments);
                    expect_segment = false;
                }
                if (c == '"' || c == '\'')
                    string();
                else
                    at_.advance();
            }
        }
        table_depth_ = 2 * segments;
        while (!at_.done() && at_.peek() != '\n') {
            if (at_.peek() == '#') {
                comment();
            } else {
                at_.advance();
            }
        }
    }

    /// A key in a table at `base`: its segments until '='.
    void start_key(std::size_t base) {
        key_base_ = base;
        key_segments_ = 0;
        expect_segment_ = true;
        context_ = Context::Key;
    }

    void key() {
        const char c = at_.peek();
        if (blank(c)) {
            at_.advance();
        } else if (c == '.') {
            expect_segment_ = true;
            at_.advance();
        } else if (c == '=') {
            kv_depth_ = key_base_ + key_segments_;
            context_ = Context::Value;
            at_.advance();
        } else if (c == '\n') {
            end_of_line();
        } else if (c == '#') {
            comment();
        } else if (c == '}' && !open_.empty()) {
            close();  // {} or a trailing comma
        } else {
            if (expect_segment_) {
                ++key_segments_;
                reach(key_base_ + key_segments_);
                expect_segment_ = false;
            }
            if (c == '"' || c == '\'')
                string();
            else
                at_.advance();
        }
    }

    /// The depth of a value starting now: an array's element, or the value of the last key.
    std::size_t value_depth() const {
        return !open_.empty() && open_.back().kind == Bracket::Array ? open_.back().depth + 1
                                                                     : kv_depth_;
    }

    void value() {
        const char c = at_.peek();
        if (c == '"' || c == '\'') {
            string();
        } else if (c == '#') {
            comment();
        } else if (c == '\n') {
            end_of_line();
        } else if (c == '[' || c == '{') {
            const std::size_t depth = value_depth();
            reach(c == '[' ? depth + 1 : depth);
            open_.push_back({c == '[' ? Bracket::Array : Bracket::InlineTable, depth});
            at_.advance();
            if (c == '{')
                start_key(depth);
        } else if (c == ']' || c == '}') {
            if (!open_.empty())
                close();
            else
                at_.advance();
        } else if (c == ',' && !open_.empty() && open_.back().kind == Bracket::InlineTable) {
            at_.advance();
            start_key(open_.back().depth);
        } else {
            at_.advance();
        }
    }

    void close() {
        open_.pop_back();
        context_ = Context::Value;
        at_.advance();
    }

    void end_of_line() {
        at_.advance();
        if (open_.empty())
            context_ = Context::LineStart;
        else
            context_ = Context::Value;  // an array going on (an inline table may not)
    }

    /// '#' to the end of the line (the newline is left for the caller).
    void comment() {
        while (!at_.done() && at_.peek() != '\n')
            at_.advance();
    }

    /// A basic or literal string, one line or multi-line (""" ''' with up to two more quotes
    /// before the closing three), from its opening quote to past its closing one. A one-line
    /// string ends at a newline too (toml++ rejects it there).
    void string() {
        const char quote = at_.peek();
        const bool basic = quote == '"';
        if (at_.peek(1) == quote && at_.peek(2) == quote) {
            at_.advance();
            at_.advance();
            at_.advance();
            while (!at_.done()) {
                const char c = at_.peek();
                if (basic && c == '\\') {
                    at_.advance();
                    if (!at_.done())
                        at_.advance();
                } else if (c == quote) {
                    std::size_t run = 0;
                    while (at_.peek() == quote) {
                        at_.advance();
                        ++run;
                    }
                    if (run >= 3)
                        return;
                } else {
                    at_.advance();
                }
            }
            return;
        }
        at_.advance();
        while (!at_.done()) {
            const char c = at_.peek();
            if (c == '\n')
                return;
            if (basic && c == '\\') {
                at_.advance();
                if (!at_.done() && at_.peek() != '\n')
                    at_.advance();
            } else {
                at_.advance();
                if (c == quote)
                    return;
            }
        }
    }

    Cursor at_;
    std::size_t limit_;
    TomlNesting deepest_;
    Context context_ = Context::LineStart;
    std::vector<Open> open_;
    std::size_t table_depth_ = 0;  // of the last [header]'s table (0: the root)
    std::size_t key_base_ = 0;     // of the table the key being read is in
    std::size_t key_segments_ = 0;
    bool expect_segment_ = true;
    std::size_t kv_depth_ = 0;  // of the last key's value
};

}  // namespace

TomlNesting toml_nesting(std::string_view text, std::size_t limit) {
    return NestingScan(text, limit).run();
}

toml::table parse_toml(std::string_view text, std::string_view path) {
    const TomlNesting nesting = toml_nesting(text);
    if (nesting.depth > kMaxTomlDepth) {
        const toml::source_position where{nesting.line, nesting.column};
        // The text before that point nests no deeper than the limit, so toml++ may parse it:
        // a syntax error it finds there comes first. An error at the cut (an array or a
        // header left open by it) is not one the whole text has.
        try {
            (void)toml::parse(text.substr(0, nesting.offset), path);
        } catch (const toml::parse_error& e) {
            if (e.source().begin < where)
                throw;
        }
        const std::string message =
            "nested more than " + std::to_string(kMaxTomlDepth) +
            " levels deep (keys, tables, arrays; toml++ 3.3 overflows its stack on deep nesting)";
        throw toml::parse_error(message.c_str(), where, std::make_shared<const std::string>(path));
    }
    return toml::parse(text, path);
}

}  // namespace gust::scene
