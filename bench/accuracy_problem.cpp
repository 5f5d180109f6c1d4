#include "bench/accuracy_problem.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <numbers>
#include <type_traits>

#include "engine/core/hash.h"
#include "engine/physics/force_kinds.h"

namespace gust::bench {
namespace {

constexpr double kG = 9.81;  // m/s^2, gravity of the problems that fall
const Vec3d kGravity{0.0, -kG, 0.0};

/// A reproducible number in [lo, hi) for draw `draw` of item `i` of problem `stream`.
double uniform(std::uint64_t stream, std::uint64_t i, std::uint64_t draw, double lo, double hi) {
    return lo + (hi - lo) * unit_double(counter_hash(20260101, stream, i, draw));
}

/// A reproducible unit vector.
Vec3d direction(std::uint64_t stream, std::uint64_t i) {
    const double z = uniform(stream, i, 100, -1.0, 1.0);
    const double phi = uniform(stream, i, 101, 0.0, 2.0 * std::numbers::pi);
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    return {r * std::cos(phi), r * std::sin(phi), z};
}

/// The largest |x_i - exact(i, t)| over the batch.
class PositionError final : public ErrorMeasure {
public:
    explicit PositionError(std::function<Vec3d(std::size_t, double)> exact)
        : exact_(std::move(exact)) {}
    double finish(double t, const BatchState& s) override {
        double worst = 0.0;
        for (std::size_t i = 0; i < s.size(); ++i) {
            const double e = length(s.position(i) - exact_(i, t));
            worst = std::isfinite(e) ? std::max(worst, e) : kInfinity;
        }
        return worst;
    }

private:
    std::function<Vec3d(std::size_t, double)> exact_;
};

/// a = g for each of the n particles: the acceleration of the problems that only fall.
template <typename T>
void falling(T* a, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i)
        a[i] = T(0), a[n + i] = T(-kG), a[2 * n + i] = T(0);
}

/// CRTP glue: the two virtual acceleration() overloads call Derived::accel<T>; and the batch
/// size n_, the number of particles.
template <typename Derived>
class Problem : public AccuracyProblem {
public:
    explicit Problem(std::size_t n) : n_(n) {}
    void acceleration(const double* x, const double* v, double* a) const override {
        static_cast<const Derived*>(this)->template accel<double>(x, v, a);
    }
    void acceleration(const float* x, const float* v, float* a) const override {
        static_cast<const Derived*>(this)->template accel<float>(x, v, a);
    }

protected:
    std::size_t n_;
};

// --- drag_projectile --------------------------------------------------------------------------
// m x'' = m g - k v. With c = k/m and v_inf = g / c:
//   v(t) = v_inf + (v0 - v_inf) e^(-c t),  x(t) = x0 + v_inf t + (v0 - v_inf) (1 - e^(-c t)) / c.
class DragProjectile final : public Problem<DragProjectile> {
public:
    static constexpr double kDrag = 0.8;  // kg/s
    explicit DragProjectile(std::size_t n) : Problem(n) {
        for (std::size_t i = 0; i < n_; ++i) {
            const double speed = uniform(1, i, 0, 8.0, 16.0);
            const double elevation = uniform(1, i, 1, 0.35, 1.2);  // rad
            const double azimuth = uniform(1, i, 2, -0.5, 0.5);
            ParticleDesc p;
            p.position = {0.1 * double(i), 0.0, 0.0};
            p.velocity = speed * Vec3d{std::cos(elevation) * std::cos(azimuth), std::sin(elevation),
                                       std::cos(elevation) * std::sin(azimuth)};
            p.mass = uniform(1, i, 3, 0.5, 2.0);
            particles_.push_back(p);
            inv_mass_.push_back(1.0 / p.mass);
        }
    }
    std::string_view name() const override { return "drag_projectile"; }
    std::string_view error_meaning() const override { return "largest position error at T, m"; }
    double duration() const override { return 2.0; }
    bool has_walls() const override { return false; }
    bool separable() const override { return false; }
    WorldDesc desc() const override {
        WorldDesc d;
        d.particles = particles_;
        d.forces = {GravityDesc{kGravity}, DragDesc{kDrag}};
        return d;
    }
    std::unique_ptr<ErrorMeasure> measure() const override {
        return std::make_unique<PositionError>([this](std::size_t i, double t) {
            const ParticleDesc& p = particles_[i];
            const double c = kDrag / p.mass;
            const Vec3d v_inf = (1.0 / c) * kGravity;
            const double decay = -std::expm1(-c * t);  // 1 - e^(-c t), accurate for small c t
            return p.position + t * v_inf + (decay / c) * (p.velocity - v_inf);
        });
    }
    template <typename T>
    void accel(const T* x, const T* v, T* a) const {
        (void)x;
        const std::size_t n = n_;
        for (std::size_t i = 0; i < n; ++i) {
            const T c = T(kDrag) * T(inv_mass_[i]);
            a[i] = -c * v[i];
            a[n + i] = T(-kG) - c * v[n + i];
            a[2 * n + i] = -c * v[2 * n + i];
        }
    }

private:
    std::vector<ParticleDesc> particles_;
    std::vector<double> inv_mass_;
};

// --- damped_spring and undamped_spring --------------------------------------------------------
// Pairs (a, b) of masses m_a = 1 and m_b = 3 on a spring k_s, k_d, rest length r, moving along
// the line through them. The separation s = |x_a - x_b| obeys mu u'' + k_d u' + k_s u = 0 with
// u = s - r, mu = m_a m_b / (m_a + m_b); the centre of mass moves uniformly.
//   u(t) = e^(-g t) (u0 cos(w t) + (u0' + g u0) / w sin(w t)),  g = k_d / (2 mu),
//   w = sqrt(k_s / mu - g^2).
class SpringPairs : public Problem<SpringPairs> {
public:
    static constexpr double kMassA = 1.0;       // kg
    static constexpr double kMassB = 3.0;       // kg
    static constexpr double kStiffness = 40.0;  // N/m
    static constexpr double kRest = 1.0;        // m

