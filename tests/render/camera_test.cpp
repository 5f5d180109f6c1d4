#include "engine/render/camera.h"

#include <catch2/catch.hpp>

#include <array>

using namespace gust;
using namespace gust::render;

namespace {

std::array<float, 4> transform(const Mat4& m, std::array<float, 4> v) {
    std::array<float, 4> r{};
    for (int row = 0; row < 4; ++row) {
        for (int k = 0; k < 4; ++k) {
            r[std::size_t(row)] += m(row, k) * v[std::size_t(k)];
        }
    }
    return r;
}

}  // namespace

TEST_CASE("the view matrix puts the target straight ahead on -z", "[camera]") {
    Camera c;
    c.position = {1.0f, 2.0f, 3.0f};
    c.target = {4.0f, 6.0f, 3.0f};  // 5 m away
    const auto p = transform(view_matrix(c), {c.target.x, c.target.y, c.target.z, 1.0f});
    CHECK(p[0] == Approx(0.0f).margin(1e-5));
    CHECK(p[1] == Approx(0.0f).margin(1e-5));
    CHECK(p[2] == Approx(-5.0f));
    const auto eye = transform(view_matrix(c), {1.0f, 2.0f, 3.0f, 1.0f});
    CHECK(eye[2] == Approx(0.0f).margin(1e-5));
    // World up stays up on screen: 1 m above the target is cos(37 deg) = 0.6 m up in eye space
    // (the view looks 53 degrees upwards).
    const auto above = transform(view_matrix(c), {c.target.x, c.target.y + 1.0f, c.target.z, 1.0f});
    CHECK(above[1] == Approx(0.6f));
    CHECK(above[0] == Approx(0.0f).margin(1e-5));
}

TEST_CASE("the projection maps the near and far planes to depth -1 and 1", "[camera]") {
    Camera c;
    c.near_m = 0.5f;
    c.far_m = 100.0f;
    c.fov_y_deg = 90.0f;
    const Mat4 p = projection_matrix(c, 2.0f);
    const auto near_point = transform(p, {0.0f, 0.0f, -0.5f, 1.0f});
    const auto far_point = transform(p, {0.0f, 0.0f, -100.0f, 1.0f});
    CHECK(near_point[2] / near_point[3] == Approx(-1.0f));
    CHECK(far_point[2] / far_point[3] == Approx(1.0f));
    // 90 degrees: a point 1 m up at 1 m lands on the top edge; aspect 2 halves x.
    const auto corner = transform(p, {1.0f, 1.0f, -1.0f, 1.0f});
    CHECK(corner[1] / corner[3] == Approx(1.0f));
    CHECK(corner[0] / corner[3] == Approx(0.5f));
}
