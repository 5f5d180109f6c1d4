#include "engine/render/camera.h"

#include <cmath>

namespace gust::render {

Mat4 Mat4::identity() {
    Mat4 r;
    for (int i = 0; i < 4; ++i) {
        r(i, i) = 1.0f;
    }
    return r;
}

Mat4 operator*(const Mat4& a, const Mat4& b) {
    Mat4 r;
    for (int row = 0; row < 4; ++row) {
        for (int col = 0; col < 4; ++col) {
            float sum = 0.0f;
            for (int k = 0; k < 4; ++k) {
                sum += a(row, k) * b(k, col);
            }
            r(row, col) = sum;
        }
    }
    return r;
}

Vec3f forward_direction(const Camera& camera) {
    return normalized(camera.target - camera.position);
}

Mat4 view_matrix(const Camera& camera) {
    const Vec3f f = forward_direction(camera);
    const Vec3f s = normalized(cross(f, camera.up));
    const Vec3f u = cross(s, f);
    Mat4 r = Mat4::identity();
    r(0, 0) = s.x;
    r(0, 1) = s.y;
    r(0, 2) = s.z;
    r(1, 0) = u.x;
    r(1, 1) = u.y;
    r(1, 2) = u.z;
    r(2, 0) = -f.x;
    r(2, 1) = -f.y;
    r(2, 2) = -f.z;
    r(0, 3) = -dot(s, camera.position);
    r(1, 3) = -dot(u, camera.position);
    r(2, 3) = dot(f, camera.position);
    return r;
}

Mat4 projection_matrix(const Camera& camera, float aspect) {
    constexpr float kPi = 3.14159265358979f;
    const float focal = 1.0f / std::tan(camera.fov_y_deg * kPi / 360.0f);
    const float n = camera.near_m;
    const float f = camera.far_m;
    Mat4 r;
    r(0, 0) = focal / aspect;
    r(1, 1) = focal;
    r(2, 2) = (f + n) / (n - f);
    r(2, 3) = 2.0f * f * n / (n - f);
    r(3, 2) = -1.0f;
    return r;
}

}  // namespace gust::render
