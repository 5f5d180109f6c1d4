// The height field collider: terrain, solid below a bilinear surface. Internal to
// gust::physics.
//
// In the field's frame (x, z measured from its origin in cells: u = x / dx, w = z / dz) the
// path's u(s), w(s) and height y(s) are quadratics. Between the times at which u or w
// crosses a grid line the path is over one cell, where the surface is bilinear,
//   h = h00 + (h01 - h00) fu + (h10 - h00) fw + (h00 - h01 - h10 + h11) fu fw,
// so y(s) - h(s) is a quartic; the impact is its first fall through zero, cell after cell in
// the order the path meets them. The solid is below the surface over the rectangle only: a
// particle that comes in under the surface from beside it is inside the solid, and is put
// back onto the surface (collision.h).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/physics/colliders/polynomial.h"
#include "engine/physics/colliders/shape.h"
#include "engine/physics/validate_rules.h"
#include "gust/colliders.h"

namespace gust::detail {

template <typename T>
struct Heightfield : ColliderBase<T> {
    static constexpr ColliderRef::Kind kind = ColliderRef::Kind::Heightfield;
    Vec3<T> origin;    // at the start of the step
    T dx = 1, dz = 1;  // m, the cell sizes
    std::size_t cols = 2, rows = 2;
    std::vector<T> heights;  // rows * cols, row-major: heights[i * cols + j]
    T lowest = 0, highest = 0;

    T at(std::size_t i, std::size_t j) const { return heights[i * cols + j]; }
};

/// The cell (i, j) holding (u, w), both within the field, and the offsets (fu, fw) in it.
template <typename T>
void cell_of(const Heightfield<T>& f, T u, T w, std::size_t& i, std::size_t& j) {
    j = std::min(std::size_t(std::max(u, T(0))), f.cols - 2);
    i = std::min(std::size_t(std::max(w, T(0))), f.rows - 2);
}

template <typename T>
bool over(const Heightfield<T>& f, T u, T w) {
    return u >= T(0) && w >= T(0) && u <= T(f.cols - 1) && w <= T(f.rows - 1);
}

template <typename T>
Surface<T> surface(const Heightfield<T>& f, const Vec3<T>& x, T t) {
    const Vec3<T> q = x - (f.origin + t * f.velocity);
    const T u = q.x / f.dx, w = q.z / f.dz;
    Surface<T> s;
    if (!over(f, u, w)) {
        s.point = x;  // no surface here: infinitely far
        return s;
    }
    std::size_t i, j;
    cell_of(f, u, w, i, j);
    const T fu = u - T(j), fw = w - T(i);
    const T h00 = f.at(i, j), h01 = f.at(i, j + 1), h10 = f.at(i + 1, j), h11 = f.at(i + 1, j + 1);
    const T h = h00 + (h01 - h00) * fu + (h10 - h00) * fw + (h00 - h01 - h10 + h11) * fu * fw;
    const T gx = ((h01 - h00) * (T(1) - fw) + (h11 - h10) * fw) / f.dx;
    const T gz = ((h10 - h00) * (T(1) - fu) + (h11 - h01) * fu) / f.dz;
    s.normal = normalized(Vec3<T>{-gx, T(1), -gz});
    // The height above the surface, projected on its normal: the distance to first order.
    s.distance = (q.y - h) * s.normal.y;
    s.point = x - s.distance * s.normal;
    return s;
}

template <typename T>
T bend(const Heightfield<T>&, const Surface<T>&, const Vec3<T>&, const Vec3<T>&) {
    return T(0);  // taken flat over a step
}

template <typename T>
T first_hit(const Heightfield<T>& f, const Path<T>& path, T t0, T duration) {
    const Path<T> r = relative_path(path, f.origin + t0 * f.velocity, f.velocity);
    const Poly<T, 2> u{{r.x0.x / f.dx, r.v0.x / f.dx, r.a.x / (T(2) * f.dx)}};
    const Poly<T, 2> w{{r.x0.z / f.dz, r.v0.z / f.dz, r.a.z / (T(2) * f.dz)}};
    const Poly<T, 2> y{{r.x0.y, r.v0.y, r.a.y / T(2)}};
    // The times at which the path crosses a grid line split [0, duration] into cells: at most
    // two a line, and a side has at most kMaxHeightfieldSide lines. The buffer is sized for that
    // at a thread's first sweep and kept, so no later step allocates.
    static thread_local std::vector<T> cuts;
    if (cuts.capacity() == 0)
        cuts.reserve(4 * kMaxHeightfieldSide + 2);
    cuts.assign({T(0), duration});
    const auto crossings = [&](const Poly<T, 2>& p, std::size_t lines) {
        T lo = std::min(p(T(0)), p(duration)), hi = std::max(p(T(0)), p(duration));
        if (p.c[2] != T(0)) {
            const T vertex = -p.c[1] / (T(2) * p.c[2]);
            if (vertex > T(0) && vertex < duration)
                lo = std::min(lo, p(vertex)), hi = std::max(hi, p(vertex));
        }
        const T first = std::max(std::ceil(lo), T(0));
        const T last = std::min(std::floor(hi), T(lines - 1));
        for (T k = first; k <= last; k += T(1)) {
            Poly<T, 2> shifted = p;
            shifted.c[0] -= k;
            for_each_root(shifted, T(0), duration, [&](T s, bool) {
                cuts.push_back(s);
                return false;
            });
        }
    };
    crossings(u, f.cols);
    crossings(w, f.rows);
    std::sort(cuts.begin(), cuts.end());
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
        const T lo = cuts[k], hi = cuts[k + 1];
        if (!(hi > lo))
            continue;
        const T mid = lo + (hi - lo) / T(2);
        const T um = u(mid), wm = w(mid);
        if (!over(f, um, wm))
            continue;
        std::size_t i, j;
        cell_of(f, um, wm, i, j);
        const T h00 = f.at(i, j), h01 = f.at(i, j + 1), h10 = f.at(i + 1, j);
        const T h11 = f.at(i + 1, j + 1);
        // Above the whole cell: a bilinear patch is highest at a corner.
        T lowest = std::min(y(lo), y(hi));
        if (y.c[2] > T(0)) {
            const T vertex = -y.c[1] / (T(2) * y.c[2]);
            if (vertex > lo && vertex < hi)
                lowest = std::min(lowest, y(vertex));
        }
        if (lowest > std::max({h00, h01, h10, h11}))
            continue;
        Poly<T, 2> fu = u, fw = w;
        fu.c[0] -= T(j);
        fw.c[0] -= T(i);
        Poly<T, 0> c00{{h00}};
        const Poly<T, 4> h =
            c00 + (h01 - h00) * fu + (h10 - h00) * fw + (h00 - h01 - h10 + h11) * (fu * fw);
        Poly<T, 4> gap = y + (T(-1) * h);
        const T s = first_fall(gap, lo, hi, [](T) { return true; });
        if (s >= T(0))
            return s;
    }
    return -T(1);
}

