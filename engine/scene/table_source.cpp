#include "gust/scene_desc.h"

namespace gust::scene {

Location TableSource::key(std::string_view name) const {
    const auto it = keys.find(name);
    return it != keys.end() ? it->second.key : table;
}

Location TableSource::value(std::string_view name) const {
    const auto it = keys.find(name);
    return it != keys.end() ? it->second.value : table;
}

Location TableSource::element(std::string_view name, std::size_t index) const {
    const auto it = keys.find(name);
    if (it == keys.end())
        return table;
    const std::vector<Location>& elements = it->second.elements;
    return index < elements.size() ? elements[index] : it->second.value;
}

Location TableSource::element(std::string_view name, std::size_t row, std::size_t column) const {
    const auto it = keys.find(name);
    if (it == keys.end() || row >= it->second.rows.size() ||
        column >= it->second.rows[row].size()) {
        return element(name, row);
    }
    return it->second.rows[row][column];
}

}  // namespace gust::scene
