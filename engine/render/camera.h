// The camera and the few 4x4 matrices the renderer needs.
#pragma once

#include <array>

#include "gust/vec3.h"

namespace gust::render {

struct Camera {
    /// Eye position (unit: m).
    Vec3f position{0.0f, 2.0f, 8.0f};
    /// Point looked at (unit: m); must differ from position.
    Vec3f target{0.0f, 1.0f, 0.0f};
    /// Up direction; must not be parallel to target - position.
    Vec3f up{0.0f, 1.0f, 0.0f};
    /// Vertical field of view (unit: degrees), in (0, 180).
    float fov_y_deg = 45.0f;
    /// Near and far clip distances (unit: m), 0 < near < far.
    float near_m = 0.05f;
    float far_m = 500.0f;
};

/// Column-major, as GL takes it: element (row r, column c) is m[c * 4 + r].
struct Mat4 {
    std::array<float, 16> m{};

    static Mat4 identity();
    float operator()(int row, int col) const { return m[std::size_t(col * 4 + row)]; }
    float& operator()(int row, int col) { return m[std::size_t(col * 4 + row)]; }
};

Mat4 operator*(const Mat4& a, const Mat4& b);

/// World to eye space: the eye at the origin looking down -z, y up (gluLookAt).
Mat4 view_matrix(const Camera& camera);

/// Eye space to clip space for a viewport of width / height `aspect` (gluPerspective).
Mat4 projection_matrix(const Camera& camera, float aspect);

/// The unit vector from the eye towards the target.
Vec3f forward_direction(const Camera& camera);

}  // namespace gust::render
