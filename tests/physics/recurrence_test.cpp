// Each integrator against the exact recurrence of its own scheme, written out by hand for a
// one-particle linear problem: the world must compute the same numbers, to rounding (1e-12
// relative over 200 steps), or to the bit where the operations are the same ones.
#include <cmath>
#include <complex>

#include "tests/physics/physics_test_support.h"

namespace gust::test {
namespace {

constexpr int kSteps = 200;
constexpr double kTolerance = 1e-12;

// --- Problem 1: x'' along a damped spring to a pinned anchor, with drag and gravity ----------
//   F(x, v) = -k (x - r) - k_d v + m g - c v       (x > 0: the anchor is at the origin)
struct SpringProblem {
    double m = 1.5, k = 6.0, kd = 0.3, c = 0.15, g = 1.0, r = 1.0, h = 0.05;
    double x = 1.2, v = 0.5;

    double spring(double x_, double v_) const { return -k * (x_ - r) - kd * v_; }
    double accel(double x_, double v_) const { return (spring(x_, v_) + m * g - c * v_) / m; }

    Oscillator oscillator(Integrator integ) const {
        Oscillator o;
        o.mass = m, o.stiffness = k, o.damping = kd, o.drag = c, o.gravity_x = g, o.rest = r;
        o.offset = x - r, o.velocity = v, o.dt = h, o.integrator = integ;
        return o;
    }
};

/// One step of `integ` on the spring problem, as the scheme's equations say. `acc` is Verlet's
/// carried acceleration a_n (the value the previous step left).
void spring_step(const SpringProblem& p, Integrator integ, double& x, double& v, double& acc) {
    const double h = p.h, hh = h / 2;
    switch (integ) {
        case Integrator::Euler: {
            const double a = p.accel(x, v);
            x = x + h * v;
            v = v + h * a;
            break;
        }
        case Integrator::SymplecticEuler:
            v = v + h * p.accel(x, v);
            x = x + h * v;
            break;
        case Integrator::Midpoint: {
            const double xm = x + hh * v, vm = v + hh * p.accel(x, v);
            x = x + h * vm;
            v = v + h * p.accel(xm, vm);
            break;
        }
        case Integrator::Rk4: {
            const double k1x = v, k1v = p.accel(x, v);
            const double k2x = v + hh * k1v, k2v = p.accel(x + hh * k1x, v + hh * k1v);
            const double k3x = v + hh * k2v, k3v = p.accel(x + hh * k2x, v + hh * k2v);
            const double k4x = v + h * k3v, k4v = p.accel(x + h * k3x, v + h * k3v);
            x = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
            v = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
            break;
        }
        case Integrator::Verlet: {
            // v* = v + h/2 a_n; x1 = x + h v*; v1 = v* + h/2 a(x1, v1), the drag solved exactly,
            // the spring damping by two fixed-point passes (first at v*, then at the result).
            const double vs = v + hh * acc;
            x = x + h * vs;
            const double fp1 = p.spring(x, vs) + p.m * p.g;
            const double v1a = (vs + hh * fp1 / p.m) / (1 + hh * p.c / p.m);
            const double fp2 = p.spring(x, v1a) + p.m * p.g;
            v = (vs + hh * fp2 / p.m) / (1 + hh * p.c / p.m);
            acc = (fp2 - p.c * v) / p.m;
            break;
        }
        case Integrator::Boris: {
            // Drift, kick, drift; the kick's second half implicit in the drag, its spring damping
            // at the explicit predictor of v1.
            const double xs = x + hh * v;
            const double fp = p.spring(xs, v) + p.m * p.g;
            const double vm = v + hh * (fp - p.c * v) / p.m;
            const double pred = vm + hh * (fp - p.c * vm) / p.m;
            const double fq = p.spring(xs, pred) + p.m * p.g;
            v = (vm + hh * fq / p.m) / (1 + hh * p.c / p.m);
            x = xs + hh * v;
            break;
        }
        case Integrator::ImplicitEuler: {
            // (m + h c + h k_d + h^2 k) dv = h (f0 - h k v0): one linear solve, exact in 1D.
            const double f0 = p.m * p.accel(x, v);
            const double dv = h * (f0 - h * p.k * v) / (p.m + h * p.c + h * p.kd + h * h * p.k);
            v = v + dv;
            x = x + h * v;
            break;
        }
        case Integrator::Auto:
            break;
    }
}

// --- Problem 2: a charge in B = B z with drag, in the plane: w = vx + i vy ------------------
//   w' = -(gamma + i Omega) w,   gamma = c/m, Omega = q B / m.
using C = std::complex<double>;
struct MagneticProblem {
    double m = 0.5, q = 2.0, B = 0.625, c = 0.15, h = 0.05;
    C z{0.1, -0.2}, w{1.0, 0.5};
    double gamma() const { return c / m; }
    double omega() const { return q * B / m; }
    C accel(C w_) const { return -C(gamma(), omega()) * w_; }
};

void magnetic_step(const MagneticProblem& p, Integrator integ, C& z, C& w, C& acc) {
    const double h = p.h, hh = h / 2;
    switch (integ) {
        case Integrator::Euler: {
            const C a = p.accel(w);
            z = z + h * w;
            w = w + h * a;
            break;
        }
        case Integrator::SymplecticEuler:
            w = w + h * p.accel(w);
            z = z + h * w;
            break;
        case Integrator::Midpoint: {
            const C wm = w + hh * p.accel(w);
            z = z + h * wm;
            w = w + h * p.accel(wm);
            break;
        }
        case Integrator::Rk4: {
            const C k1 = p.accel(w), k2 = p.accel(w + hh * k1), k3 = p.accel(w + hh * k2),
                    k4 = p.accel(w + h * k3);
            z = z + h / 6 * (w + 2.0 * (w + hh * k1) + 2.0 * (w + hh * k2) + (w + h * k3));
            w = w + h / 6 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            break;
        }
        case Integrator::Verlet: {
            // v1 = v* + h/2 (-gamma v1 + v1 x W) solved exactly: a complex division.
            const C vs = w + hh * acc;
            z = z + h * vs;
            w = vs / C(1 + hh * p.gamma(), hh * p.omega());
            acc = p.accel(w);
            break;
        }
        case Integrator::Boris: {
            // Half drift; half drag kick; the exact rotation by -Omega h; implicit half drag kick.
            const C zs = z + hh * w;
            const C wm = w - hh * p.gamma() * w;
            const C wp = wm * std::polar(1.0, -p.omega() * h);
            w = wp / (1 + hh * p.gamma());
            z = zs + hh * w;
            break;
        }
        case Integrator::ImplicitEuler:
            // The drag implicit, the magnetic force explicit (it is in f0).
            w = w + h * (p.m * p.accel(w)) / (p.m + h * p.c);
            z = z + h * w;
            break;
        case Integrator::Auto:
            break;
    }
}

double relative(double a, double b, double scale) {
    return std::abs(a - b) / scale;
}

}  // namespace

TEST_CASE("each scheme follows its own recurrence on a damped spring with drag and gravity",
          "[recurrence]") {
    const FpTrapGuard traps;
    const SpringProblem p;
    for (Integrator integ : all_integrators()) {
        INFO(name_of(integ));
        World<double> world = World<double>::create(p.oscillator(integ).desc()).value();
        double x = p.x, v = p.v, acc = p.accel(p.x, p.v);
        double worst = 0.0;
        for (int k = 0; k < kSteps; ++k) {
            REQUIRE(world.step() == StepStatus::Ok);
            spring_step(p, integ, x, v, acc);
            const Vec3d wx = position_of(world, 1), wv = velocity_of(world, 1);
            worst = std::max({worst, relative(wx.x, x, 1.0), relative(wv.x, v, 1.0)});
            REQUIRE(wx.y == 0.0);
            REQUIRE(wv.z == 0.0);
        }
        INFO("largest relative difference over " << kSteps << " steps: " << worst);
        CHECK(worst <= kTolerance);
    }
}

TEST_CASE("each scheme follows its own recurrence for a charge in a magnetic field with drag",
          "[recurrence]") {
    const FpTrapGuard traps;
    const MagneticProblem p;
    const GyrationSolution g{
        p.gamma(), p.omega(), 0.0, {p.z.real(), p.z.imag(), 0.0}, {p.w.real(), p.w.imag(), 0.0}};
    for (Integrator integ : all_integrators()) {
        INFO(name_of(integ));
        World<double> world = World<double>::create(gyration_desc(g, p.m, p.q, p.h, integ)).value();
        C z = p.z, w = p.w, acc = p.accel(p.w);
        double worst = 0.0;
        for (int k = 0; k < kSteps; ++k) {
            REQUIRE(world.step() == StepStatus::Ok);
            magnetic_step(p, integ, z, w, acc);
            const Vec3d wx = position_of(world, 0), wv = velocity_of(world, 0);
            worst = std::max({worst, relative(wx.x, z.real(), 1.0), relative(wx.y, z.imag(), 1.0),
                              relative(wv.x, w.real(), 1.0), relative(wv.y, w.imag(), 1.0)});
        }
        INFO("largest relative difference over " << kSteps << " steps: " << worst);
        CHECK(worst <= kTolerance);
    }
}

TEST_CASE("gravity-only verlet is bitwise the hand-written update x += h (v + h/2 g), v += h g",
          "[recurrence]") {
    const FpTrapGuard traps;
    WorldDesc d;
    d.settings.dt = 1.0 / 60.0;
    d.forces.push_back(GravityDesc{{0.3, -kG, 0.1}});
    d.particles.push_back({{0.0, 10.0, 0.0}, {1.0, 2.0, -3.0}, 1.0, 0.0, false});
    World<double> world = World<double>::create(d).value();
    REQUIRE(world.plan().integrator == Integrator::Verlet);
    const double h = d.settings.dt, hh = h / 2;
    const Vec3d g{0.3, -kG, 0.1};
    Vec3d x = d.particles[0].position, v = d.particles[0].velocity;
    for (int k = 0; k < 500; ++k) {
        REQUIRE(world.step() == StepStatus::Ok);
        const Vec3d half = v + hh * g;
        x = x + h * half;
        v = half + hh * g;
        REQUIRE(position_of(world, 0) == x);
        REQUIRE(velocity_of(world, 0) == v);
    }
}

}  // namespace gust::test