    SpringPairs(std::size_t n, double damping) : Problem(n - n % 2), damping_(damping) {
        const double total = kMassA + kMassB;
        for (std::size_t j = 0; j < n_ / 2; ++j) {
            Pair p;
            p.dir = direction(2, j);
            p.center = {3.0 * double(j), 0.0, 0.0};
            p.com_velocity = damping > 0.0 ? 0.5 * direction(3, j) : Vec3d{};
            p.s0 = uniform(2, j, 0, 0.75, 1.25);
            p.ds0 = uniform(2, j, 1, -1.0, 1.0);
            pairs_.push_back(p);
            ParticleDesc a, b;
            a.position = p.center + (kMassB / total * p.s0) * p.dir;
            b.position = p.center - (kMassA / total * p.s0) * p.dir;
            a.velocity = p.com_velocity + (kMassB / total * p.ds0) * p.dir;
            b.velocity = p.com_velocity - (kMassA / total * p.ds0) * p.dir;
            a.mass = kMassA;
            b.mass = kMassB;
            particles_.push_back(a);
            particles_.push_back(b);
        }
    }
    double duration() const override { return 2.0; }
    bool has_walls() const override { return false; }
    bool separable() const override { return damping_ == 0.0; }
    WorldDesc desc() const override {
        WorldDesc d;
        d.particles = particles_;
        for (std::size_t j = 0; j < n_ / 2; ++j) {
            d.springs.push_back(
                {std::uint32_t(2 * j), std::uint32_t(2 * j + 1), kStiffness, damping_, kRest});
        }
        return d;
    }
    /// The exact position of particle i at time t.
    Vec3d exact(std::size_t i, double t) const {
        const Pair& p = pairs_[i / 2];
        const double mu = kMassA * kMassB / (kMassA + kMassB);
        const double g = damping_ / (2.0 * mu);
        const double w = std::sqrt(kStiffness / mu - g * g);
        const double u0 = p.s0 - kRest;
        const double u =
            std::exp(-g * t) * (u0 * std::cos(w * t) + (p.ds0 + g * u0) / w * std::sin(w * t));
        const double s = kRest + u;
        const double total = kMassA + kMassB;
        const Vec3d com = p.center + t * p.com_velocity;
        return i % 2 == 0 ? com + (kMassB / total * s) * p.dir : com - (kMassA / total * s) * p.dir;
    }
    template <typename T>
    void accel(const T* x, const T* v, T* a) const {
        const std::size_t n = n_;
        const T k = T(kStiffness), kd = T(damping_), r = T(kRest);
        const T inv_a = T(1.0 / kMassA), inv_b = T(1.0 / kMassB);
        for (std::size_t j = 0; j < n_ / 2; ++j) {
            const std::size_t ia = 2 * j, ib = 2 * j + 1;
            const Vec3<T> dx{x[ia] - x[ib], x[n + ia] - x[n + ib], x[2 * n + ia] - x[2 * n + ib]};
            const Vec3<T> dv{v[ia] - v[ib], v[n + ia] - v[n + ib], v[2 * n + ia] - v[2 * n + ib]};
            const T len = length(dx);
            const T inv_len = T(1) / len;
            const T magnitude = k * (len - r) + kd * dot(dv, dx) * inv_len;
            const Vec3<T> f = (-magnitude * inv_len) * dx;
            a[ia] = f.x * inv_a, a[n + ia] = f.y * inv_a, a[2 * n + ia] = f.z * inv_a;
            a[ib] = -f.x * inv_b, a[n + ib] = -f.y * inv_b, a[2 * n + ib] = -f.z * inv_b;
        }
    }

protected:
    struct Pair {
        Vec3d dir;           // unit, from b to a
        Vec3d center;        // m, centre of mass at t = 0
        Vec3d com_velocity;  // m/s
        double s0 = 1.0;     // m, initial separation
        double ds0 = 0.0;    // m/s, initial separation rate
    };
    double damping_;
    std::vector<Pair> pairs_;
    std::vector<ParticleDesc> particles_;
};

class DampedSpring final : public SpringPairs {
public:
    explicit DampedSpring(std::size_t n) : SpringPairs(n, 0.8) {}
    std::string_view name() const override { return "damped_spring"; }
    std::string_view error_meaning() const override { return "largest position error at T, m"; }
    std::unique_ptr<ErrorMeasure> measure() const override {
        return std::make_unique<PositionError>(
            [this](std::size_t i, double t) { return exact(i, t); });
    }
};

/// max over the run of |E(t) - E(0)| / E(0), E the batch's kinetic plus spring energy.
class EnergyError final : public ErrorMeasure {
public:
    EnergyError(std::vector<double> mass, double stiffness, double rest)
        : mass_(std::move(mass)), stiffness_(stiffness), rest_(rest) {}
    bool per_step() const override { return true; }
    void observe(double, const BatchState& s) override {
        const double e = energy(s);
        if (first_) {
            e0_ = e;
            first_ = false;
        }
        worst_ = std::isfinite(e) ? std::max(worst_, std::abs(e - e0_) / e0_) : kInfinity;
    }
    double finish(double t, const BatchState& s) override {
        observe(t, s);
        return worst_;
    }
    /// Seeds E(0) from the initial state (called before the first step).
    void start(const BatchState& s) {
        e0_ = energy(s);
        first_ = false;
    }

private:
    double energy(const BatchState& s) const {
        double e = 0.0;
        for (std::size_t i = 0; i < s.size(); ++i)
            e += 0.5 * mass_[i] * length_squared(s.velocity(i));
        for (std::size_t i = 0; i + 1 < s.size(); i += 2) {
            const double stretch = length(s.position(i) - s.position(i + 1)) - rest_;
            e += 0.5 * stiffness_ * stretch * stretch;
        }
        return e;
    }
    std::vector<double> mass_;
    double stiffness_;
    double rest_;
    double e0_ = 0.0;
    double worst_ = 0.0;
    bool first_ = true;
};

class UndampedSpring final : public SpringPairs {
public:
    explicit UndampedSpring(std::size_t n) : SpringPairs(n, 0.0) {}
    std::string_view name() const override { return "undamped_spring"; }
    std::string_view error_meaning() const override {
        return "largest relative energy error |E(t) - E(0)| / E(0) over the run";
    }
    std::unique_ptr<ErrorMeasure> measure() const override {
        std::vector<double> mass;
        for (const ParticleDesc& p : particles_)
            mass.push_back(p.mass);
        auto m = std::make_unique<EnergyError>(std::move(mass), kStiffness, kRest);
        m->start(initial_state(desc()));
        return m;
    }
};

// --- magnetic_helix ---------------------------------------------------------------------------
// m v' = q v x B, B = (0, 0, B): with W = q B / m the velocity turns clockwise about z,
//   vx = vx0 cos(W t) + vy0 sin(W t),  vy = -vx0 sin(W t) + vy0 cos(W t),  vz = vz0,
//   x = x0 + (vx0 sin(W t) + vy0 (1 - cos(W t))) / W,
//   y = y0 + (vy0 sin(W t) - vx0 (1 - cos(W t))) / W,  z = z0 + vz0 t.
class MagneticHelix final : public Problem<MagneticHelix> {
public:
    static constexpr double kField = 2.0;  // T, along z
    explicit MagneticHelix(std::size_t n) : Problem(n) {
        for (std::size_t i = 0; i < n_; ++i) {
            ParticleDesc p;
            p.position = {0.5 * double(i), 0.0, 0.0};
            p.velocity = uniform(4, i, 0, 1.0, 3.0) * direction(4, i);
            p.mass = uniform(4, i, 1, 0.5, 2.0);
            p.charge = (i % 2 == 0 ? 1.0 : -1.0) * uniform(4, i, 2, 0.5, 2.0);
            particles_.push_back(p);
        }
    }
    std::string_view name() const override { return "magnetic_helix"; }
    std::string_view error_meaning() const override { return "largest position error at T, m"; }
    double duration() const override { return 2.0; }
    bool has_walls() const override { return false; }
    bool separable() const override { return false; }
    WorldDesc desc() const override {
        WorldDesc d;
        d.particles = particles_;
        d.forces = {MagneticDesc{{0.0, 0.0, kField}}};
        return d;
    }
    std::unique_ptr<ErrorMeasure> measure() const override {
        return std::make_unique<PositionError>([this](std::size_t i, double t) {
            const ParticleDesc& p = particles_[i];
            const double w = p.charge * kField / p.mass;
            const double s = std::sin(w * t);
            const double one_minus_c = 2.0 * std::sin(0.5 * w * t) * std::sin(0.5 * w * t);
            const Vec3d& v = p.velocity;
            return p.position + Vec3d{(v.x * s + v.y * one_minus_c) / w,
                                      (v.y * s - v.x * one_minus_c) / w, v.z * t};
        });
    }
    template <typename T>
    void accel(const T* x, const T* v, T* a) const {
        (void)x;
        const std::size_t n = n_;
        for (std::size_t i = 0; i < n; ++i) {
            const T w = T(particles_[i].charge * kField / particles_[i].mass);
            // (q/m) v x B with B = (0, 0, B): (vy B, -vx B, 0) q/m.
            a[i] = w * v[n + i];
            a[n + i] = -w * v[i];
            a[2 * n + i] = T(0);
        }
    }

private:
    std::vector<ParticleDesc> particles_;
};

// --- bounce -----------------------------------------------------------------------------------
// Dropped from rest at height h0 onto a floor of restitution e: the k-th impact is at
//   t1 = sqrt(2 h0 / g),  t(k+1) = t(k) + 2 e^k v1 / g,  v1 = g t1.
// A run's impact times are read from its states: after a step whose vertical velocity turned
// from down to up, the impact is where the exact parabola through the step's end state meets
// the floor, s = (-vy + sqrt(vy^2 + 2 g y)) / g before the end of the step.
class ImpactTimes final : public ErrorMeasure {
public:
    static constexpr int kImpacts = 3;
    ImpactTimes(std::vector<double> heights, double restitution, double duration)
        : heights_(std::move(heights)),
          restitution_(restitution),
          duration_(duration),
          measured_(heights_.size()),
          last_vy_(heights_.size(), 0.0) {}
    bool per_step() const override { return true; }
    void observe(double t, const BatchState& s) override {
        for (std::size_t i = 0; i < s.size(); ++i) {
            const double vy = s.vy[i];
            if (last_vy_[i] < 0.0 && vy > 0.0 && measured_[i].size() < kImpacts) {
                const double y = std::max(0.0, s.y[i]);
                const double back = (-vy + std::sqrt(vy * vy + 2.0 * kG * y)) / kG;
                measured_[i].push_back(t - back);
            }
            last_vy_[i] = vy;
        }
    }
    double finish(double t, const BatchState& s) override {
        observe(t, s);
        double worst = 0.0;
        for (std::size_t i = 0; i < heights_.size(); ++i) {
            const double t1 = std::sqrt(2.0 * heights_[i] / kG);
            double exact = t1;
            double bounce_speed = kG * t1;
            for (int k = 0; k < kImpacts; ++k) {
                // A missing impact counts as an error of the whole run.
                const double e = k < int(measured_[i].size())
                                     ? std::abs(measured_[i][std::size_t(k)] - exact)
                                     : duration_;
                worst = std::isfinite(e) ? std::max(worst, e) : kInfinity;
                bounce_speed *= restitution_;
                exact += 2.0 * bounce_speed / kG;
            }
        }
        return worst;
    }

private:
    std::vector<double> heights_;
    double restitution_;
    double duration_;
    std::vector<std::vector<double>> measured_;
    std::vector<double> last_vy_;
};

class Bounce final : public Problem<Bounce> {
public:
    static constexpr double kRestitution = 0.8;
    explicit Bounce(std::size_t n) : Problem(n) {
        for (std::size_t i = 0; i < n_; ++i)
            heights_.push_back(uniform(5, i, 0, 1.0, 2.0));
    }
    std::string_view name() const override { return "bounce"; }
    std::string_view error_meaning() const override {
        return "largest error of the first three impact times, s";
    }
    double duration() const override { return 3.0; }
    bool has_walls() const override { return true; }
    bool separable() const override { return true; }
    WorldDesc desc() const override {
        WorldDesc d;
        for (std::size_t i = 0; i < n_; ++i) {
            ParticleDesc p;
            p.position = {0.1 * double(i), heights_[i], 0.0};
            d.particles.push_back(p);
        }
        d.forces = {GravityDesc{kGravity}};
        d.planes = {PlaneDesc{{0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, kRestitution, 0.0}};
        return d;
    }
    std::unique_ptr<ErrorMeasure> measure() const override {
        return std::make_unique<ImpactTimes>(heights_, kRestitution, duration());
    }
    template <typename T>
    void accel(const T*, const T*, T* a) const {
        falling(a, n_);
    }

private:
    std::vector<double> heights_;
};

// --- sphere_drop, capsule_drop ----------------------------------------------------------------
// Dropped from rest at (x, h, z) onto a solid collider, a particle falls freely until its path
// meets the surface at height y_c(x, z): the first impact is at t* = sqrt(2 (h - y_c) / g).
// A run's impact time is read from its states: after the first step whose velocity is not the
// free fall's, the impact is where the exact parabola through the step's end state, traced
// back, meets the surface (bisection on the signed distance over that step).
class FirstImpact final : public ErrorMeasure {
public:
    FirstImpact(std::vector<double> exact, std::function<double(const Vec3d&)> distance)
        : exact_(std::move(exact)),
          distance_(std::move(distance)),
          measured_(exact_.size(), kInfinity),
          last_v_(exact_.size()) {}
    bool per_step() const override { return true; }
    void observe(double t, const BatchState& s) override {
        const double h = t - last_t_;
        for (std::size_t i = 0; i < s.size() && h > 0.0; ++i) {
            const Vec3d v = s.velocity(i);
            const Vec3d free = last_v_[i] + h * kGravity;
            if (std::isinf(measured_[i]) && length(v - free) > 1e-6 * (1.0 + length(free))) {
                // Back along the post-impact parabola x(tau) = x + v tau + g tau^2 / 2 from
                // tau = 0 (outside) to tau = -h (inside: the impact was within the step).
                const Vec3d x = s.position(i);
                auto at = [&](double tau) { return x + tau * v + (tau * tau / 2.0) * kGravity; };
                double inside = -h, outside = 0.0;
                for (int k = 0; k < 200 && inside < outside; ++k) {
                    const double mid = (inside + outside) / 2.0;
                    if (mid <= inside || mid >= outside)
                        break;
                    (distance_(at(mid)) < 0.0 ? inside : outside) = mid;
                }
                measured_[i] = t + outside;
            }
            last_v_[i] = v;
        }
        last_t_ = t;
    }
    double finish(double t, const BatchState& s) override {
        observe(t, s);
        double worst = 0.0;
        for (std::size_t i = 0; i < exact_.size(); ++i) {
            const double e = std::abs(measured_[i] - exact_[i]);
            worst = std::isfinite(e) ? std::max(worst, e) : kInfinity;
        }
        return worst;
    }

private:
    std::vector<double> exact_;
    std::function<double(const Vec3d&)> distance_;
    std::vector<double> measured_;  // s, the first impact time of each particle
    std::vector<Vec3d> last_v_;     // the particles start at rest
    double last_t_ = 0.0;
};

/// A drop onto one solid collider: `surface_height(x, z)` the height at which a vertical fall
/// meets it, `distance(x)` its signed distance.
template <typename Shape>
class Drop : public Problem<Drop<Shape>> {
public:
    Drop(std::string_view name, ColliderDesc collider, std::vector<ParticleDesc> particles)
        : Problem<Drop<Shape>>(particles.size()),
          name_(name),
          collider_(std::move(collider)),
          particles_(std::move(particles)) {}
    std::string_view name() const override { return name_; }
    std::string_view error_meaning() const override {
        return "largest error of the first impact time, s";
    }
    double duration() const override { return 1.0; }
    bool has_walls() const override { return true; }
    bool separable() const override { return true; }
    WorldDesc desc() const override {
        WorldDesc d;
        d.particles = particles_;
        d.forces = {GravityDesc{kGravity}};
        d.colliders = {collider_};
        return d;
    }
    std::unique_ptr<ErrorMeasure> measure() const override {
        std::vector<double> exact;
        for (const ParticleDesc& p : particles_) {
            const Vec3d x = p.position;
            exact.push_back(std::sqrt(2.0 * (x.y - Shape::surface_height(collider_, x)) / kG));
        }
        return std::make_unique<FirstImpact>(
            exact, [c = collider_](const Vec3d& x) { return Shape::distance(c, x); });
    }
    template <typename T>
    void accel(const T*, const T*, T* a) const {
        falling(a, this->n_);
    }

private:
    std::string_view name_;
    ColliderDesc collider_;
    std::vector<ParticleDesc> particles_;
};

/// A sphere of radius 1 about the origin; drops from 1.5 to 2.5 m at up to 0.8 m off its axis.
struct SphereShape {
    static double surface_height(const ColliderDesc& c, const Vec3d& x) {
        const double r = std::get<SphereDesc>(c).radius;
        return std::sqrt(r * r - x.x * x.x - x.z * x.z);
    }
    static double distance(const ColliderDesc& c, const Vec3d& x) {
        const SphereDesc& s = std::get<SphereDesc>(c);
        return length(x - s.center) - s.radius;
    }
};

/// A capsule along z from (0, 0, -1) to (0, 0, 1) of radius 0.5; drops onto its cylinder and
/// its caps.
struct CapsuleShape {
    static double surface_height(const ColliderDesc& c, const Vec3d& x) {
        const CapsuleDesc& k = std::get<CapsuleDesc>(c);
        const double beyond = std::max(0.0, std::abs(x.z) - k.b.z);  // past an end, along z
        return std::sqrt(k.radius * k.radius - x.x * x.x - beyond * beyond);
    }
    static double distance(const ColliderDesc& c, const Vec3d& x) {
        const CapsuleDesc& k = std::get<CapsuleDesc>(c);
        const double z = std::clamp(x.z, k.a.z, k.b.z);
        return length(x - Vec3d{0.0, 0.0, z}) - k.radius;
    }
};

std::unique_ptr<AccuracyProblem> sphere_drop(std::size_t n) {
    std::vector<ParticleDesc> particles;
    for (std::size_t i = 0; i < n; ++i) {
        const double rho = uniform(8, i, 0, 0.0, 0.8);
        const double angle = uniform(8, i, 1, 0.0, 2.0 * std::numbers::pi);
        ParticleDesc& p = particles.emplace_back();
        p.position = {rho * std::cos(angle), uniform(8, i, 2, 1.5, 2.5), rho * std::sin(angle)};
    }
    return std::make_unique<Drop<SphereShape>>("sphere_drop", SphereDesc{{0, 0, 0}, 1.0},
                                               std::move(particles));
}

std::unique_ptr<AccuracyProblem> capsule_drop(std::size_t n) {
    std::vector<ParticleDesc> particles;
    for (std::size_t i = 0; i < n; ++i) {
        ParticleDesc& p = particles.emplace_back();
        p.position = {uniform(9, i, 0, -0.3, 0.3), uniform(9, i, 1, 1.5, 2.5),
                      uniform(9, i, 2, -1.3, 1.3)};
    }
    return std::make_unique<Drop<CapsuleShape>>(
        "capsule_drop", CapsuleDesc{{0, 0, -1}, {0, 0, 1}, 0.5}, std::move(particles));
}

// --- slide ------------------------------------------------------------------------------------
// On a floor with Coulomb friction mu, a particle sliding at speed s0 decelerates at mu g and
// stops at distance s0^2 / (2 mu g) along its initial direction, at t = s0 / (mu g), and stays.
class Slide final : public Problem<Slide> {
public:
    static constexpr double kFriction = 0.3;
    explicit Slide(std::size_t n) : Problem(n) {
        for (std::size_t i = 0; i < n_; ++i) {
            const double speed = uniform(6, i, 0, 1.0, 3.0);
            const double heading = uniform(6, i, 1, 0.0, 2.0 * std::numbers::pi);
            ParticleDesc p;
            p.position = {0.5 * double(i), 0.0, 0.0};
            p.velocity = {speed * std::cos(heading), 0.0, speed * std::sin(heading)};
            particles_.push_back(p);
        }
    }
    std::string_view name() const override { return "slide"; }
    std::string_view error_meaning() const override {
        return "largest distance from the exact stopping point at T, m";
    }
    double duration() const override { return 1.5; }
    bool has_walls() const override { return true; }
    bool separable() const override { return true; }
    WorldDesc desc() const override {
        WorldDesc d;
        d.particles = particles_;
        d.forces = {GravityDesc{kGravity}};
        d.planes = {PlaneDesc{{0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, 0.5, kFriction}};
        return d;
    }
    std::unique_ptr<ErrorMeasure> measure() const override {
        return std::make_unique<PositionError>([this](std::size_t i, double t) {
            const ParticleDesc& p = particles_[i];
            const double s0 = length(p.velocity);
            const double decel = kFriction * kG;
            const double tau = std::min(t, s0 / decel);
            const double travelled = s0 * tau - 0.5 * decel * tau * tau;
            return p.position + (travelled / s0) * p.velocity;
        });
    }
    template <typename T>
    void accel(const T*, const T*, T* a) const {
        falling(a, n_);
    }

private:
    std::vector<ParticleDesc> particles_;
};

// --- swirl ------------------------------------------------------------------------------------
// The tornado field with tightness 0, no lift, and every particle inside its core radius R_c:
// the air moves with the linear field u = w (axis x r) - (inflow / R_c) r about the y axis,
// and a particle feels f = m c (u - v) - k v. In the plane normal to the axis, with
// z = x + i z_coord (complex) and u = lambda z, lambda = -a - i w, a = inflow / R_c:
//   z'' + (c + d) z' - c lambda z = 0,  d = k / m,
// so z(t) = A e^(r1 t) + B e^(r2 t) with r1,2 the roots of r^2 + (c + d) r - c lambda = 0.
// Along the axis: y(t) = y0 + y0' (1 - e^(-(c + d) t)) / (c + d).
// The odeint systems evaluate the force with gust's own code (compile_forces, total_force: the
// general tornado field with its branches and its square root, as gust's kernels do), not with
// the linear field above, so that both sides integrate the same physics at the same cost.
class Swirl final : public Problem<Swirl> {
public:
    static constexpr double kSpin = 1.5;      // w, rad/s (the vortex magnitude)
    static constexpr double kCore = 50.0;     // R_c, m: every particle stays inside it
    static constexpr double kInflow = 25.0;   // m/s at R_c: a = 0.5 1/s
    static constexpr double kCoupling = 2.0;  // c, 1/s
    static constexpr double kDrag = 0.1;      // k, kg/s
    explicit Swirl(std::size_t n) : Problem(n) {
        for (std::size_t i = 0; i < n_; ++i) {
            const double radius = uniform(7, i, 0, 1.0, 3.0);
            const double angle = uniform(7, i, 1, 0.0, 2.0 * std::numbers::pi);
            ParticleDesc p;
            p.position = {radius * std::cos(angle), uniform(7, i, 2, 0.0, 1.0),
                          radius * std::sin(angle)};
            p.velocity = uniform(7, i, 3, 0.0, 2.0) * direction(7, i);
            p.mass = uniform(7, i, 4, 1.0, 2.0);
            particles_.push_back(p);
        }
        const WorldDesc d = desc();
        const std::vector<std::uint32_t> ids(d.forces.size(), 0);
        const StepPlan plan = make_step_plan(d);
        forces_float_ = detail::compile_forces<float>(d, ids, plan);
        forces_double_ = detail::compile_forces<double>(d, ids, plan);
    }
    std::string_view name() const override { return "swirl"; }
    std::string_view error_meaning() const override { return "largest position error at T, m"; }
    double duration() const override { return 2.0; }
    bool has_walls() const override { return false; }
    bool separable() const override { return false; }
    WorldDesc desc() const override {
        WorldDesc d;
        d.particles = particles_;
        TornadoDesc t;
        t.vortex.center = {0.0, 0.0, 0.0};
        t.vortex.axis = {0.0, 1.0, 0.0};
        t.vortex.magnitude = kSpin;
        t.vortex.tightness = 0.0;
        t.vortex.core_radius = kCore;
        t.vortex.coupling = kCoupling;
        t.lift = 0.0;
        t.inflow = kInflow;
        d.forces = {t, DragDesc{kDrag}};
        return d;
    }
    std::unique_ptr<ErrorMeasure> measure() const override {
        return std::make_unique<PositionError>([this](std::size_t i, double t) {
            using C = std::complex<double>;
            const ParticleDesc& p = particles_[i];
            const double damping = kCoupling + kDrag / p.mass;
            const C lambda(-kInflow / kCore, -kSpin);
            const C root = std::sqrt(C(damping * damping) + 4.0 * kCoupling * lambda);
            const C r1 = 0.5 * (-damping + root);
            const C r2 = 0.5 * (-damping - root);
            const C z0(p.position.x, p.position.z);
            const C dz0(p.velocity.x, p.velocity.z);
            const C a = (dz0 - r2 * z0) / (r1 - r2);
            const C b = z0 - a;
            const C z = a * std::exp(r1 * t) + b * std::exp(r2 * t);
            const double y = p.position.y + p.velocity.y * -std::expm1(-damping * t) / damping;
            return Vec3d{z.real(), y, z.imag()};
        });
    }
    template <typename T>
    void accel(const T* x, const T* v, T* a) const {
        const std::size_t n = n_;
        const detail::ForceView<T> fs = forces<T>().view();
        for (std::size_t i = 0; i < n; ++i) {
            const T m = T(particles_[i].mass);
            const Vec3<T> f = detail::total_force<false, true, false, true>(
                fs, Vec3<T>{x[i], x[n + i], x[2 * n + i]}, Vec3<T>{v[i], v[n + i], v[2 * n + i]}, m,
                T(0), Vec3<T>{});
            a[i] = f.x / m;
            a[n + i] = f.y / m;
            a[2 * n + i] = f.z / m;
        }
    }

private:
    template <typename T>
    const detail::ForceSet<T>& forces() const {
        if constexpr (std::is_same_v<T, float>)
            return forces_float_;
        else
            return forces_double_;
    }

