#include "engine/scene/scene_desc.h"

namespace gust::scene {

Location TableSource::key(std::string_view name) const {
    const auto it = keys.find(name);
    return it != keys.end() ? it->second.key : table;
}

Location TableSource::value(std::string_view name) const {
    const auto it = keys.find(name);
    return it != keys.end() ? it->second.value : table;
}

}  // namespace gust::scene
