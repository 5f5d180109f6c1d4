#include "engine/scene/toml_reader.h"

#include <algorithm>
#include <cmath>

#include "engine/scene/closest_match.h"

namespace gust::scene {

// --- DiagnosticSink ---------------------------------------------------------------------------

void DiagnosticSink::error(Location where, std::string message) {
    errors_.push_back(Diagnostic{Severity::Error, path_, where, std::move(message)});
}

void DiagnosticSink::warning(Location where, std::string message) {
    warnings_.push_back(Diagnostic{Severity::Warning, path_, where, std::move(message)});
}

namespace {

std::vector<Diagnostic> sorted(std::vector<Diagnostic> list) {
    std::stable_sort(list.begin(), list.end(), [](const Diagnostic& a, const Diagnostic& b) {
        return a.location < b.location;
    });
    return list;
}

}  // namespace

std::vector<Diagnostic> DiagnosticSink::take_errors() {
    return sorted(std::move(errors_));
}
std::vector<Diagnostic> DiagnosticSink::take_warnings() {
    return sorted(std::move(warnings_));
}

// --- Helpers ----------------------------------------------------------------------------------

Location location_of(const toml::source_region& region) {
    return Location{region.begin.line, region.begin.column};
}

std::string describe_type(const toml::node& node) {
    switch (node.type()) {
        case toml::node_type::table:
            return "a table";
        case toml::node_type::array:
            return "an array";
        case toml::node_type::string:
            return "a string";
        case toml::node_type::integer:
            return "an integer";
        case toml::node_type::floating_point:
            return "a floating-point number";
        case toml::node_type::boolean:
            return "a boolean";
        case toml::node_type::date:
            return "a date";
        case toml::node_type::time:
            return "a time";
        case toml::node_type::date_time:
            return "a date-time";
        case toml::node_type::none:
            break;
    }
    return "nothing";
}

std::string quoted_list(std::span<const std::string_view> names) {
    std::string text;
    for (std::size_t i = 0; i < names.size(); ++i) {
        if (i > 0)
            text += ", ";
        text += '\'';
        text += names[i];
        text += '\'';
    }
    return text;
}

void record_source(const toml::table& table, TableSource& source) {
    source.table = location_of(table.source());
    for (auto&& [key, value] : table) {
        TableSource::Key& k = source.keys[std::string(key.str())];
        k = TableSource::Key{location_of(key.source()), location_of(value.source()), {}, {}};
        const toml::array* array = value.as_array();
        if (array == nullptr)
            continue;
        for (const toml::node& element : *array)
            k.elements.push_back(location_of(element.source()));
        // An array of arrays (a heightfield's rows): each row's elements too, for paths such as
        // "heights[3][2]". No more than the largest grid the physics accepts
        // (kMaxHeightfieldSide a side): a larger one is an error anyway, located by its row.
        if (std::none_of(array->begin(), array->end(),
                         [](const toml::node& e) { return e.is_array(); })) {
            continue;
        }
        k.rows.resize(std::min(array->size(), detail::kMaxHeightfieldSide));
        for (std::size_t i = 0; i < k.rows.size(); ++i) {
            const toml::array* row = array->get(i)->as_array();
            const std::size_t n = row == nullptr ? 0 : row->size();
            for (std::size_t j = 0; j < std::min(n, detail::kMaxHeightfieldSide); ++j)
                k.rows[i].push_back(location_of(row->get(j)->source()));
        }
    }
}

// --- TableReader ------------------------------------------------------------------------------

TableReader::TableReader(DiagnosticSink& sink, const toml::table& table, std::string name,
                         std::span<const std::string_view> keys, TableSource* source, Values values)
    : sink_(sink), table_(table), name_(std::move(name)), values_(values) {
    if (source != nullptr)
        record_source(table_, *source);
    for (auto&& [key, value] : table_) {
        const std::string_view text = key.str();
        if (std::find(keys.begin(), keys.end(), text) != keys.end())
            continue;
        std::string message = "unknown key '" + std::string(text) + "' in " + name_;
        if (auto hint = closest_match(text, keys)) {
            message += "; did you mean '" + std::string(*hint) + "'?";
            suggested_.emplace(*hint);
        } else {
            message += " (valid keys: " + quoted_list(keys) + ")";
        }
        sink_.error(location_of(key.source()), std::move(message));
    }
}

void TableReader::track_failures(std::set<std::string>* failed, std::string prefix) {
    failed_ = failed;
    prefix_ = std::move(prefix);
}

void TableReader::mark_failed(std::string_view key) {
    if (failed_ != nullptr)
        failed_->insert(prefix_ + "." + std::string(key));
}

void TableReader::fail(std::string_view key, Location where, std::string message) {
    mark_failed(key);
    sink_.error(where, std::move(message));
}

Location TableReader::key_location(std::string_view key) const {
    for (auto&& [k, v] : table_) {
        if (k.str() == key)
            return location_of(k.source());
    }
    return table_location();
}

Location TableReader::value_location(std::string_view key) const {
    const toml::node* node = get(key);
    return node != nullptr ? location_of(node->source()) : table_location();
}

bool TableReader::require(std::string_view key) {
    if (has(key))
        return true;
    if (suggested_.contains(key)) {
        mark_failed(key);
        return false;
    }
    fail(key, table_location(), "missing required key '" + std::string(key) + "' in " + name_);
    return false;
}

bool TableReader::read_number_node(std::string_view key, const toml::node& node,
                                   const std::string& what, double& out) {
    double value = 0.0;
    if (const auto* i = node.as_integer()) {
        value = static_cast<double>(i->get());
    } else if (const auto* f = node.as_floating_point()) {
        value = f->get();
    } else {
        fail(key, location_of(node.source()),
             "'" + what + "' must be a number, got " + describe_type(node));
        return false;
    }
    if (values_ == Values::Checked && !std::isfinite(value)) {
        fail(key, location_of(node.source()),
             "'" + what + "' must be finite, got " + format_number(value));
        return false;
    }
    out = value;
    return true;
}

bool TableReader::check_bound(std::string_view key, Location where, const std::string& what,
                              double value, const Bound& bound) {
    return values_ == Values::Raw || check_value(key, where, what, value, bound);
}

bool TableReader::number(std::string_view key, double& out, const Bound& bound) {
    const toml::node* node = get(key);
    if (node == nullptr)
        return false;
    const std::string what(key);
    double value = 0.0;
    if (!read_number_node(key, *node, what, value))
        return false;
    if (!check_bound(key, location_of(node->source()), what, value, bound))
        return false;
    out = value;
    return true;
}

bool TableReader::check(std::string_view key, double value, const Bound& bound) {
    return check_value(key, value_location(key), std::string(key), value, bound);
}

bool TableReader::check_value(std::string_view key, Location where, const std::string& what,
                              double value, const Bound& bound) {
    if (!std::isfinite(value)) {
        fail(key, where, "'" + what + "' must be finite, got " + format_number(value));
        return false;
    }
    if (!bound.contains(value)) {
        fail(key, where,
             "'" + what + "' must be " + bound.describe() + ", got " + format_number(value));
        return false;
    }
    return true;
}

bool TableReader::integer(std::string_view key, std::uint64_t& out, std::uint64_t lo,
                          std::uint64_t hi) {
    const toml::node* node = get(key);
    if (node == nullptr)
        return false;
    const Location where = location_of(node->source());
    const auto* i = node->as_integer();
    if (i == nullptr) {
        fail(key, where,
             "'" + std::string(key) + "' must be an integer, got " + describe_type(*node));
        return false;
    }
    const std::int64_t value = i->get();
    if (value < 0 || static_cast<std::uint64_t>(value) < lo ||
        static_cast<std::uint64_t>(value) > hi) {
        std::string message = "'" + std::string(key) + "' must be ";
        // In a Raw table [lo, hi] is what the field's type holds, not a rule: say the side
        // that was crossed.
        const bool below = value < 0 || static_cast<std::uint64_t>(value) < lo;
        if (hi == std::numeric_limits<std::uint64_t>::max() || (values_ == Values::Raw && below)) {
            message += ">= " + std::to_string(lo);
        } else if (values_ == Values::Raw) {
            message += "<= " + std::to_string(hi);
        } else {
            message += "in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
        }
        fail(key, where, message + ", got " + std::to_string(value));
        return false;
    }
    out = static_cast<std::uint64_t>(value);
    return true;
}

bool TableReader::boolean(std::string_view key, bool& out) {
    const toml::node* node = get(key);
    if (node == nullptr)
        return false;
    const auto* b = node->as_boolean();
    if (b == nullptr) {
        fail(key, location_of(node->source()),
             "'" + std::string(key) + "' must be true or false, got " + describe_type(*node));
        return false;
    }
    out = b->get();
    return true;
}

bool TableReader::string(std::string_view key, std::string& out) {
    const toml::node* node = get(key);
    if (node == nullptr)
        return false;
    const auto* s = node->as_string();
    if (s == nullptr) {
        fail(key, location_of(node->source()),
             "'" + std::string(key) + "' must be a string, got " + describe_type(*node));
        return false;
    }
    out = s->get();
    return true;
}

bool TableReader::choice(std::string_view key, std::span<const std::string_view> choices,
                         std::size_t& out, std::string_view noun) {
    std::string text;
    if (!string(key, text))
        return false;
    for (std::size_t i = 0; i < choices.size(); ++i) {
        if (choices[i] == text) {
            out = i;
            return true;
        }
    }
    std::string message = "unknown " + std::string(noun.empty() ? key : noun) + " '" + text + "'";
    if (auto hint = closest_match(text, choices)) {
        message += "; did you mean '" + std::string(*hint) + "'?";
    }
    message += " (valid: " + quoted_list(choices) + ")";
    fail(key, value_location(key), std::move(message));
    return false;
}

bool TableReader::vec3(std::string_view key, Vec3d& out, bool nonzero,
                       const Bound& component_bound) {
    const toml::node* node = get(key);
    if (node == nullptr)
        return false;
    const Location where = location_of(node->source());
    const auto* array = node->as_array();
    if (array == nullptr || array->size() != 3) {
        fail(key, where,
             "'" + std::string(key) + "' must be an array of 3 numbers [x, y, z], got " +
                 (array == nullptr ? describe_type(*node)
                                   : std::to_string(array->size()) +
                                         (array->size() == 1 ? " element" : " elements")));
        return false;
    }
    double c[3] = {0.0, 0.0, 0.0};
    bool ok = true;
    for (std::size_t i = 0; i < 3; ++i) {
        const std::string what = std::string(key) + "[" + std::to_string(i) + "]";
        const toml::node& element = *array->get(i);
        ok = read_number_node(key, element, what, c[i]) &&
             check_bound(key, location_of(element.source()), what, c[i], component_bound) && ok;
    }
    if (!ok)
        return false;
    const Vec3d value{c[0], c[1], c[2]};
    if (values_ == Values::Checked && nonzero && value == Vec3d{}) {
        fail(key, where, "'" + std::string(key) + "' must not be the zero vector");
        return false;
    }
    out = value;
    return true;
}

bool TableReader::pair(std::string_view key, double& first, double& second, const Bound& bound,
                       std::string_view form) {
    const toml::node* node = get(key);
    if (node == nullptr)
        return false;
    const std::string name(key);
    if (node->is_number()) {
        double v = 0.0;
        if (!number(key, v, bound))
            return false;
        first = v;
        second = v;
        return true;
    }
    const auto* array = node->as_array();
    if (array == nullptr || array->size() != 2) {
        fail(key, location_of(node->source()),
             "'" + name + "' must be a number or an array " + std::string(form) + ", got " +
                 (array == nullptr ? describe_type(*node)
                                   : std::to_string(array->size()) +
                                         (array->size() == 1 ? " element" : " elements")));
        return false;
    }
    double v[2] = {0.0, 0.0};
    bool ok = true;
    for (std::size_t i = 0; i < 2; ++i) {
        const std::string what = name + "[" + std::to_string(i) + "]";
        const toml::node& element = *array->get(i);
        ok = read_number_node(key, element, what, v[i]) &&
             check_bound(key, location_of(element.source()), what, v[i], bound) && ok;
    }
    if (!ok)
        return false;
    first = v[0];
    second = v[1];
    return true;
}

bool TableReader::range(std::string_view key, Range& out, const Bound& bound) {
    double lo = 0.0;
    double hi = 0.0;
    if (!pair(key, lo, hi, bound, "[min, max]"))
        return false;
    if (values_ == Values::Checked && lo > hi) {
        fail(key, value_location(key),
             "'" + std::string(key) + "' must be [min, max] with min <= max, got [" +
                 format_number(lo) + ", " + format_number(hi) + "]");
        return false;
    }
    out = Range{lo, hi};
    return true;
}

bool TableReader::color(std::string_view key, Rgba& out) {
    const toml::node* node = get(key);
    if (node == nullptr)
        return false;
    const Location where = location_of(node->source());
    const auto* array = node->as_array();
    if (array == nullptr || array->size() < 3 || array->size() > 4) {
        fail(key, where,
             "'" + std::string(key) + "' must be a colour [r, g, b] or [r, g, b, a], got " +
                 (array == nullptr ? describe_type(*node)
                                   : std::to_string(array->size()) +
                                         (array->size() == 1 ? " element" : " elements")));
        return false;
    }
    double c[4] = {0.0, 0.0, 0.0, 1.0};
    bool ok = true;
    for (std::size_t i = 0; i < array->size(); ++i) {
        const std::string what = std::string(key) + "[" + std::to_string(i) + "]";
        const toml::node& element = *array->get(i);
        ok = read_number_node(key, element, what, c[i]) &&
             check_value(key, location_of(element.source()), what, c[i], kUnitInterval) && ok;
    }
    if (!ok)
        return false;
    out = Rgba{c[0], c[1], c[2], c[3]};
    return true;
}

const toml::array* TableReader::table_array(std::string_view key) {
    const toml::node* node = get(key);
    if (node == nullptr)
        return nullptr;
    const auto* array = node->as_array();
    if (array == nullptr) {
        fail(key, location_of(node->source()),
             "'" + std::string(key) + "' must be an array of tables, got " + describe_type(*node));
        return nullptr;
    }
    bool ok = true;
    for (const toml::node& element : *array) {
        if (!element.is_table()) {
            fail(key, location_of(element.source()),
                 "each element of '" + std::string(key) + "' must be a table, got " +
                     describe_type(element));
            ok = false;
        }
    }
    return ok ? array : nullptr;
}

bool TableReader::number_array(std::string_view key, std::span<double> out, const Bound& bound) {
    const toml::node* node = get(key);
    if (node == nullptr)
        return false;
    const std::string name(key);
    const auto* array = node->as_array();
    if (array == nullptr || array->size() != out.size()) {
        fail(key, location_of(node->source()),
             "'" + name + "' must be an array of " + std::to_string(out.size()) + " numbers, got " +
                 (array == nullptr ? describe_type(*node)
                                   : std::to_string(array->size()) +
                                         (array->size() == 1 ? " element" : " elements")));
        return false;
    }
    std::vector<double> values(out.size(), 0.0);
    bool ok = true;
    for (std::size_t i = 0; i < values.size(); ++i) {
        const std::string what = name + "[" + std::to_string(i) + "]";
        const toml::node& element = *array->get(i);
        ok = read_number_node(key, element, what, values[i]) &&
             check_bound(key, location_of(element.source()), what, values[i], bound) && ok;
    }
    if (!ok)
        return false;
    std::copy(values.begin(), values.end(), out.begin());
    return true;
}

bool TableReader::number_grid(std::string_view key, std::size_t max_side, std::string_view limit,
                              std::vector<std::vector<double>>& out) {
    const toml::node* node = get(key);
    if (node == nullptr)
        return false;
    const std::string name(key);
    const auto* array = node->as_array();
    if (array == nullptr) {
        fail(key, location_of(node->source()),
             "'" + name + "' must be an array of arrays of numbers, got " + describe_type(*node));
        return false;
    }
    if (array->size() > max_side) {
        fail(key, location_of(node->source()),
             "'" + name + "' must have at most " + std::to_string(max_side) + " rows, got " +
                 std::to_string(array->size()) + ": " + std::string(limit));
        return false;
    }
    std::vector<std::vector<double>> rows(array->size());
    for (std::size_t r = 0; r < rows.size(); ++r) {
        const toml::node& row_node = *array->get(r);
        const std::string row_name = name + "[" + std::to_string(r) + "]";
        const auto* row = row_node.as_array();
        if (row == nullptr) {
            fail(key, location_of(row_node.source()),
                 "'" + row_name + "' must be an array of numbers, got " + describe_type(row_node));
            return false;
        }
        if (row->size() > max_side) {
            fail(key, location_of(row_node.source()),
                 "'" + row_name + "' must have at most " + std::to_string(max_side) +
                     " numbers, got " + std::to_string(row->size()) + ": " + std::string(limit));
            return false;
        }
        rows[r].resize(row->size());
        for (std::size_t i = 0; i < row->size(); ++i) {
            const std::string what = row_name + "[" + std::to_string(i) + "]";
            const toml::node& element = *row->get(i);
            if (!read_number_node(key, element, what, rows[r][i]))
                return false;
        }
    }
    out = std::move(rows);
    return true;
}

bool TableReader::number_rows(std::string_view key, std::span<const Bound> columns,
                              std::string_view row_form, std::vector<std::vector<double>>& out) {
    const toml::node* node = get(key);
    if (node == nullptr)
        return false;
    const std::size_t width = columns.size();
    const auto* array = node->as_array();
    if (array == nullptr || array->empty()) {
        fail(key, location_of(node->source()),
             "'" + std::string(key) + "' must be a non-empty array of " + std::string(row_form) +
                 " rows, got " + (array == nullptr ? describe_type(*node) : std::string("[]")));
        return false;
    }
    std::vector<std::vector<double>> rows;
    bool ok = true;
    for (std::size_t r = 0; r < array->size(); ++r) {
        const toml::node& row_node = *array->get(r);
        const std::string row_name = std::string(key) + "[" + std::to_string(r) + "]";
        const auto* row = row_node.as_array();
        if (row == nullptr || row->size() != width) {
            fail(key, location_of(row_node.source()),
                 "'" + row_name + "' must be an array " + std::string(row_form) + " of " +
                     std::to_string(width) + " numbers, got " +
                     (row == nullptr ? describe_type(row_node)
                                     : std::to_string(row->size()) +
                                           (row->size() == 1 ? " element" : " elements")));
            ok = false;
            continue;
        }
        std::vector<double> values(width, 0.0);
        for (std::size_t i = 0; i < width; ++i) {
            const std::string what = row_name + "[" + std::to_string(i) + "]";
            const toml::node& element = *row->get(i);
            ok = read_number_node(key, element, what, values[i]) &&
                 check_bound(key, location_of(element.source()), what, values[i], columns[i]) && ok;
        }
        rows.push_back(std::move(values));
    }
    if (!ok)
        return false;
    out = std::move(rows);
    return true;
}

}  // namespace gust::scene