template <typename T>
bool may_touch(const Heightfield<T>& f, const Vec3<T>& x0, const Vec3<T>& x1, T reach) {
    const Vec3<T> p0 = x0 - f.origin, p1 = x1 - f.origin;
    const T sx = f.dx * T(f.cols - 1), sz = f.dz * T(f.rows - 1);
    if (std::max(p0.x, p1.x) + reach < T(0) || std::min(p0.x, p1.x) - reach > sx)
        return false;
    if (std::max(p0.z, p1.z) + reach < T(0) || std::min(p0.z, p1.z) - reach > sz)
        return false;
    return std::min(p0.y, p1.y) - reach <= f.highest;
}

template <typename T>
void compile(const HeightfieldDesc& d, const Placement& at, std::vector<Heightfield<T>>& out,
             std::vector<Plane<T>>& /*faces*/) {
    Heightfield<T>& f = out.emplace_back();
    f.velocity = Vec3<T>(at.velocity);
    f.restitution = T(d.restitution);
    f.friction = T(d.friction);
    f.id = at.id;
    // Raised by the margin: exact where the field is flat; on a slope of angle a, the ball
    // touches the raised surface 1 / cos(a) - 1 margins early.
    f.origin = Vec3<T>(d.origin + at.offset + Vec3d{0.0, at.margin, 0.0});
    f.rows = d.heights.size();
    f.cols = d.heights.front().size();
    f.dx = T(d.size[0] / double(f.cols - 1));
    f.dz = T(d.size[1] / double(f.rows - 1));
    f.heights.reserve(f.rows * f.cols);
    for (const std::vector<double>& row : d.heights)
        for (const double h : row)
            f.heights.push_back(T(h));
    f.lowest = *std::min_element(f.heights.begin(), f.heights.end());
    f.highest = *std::max_element(f.heights.begin(), f.heights.end());
}

template <typename T>
struct CompiledKind<HeightfieldDesc, T> {
    using type = Heightfield<T>;
};

}  // namespace gust::detail
