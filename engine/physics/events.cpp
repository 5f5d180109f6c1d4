#include "gust/events.h"

namespace gust {

std::string to_string(const ColliderRef& collider) {
    const char* kind = "";
    switch (collider.kind) {
        case ColliderRef::Kind::None:
            return {};
        case ColliderRef::Kind::Plane:
            kind = "plane";
            break;
        case ColliderRef::Kind::Sphere:
            kind = "sphere";
            break;
        case ColliderRef::Kind::Box:
            kind = "box";
            break;
        case ColliderRef::Kind::Capsule:
            kind = "capsule";
            break;
        case ColliderRef::Kind::Heightfield:
            kind = "heightfield";
            break;
        case ColliderRef::Kind::Particle:
            kind = "particle";
            break;
    }
    return std::string(kind) + ":" + std::to_string(collider.index);
}

const char* event_kind_name(EventKind kind) {
    switch (kind) {
        case EventKind::Birth:
            return "birth";
        case EventKind::Death:
            return "death";
        case EventKind::Impact:
            return "impact";
    }
    return "";
}

}  // namespace gust
