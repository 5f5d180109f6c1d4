// The implicit Euler system and its solver (engine/physics/implicit_solver.h) on their own: the
// matrix-free product against the assembled matrix, the residual CG reports against the one
// recomputed from its solution, and the first guess.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "engine/physics/implicit_solver.h"
#include "tests/physics/physics_test_support.h"

namespace gust::test {
namespace {

using detail::Components;
using detail::ImplicitScratch;
using detail::ImplicitSystem;

/// A 6 x 6 cloth of structural and shear springs, off its lattice and moving, two corners
/// pinned: the system of one implicit Euler step at dt = 1/60 s (w h about 4: stiff).
struct Cloth {
    static constexpr std::size_t kSide = 6;
    static constexpr std::size_t n = kSide * kSide;
    std::vector<double> x, y, z, vx, vy, vz, fx, fy, fz, mass, inv_mass, damping;
    detail::SpringSet<double> springs;
    ImplicitScratch<double> scratch;

    Cloth() {
        std::mt19937 rng(7);
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        for (std::size_t j = 0; j < kSide; ++j) {
            for (std::size_t i = 0; i < kSide; ++i) {
                const bool pinned = j == 0 && (i == 0 || i == kSide - 1);
                x.push_back(0.1 * double(i) + 0.02 * u(rng));
                y.push_back(0.02 * u(rng));
                z.push_back(0.1 * double(j) + 0.02 * u(rng));
                for (auto* v : {&vx, &vy, &vz})
                    v->push_back(pinned ? 0.0 : u(rng));
                for (auto* f : {&fx, &fy, &fz})
                    f->push_back(pinned ? 0.0 : 0.1 * u(rng));
                mass.push_back(pinned ? 0.0 : 0.01 * (1.5 + u(rng)));
                inv_mass.push_back(pinned ? 0.0 : 1.0 / mass.back());
                damping.push_back(0.002);
            }
        }
        const auto spring = [&](std::size_t a, std::size_t b, double k, double rest) {
            springs.add(std::uint32_t(a), std::uint32_t(b), k, 0.05, rest);
        };
        for (std::size_t j = 0; j < kSide; ++j) {
            for (std::size_t i = 0; i < kSide; ++i) {
                const std::size_t at = j * kSide + i;
                if (i + 1 < kSide)
                    spring(at, at + 1, 800.0, 0.1);
                if (j + 1 < kSide)
                    spring(at, at + kSide, 800.0, 0.1);
                if (i + 1 < kSide && j + 1 < kSide)
                    spring(at, at + kSide + 1, 400.0, 0.1 * std::sqrt(2.0));
            }
        }
        scratch.reserve(n, springs.size());
        detail::build_implicit(system(), {x.data(), y.data(), z.data()},
                               {vx.data(), vy.data(), vz.data()}, {fx.data(), fy.data(), fz.data()},
                               scratch);
    }

    ImplicitSystem<double> system() const {
        return {n, 1.0 / 60.0, mass.data(), inv_mass.data(), damping.data(), &springs, nullptr};
    }

    bool free(std::size_t row) const { return inv_mass[row % n] != 0.0; }

