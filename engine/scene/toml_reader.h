// Internal to gust::scene: typed, located reads of TOML values into descriptions.
//
// A TableReader wraps one table of the file. When made, it records where every key (and every
// element of an array value) is, into a TableSource, and reports the keys it does not know,
// with a "did you mean" hint. Each read checks the type and shape of one value and reports
// what is wrong at the value's own line and column; it returns false (and leaves the output as
// it was) when the key is absent or wrong, so parsing goes on and the file's other errors are
// reported too.
//
// Values::Checked readers (camera, render) also check finiteness and bounds. Values::Raw
// readers (the physics tables) do not: gust::validate checks the WorldDesc, and the loader maps
// its errors back to the file, so the physics rules live in one place.
#pragma once

#include <cstdint>
#include <limits>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/physics/validate_rules.h"
#include "engine/scene/toml.h"
#include "gust/diagnostic.h"
#include "gust/scene_desc.h"
#include "gust/vec3.h"
#include "gust/world_desc.h"

namespace gust::scene {

/// Collects the diagnostics of one parse.
class DiagnosticSink {
public:
    explicit DiagnosticSink(std::string path) : path_(std::move(path)) {}

    void error(Location where, std::string message);
    void warning(Location where, std::string message);

    const std::string& path() const { return path_; }
    bool has_errors() const { return !errors_.empty(); }
    /// Both lists sorted into file order (stable: equal locations keep the order reported).
    std::vector<Diagnostic> take_errors();
    std::vector<Diagnostic> take_warnings();

private:
    std::string path_;
    std::vector<Diagnostic> errors_;
    std::vector<Diagnostic> warnings_;
};

/// The physics' intervals (engine/physics/validate_rules.h), for the values that are not
/// physics (camera, look, duration): one way to state and print a bound.
using gust::detail::Bound;
using gust::detail::format_number;
using gust::detail::kAnyNumber;
using gust::detail::kNonNegative;
using gust::detail::kPositive;
using gust::detail::kUnitInterval;

Location location_of(const toml::source_region& region);
/// "a string", "an integer", "a floating-point number", ...
std::string describe_type(const toml::node& node);
/// Records where `table`, each of its keys and values, and each element of its array values
/// are.
void record_source(const toml::table& table, TableSource& source);
/// 'a', 'b' or 'c' (for "valid ones are" lists).
std::string quoted_list(std::span<const std::string_view> names);

class TableReader {
public:
    /// `name` is how messages call the table ("[simulation]", "[[particles]]").
    /// `keys` lists the keys it may hold. `source` may be null (tables that are not recorded).
    enum class Values {
        Checked,  // numbers finite and within the bounds the reads are given
        Raw,      // any number, NaN and infinities included; bounds, non-zero and
                  // min <= max are left to gust::validate
    };

    TableReader(DiagnosticSink& sink, const toml::table& table, std::string name,
                std::span<const std::string_view> keys, TableSource* source,
                Values values = Values::Checked);

    /// Every key this reader reports an error about (a wrong type or shape, missing) is added to
    /// `failed` as prefix + "." + key, so that the loader can tell a value the file did not
    /// give from one it gave wrong.
    void track_failures(std::set<std::string>* failed, std::string prefix);

    const toml::table& table() const { return table_; }
    Location table_location() const { return location_of(table_.source()); }
    /// nullptr when the key is absent.
    const toml::node* get(std::string_view key) const { return table_.get(key); }
    bool has(std::string_view key) const { return get(key) != nullptr; }
    Location key_location(std::string_view key) const;
    Location value_location(std::string_view key) const;

    /// Reports a missing required key at the table's location; true when present. A key the
    /// table misspelt (an unknown key whose "did you mean" named it) is not reported again:
    /// the misspelling, at its own line, is the one error.
    bool require(std::string_view key);

    bool number(std::string_view key, double& out, const Bound& bound = kAnyNumber);
    /// Reports a non-finite `value`, or one outside `bound`, at the value of `key`, as a
    /// Checked read would: for a value that is not physics in a Raw table.
    bool check(std::string_view key, double value, const Bound& bound);
    /// An integer (not a float) in [lo, hi] (in a Raw table: the range of the field's type).
    bool integer(std::string_view key, std::uint64_t& out, std::uint64_t lo, std::uint64_t hi);
    bool boolean(std::string_view key, bool& out);
    bool string(std::string_view key, std::string& out);
    /// One of `choices`; an unknown one is reported with the valid ones and a hint. `noun` names
    /// the thing in the message ("unknown force type 'x'"); empty: the key.
    bool choice(std::string_view key, std::span<const std::string_view> choices, std::size_t& out,
                std::string_view noun = {});
    /// [x, y, z]; with `nonzero`, the zero vector is an error too (Checked only).
    bool vec3(std::string_view key, Vec3d& out, bool nonzero = false,
              const Bound& component_bound = kAnyNumber);
    /// A number (both the same) or an array of two, both in `bound`; `form` shows the array in
    /// messages ("[start, end]").
    bool pair(std::string_view key, double& first, double& second, const Bound& bound,
              std::string_view form);
    /// A number (min = max) or [min, max] with min <= max (Checked only), both in `bound`.
    bool range(std::string_view key, Range& out, const Bound& bound);
    /// [r, g, b] or [r, g, b, a], each in [0, 1] (in a Raw table too: a colour is never
    /// physics); a defaults to 1.
    bool color(std::string_view key, Rgba& out);
    /// An array whose elements are all tables (also written as [[name.key]]).
    const toml::array* table_array(std::string_view key);
    /// An array of exactly out.size() numbers ("[sx, sz]"), each in `bound`.
    bool number_array(std::string_view key, std::span<double> out, const Bound& bound = kAnyNumber);
    /// An array of arrays of numbers, rows of any length (their shape is gust::validate's), of
    /// at most `max_side` rows of at most `max_side` numbers: a larger grid is reported, with
    /// `limit` saying why, before anything of it is copied. Only the first wrong row or number
    /// is reported, so that a grid of millions of strings is one error.
    bool number_grid(std::string_view key, std::size_t max_side, std::string_view limit,
                     std::vector<std::vector<double>>& out);
    /// A non-empty array of arrays of `columns.size()` numbers each, column i in columns[i];
    /// `row_form` shows a row in messages ("[t, r, g, b, a]").
    bool number_rows(std::string_view key, std::span<const Bound> columns,
                     std::string_view row_form, std::vector<std::vector<double>>& out);

    DiagnosticSink& sink() { return sink_; }
    const std::string& name() const { return name_; }

private:
    /// Records `key` as failed (track_failures), with no message.
    void mark_failed(std::string_view key);
    /// Reports an error about `key` and records the key as failed.
    void fail(std::string_view key, Location where, std::string message);
    bool read_number_node(std::string_view key, const toml::node& node, const std::string& what,
                          double& out);
    bool check_bound(std::string_view key, Location where, const std::string& what, double value,
                     const Bound& bound);
    /// Reports a non-finite `value`, or one outside `bound`, whatever the table's Values.
    bool check_value(std::string_view key, Location where, const std::string& what, double value,
                     const Bound& bound);

    DiagnosticSink& sink_;
    const toml::table& table_;
    std::string name_;
    Values values_;
    std::set<std::string>* failed_ = nullptr;
    std::string prefix_;
    /// Valid keys an unknown key of the table was reported as a misspelling of ("did you mean").
    std::set<std::string, std::less<>> suggested_;
};

}  // namespace gust::scene
