// The accuracy problems of `gust bench accuracy`: each has a closed form, so every method's
// error is measured against the exact answer, not against another integrator.
//
// Every problem is a batch of independent copies with different initial conditions (64
// particles by default, `--batch N`: single particles, or N/2 spring pairs), so that the
// timings measure the work per particle rather than the fixed cost of a step. The batch is the
// same for every method.
//
//   drag_projectile  gravity and linear drag f = -k v, unequal masses: the exponential approach
//                    to terminal velocity. Error: the largest position error at T, m.
//   damped_spring    two unequal masses on a damped spring, radial motion: the underdamped
//                    oscillator of the relative coordinate. Error: largest position error, m.
//   undamped_spring  the same without damping. Error: the largest relative energy error
//                    |E(t) - E(0)| / E(0) over the whole run (the closed form keeps E).
//   magnetic_helix   charges in a uniform field B: helices of angular frequency qB/m.
//                    Error: the largest position error at T, m.
//   bounce           drops onto a floor with restitution 0.8: the impact times
//                    t1 = sqrt(2 h0 / g), t(k+1) = t(k) + 2 e^k g t1 / g. Error: the largest
//                    error of the first three impact times, s.
//   sphere_drop      drops onto a solid sphere, and onto a capsule's cylinder and caps
//   capsule_drop     (capsule_drop): the first impact at t* = sqrt(2 (h - y_c) / g), y_c where
//                    the vertical fall meets the surface. Error: the largest first impact
//                    time error, s.
//   slide            sliding on a floor with Coulomb friction: the stop at v0^2 / (2 mu g).
//                    Error: the largest distance from the exact stopping point at T, m.
//   swirl            a linear swirling inflow (the tornado field with tightness 0 inside its
//                    core: u = w (axis x r) - (inflow / core) r) with drag: a linear ODE solved
//                    in closed form with complex exponentials. Error: largest position error, m.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "gust/vec3.h"
#include "gust/world_desc.h"

namespace gust::bench {

/// Particles in a problem's batch unless `--batch` says otherwise.
constexpr std::size_t kDefaultBatch = 64;

/// A batch of particles in double, structure of arrays: the closed forms' view of a state.
struct BatchState {
    std::vector<double> x, y, z, vx, vy, vz;

    std::size_t size() const { return x.size(); }
    Vec3d position(std::size_t i) const { return {x[i], y[i], z[i]}; }
    Vec3d velocity(std::size_t i) const { return {vx[i], vy[i], vz[i]}; }

    /// Copies n particles from six arrays of any scalar type.
    template <typename T>
    void assign(std::size_t n, const T* px, const T* py, const T* pz, const T* pvx, const T* pvy,
                const T* pvz) {
        x.assign(px, px + n), y.assign(py, py + n), z.assign(pz, pz + n);
        vx.assign(pvx, pvx + n), vy.assign(pvy, pvy + n), vz.assign(pvz, pvz + n);
    }
};

/// Turns a run into its error: sees the state after every step when per_step() says so, and
/// the final state.
class ErrorMeasure {
public:
    virtual ~ErrorMeasure() = default;
    /// Whether observe() needs every step (it costs a copy of the state a step).
    virtual bool per_step() const { return false; }
    virtual void observe(double /*t*/, const BatchState& /*state*/) {}
    /// The error of the run that ended at time t in `state`.
    virtual double finish(double t, const BatchState& state) = 0;
};

class AccuracyProblem {
public:
    virtual ~AccuracyProblem() = default;
    virtual std::string_view name() const = 0;
    /// What the error column means for this problem, with its unit.
    virtual std::string_view error_meaning() const = 0;
    /// The simulated time T of a run, s.
    virtual double duration() const = 0;
    /// The batch; the caller sets settings.dt and settings.integrator.
    virtual WorldDesc desc() const = 0;
    virtual std::unique_ptr<ErrorMeasure> measure() const = 0;
    /// Whether the problem has walls (odeint has no collision events: no odeint rows then).
    virtual bool has_walls() const = 0;
    /// Whether the acceleration depends on the positions only (the symplectic odeint
    /// steppers need a separable system).
    virtual bool separable() const = 0;
    /// The acceleration of every particle for the odeint runs: x and v hold 3n values (the x,
    /// y and z blocks, laid out as World::get_state does), a receives 3n values.
    virtual void acceleration(const double* x, const double* v, double* a) const = 0;
    virtual void acceleration(const float* x, const float* v, float* a) const = 0;
};

/// The problems, in the order of the tables in docs/benchmarks.md.
/// Each of `batch` particles (the spring problems: the largest even number not above it).
std::vector<std::unique_ptr<AccuracyProblem>> make_accuracy_problems(
    std::size_t batch = kDefaultBatch);

/// Their names, in that order (gust bench accuracy --problems).
std::vector<std::string> accuracy_problem_names();

/// The initial state of a description's explicit particles.
BatchState initial_state(const WorldDesc& desc);

}  // namespace gust::bench