    std::vector<ParticleDesc> particles_;
    detail::ForceSet<float> forces_float_;
    detail::ForceSet<double> forces_double_;
};

}  // namespace

BatchState initial_state(const WorldDesc& desc) {
    BatchState s;
    for (const ParticleDesc& p : desc.particles) {
        s.x.push_back(p.position.x), s.y.push_back(p.position.y), s.z.push_back(p.position.z);
        s.vx.push_back(p.velocity.x), s.vy.push_back(p.velocity.y), s.vz.push_back(p.velocity.z);
    }
    return s;
}

std::vector<std::unique_ptr<AccuracyProblem>> make_accuracy_problems(std::size_t batch) {
    std::vector<std::unique_ptr<AccuracyProblem>> out;
    out.push_back(std::make_unique<DragProjectile>(batch));
    out.push_back(std::make_unique<DampedSpring>(batch));
    out.push_back(std::make_unique<UndampedSpring>(batch));
    out.push_back(std::make_unique<MagneticHelix>(batch));
    out.push_back(std::make_unique<Bounce>(batch));
    out.push_back(std::make_unique<Slide>(batch));
    out.push_back(sphere_drop(batch));
    out.push_back(capsule_drop(batch));
    out.push_back(std::make_unique<Swirl>(batch));
    return out;
}

std::vector<std::string> accuracy_problem_names() {
    std::vector<std::string> names;
    for (const auto& problem : make_accuracy_problems(2))
        names.emplace_back(problem->name());
    return names;
}

}  // namespace gust::bench