    /// ||b - A dv|| / ||b|| of dv, with the dense matrix.
    double residual(const std::vector<double>& dv) {
        std::vector<double> y(3 * n);
        detail::apply_implicit(system(), scratch, dv.data(), y.data());
        double rr = 0.0, bb = 0.0;
        for (std::size_t k = 0; k < 3 * n; ++k) {
            rr += (scratch.b[k] - y[k]) * (scratch.b[k] - y[k]);
            bb += scratch.b[k] * scratch.b[k];
        }
        return std::sqrt(rr / bb);
    }
};

}  // namespace

TEST_CASE("the implicit system's matrix-free product is its assembled matrix, symmetric",
          "[implicit]") {
    const FpTrapGuard traps;
    Cloth c;
    const std::size_t dim = 3 * Cloth::n;
    std::vector<double> a(dim * dim, 0.0);
    detail::for_each_entry(c.system(), c.scratch, [&](std::size_t r, std::size_t col, double v) {
        a[r * dim + col] += v;
    });
    double largest = 0.0;
    for (std::size_t r = 0; r < dim; ++r) {
        for (std::size_t col = 0; col < dim; ++col) {
            largest = std::max(largest, std::abs(a[r * dim + col]));
            CHECK(a[r * dim + col] == Approx(a[col * dim + r]).margin(1e-15));
        }
    }
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<double> v(dim), y(dim);
    for (std::size_t k = 0; k < dim; ++k)
        v[k] = c.free(k) ? u(rng) : 0.0;
    detail::apply_implicit(c.system(), c.scratch, v.data(), y.data());
    for (std::size_t r = 0; r < dim; ++r) {
        if (!c.free(r)) {
            CHECK(y[r] == 0.0);
            continue;
        }
        double dense = 0.0;
        for (std::size_t col = 0; col < dim; ++col)
            dense += a[r * dim + col] * v[col];
        INFO("row " << r);
        CHECK(y[r] == Approx(dense).margin(1e-14 * largest));
    }
}

TEST_CASE("CG stops at the tolerance, by the residual of its solution", "[implicit]") {
    const FpTrapGuard traps;
    Cloth c;
    int previous = 0;
    for (double tol : {1e-3, 1e-6, 1e-9, 1e-12}) {
        INFO("tolerance " << tol);
        std::fill(c.scratch.dv.begin(), c.scratch.dv.end(), 0.0);
        const detail::CgResult r = detail::solve_implicit(c.system(), c.scratch, tol, 500);
        const std::vector<double> dv(c.scratch.dv.begin(), c.scratch.dv.end());
        CHECK(r.residual <= tol);
        CHECK(c.residual(dv) <= 1.01 * tol);
        CHECK(c.residual(dv) == Approx(r.residual).epsilon(0.01).margin(1e-14));
        CHECK(r.iterations > previous);  // a tighter tolerance takes more iterations
        previous = r.iterations;
    }
}

TEST_CASE("CG from a guess: the solution needs no iteration, a bad guess is dropped for 0",
          "[implicit]") {
    const FpTrapGuard traps;
    Cloth c;
    std::fill(c.scratch.dv.begin(), c.scratch.dv.end(), 0.0);
    const detail::CgResult cold = detail::solve_implicit(c.system(), c.scratch, 1e-6, 500);
    const std::vector<double> cold_dv(c.scratch.dv.begin(), c.scratch.dv.end());

    // From its own solution.
    const detail::CgResult again = detail::solve_implicit(c.system(), c.scratch, 1e-6, 500);
    CHECK(again.iterations == 0);
    CHECK(std::vector<double>(c.scratch.dv.begin(), c.scratch.dv.end()) == cold_dv);

    // From a guess a thousand times the solution: its residual is above b's, so CG starts
    // from 0 and takes the cold solve's steps, bit for bit; a pinned row is set to 0.
    for (std::size_t k = 0; k < c.scratch.dv.size(); ++k)
        c.scratch.dv[k] = 1e3 * cold_dv[k] + 1.0;
    const detail::CgResult dropped = detail::solve_implicit(c.system(), c.scratch, 1e-6, 500);
    CHECK(dropped.iterations == cold.iterations);
    CHECK(std::vector<double>(c.scratch.dv.begin(), c.scratch.dv.end()) == cold_dv);

    // From the solution of a looser tolerance: fewer iterations than from 0.
    std::fill(c.scratch.dv.begin(), c.scratch.dv.end(), 0.0);
    detail::solve_implicit(c.system(), c.scratch, 1e-2, 500);
    const detail::CgResult warm = detail::solve_implicit(c.system(), c.scratch, 1e-6, 500);
    CHECK(warm.iterations < cold.iterations);
    CHECK(warm.residual <= 1e-6);
}

}  // namespace gust::test
