// Implicit Euler after Baraff and Witkin, "Large Steps in Cloth Simulation" (SIGGRAPH 1998),
// section 3: one Newton step of backward Euler,
//   (M - h D - h^2 K) dv = h (f0 + h K v0),   v1 = v0 + dv,   x1 = x0 + h v1,
// with D = df/dv and K = df/dx. Both are applied matrix-free: per particle the linear damping
// -c I, per spring the damping block -k_d d d^T and the elastic block
//   K_s = -k_s [ max(0, 1 - r/L) (I - d d^T) + d d^T ]   (d = dx/L),
// whose transverse term is clamped at zero under compression so that A = M - hD - h^2K stays
// symmetric positive definite (Choi and Ko, "Stable but responsive cloth", SIGGRAPH 2002).
// A is solved by conjugate gradients with a block-Jacobi preconditioner (implicit_solver.h),
// from the last step's dv; pinned particles are filtered out of the system (their dv is
// zero). The magnetic force (skew-symmetric in v) and the fields' position dependence are
// explicit, in f0. First order; A-stable, so any w h is stable, and the step dissipates
// energy on springs and drag.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "engine/physics/world_impl.h"

namespace gust::detail {
namespace {

/// Particles an inner product's partial sum covers; the ranges of the threads are whole
/// chunks, so the sums are the same on any number of threads.
constexpr std::size_t kChunk = 1024;
/// Below this many particles a step runs on the calling thread. A CG iteration costs about
/// 25 us a thousand particles on one thread (docs/benchmarks.md, "The implicit solver") in four
/// jobs on the pool, of 2 to 14 us each (thread_pool.h): from here the jobs cost at most about a
/// fourth of an iteration (a fifth when this was chosen, at 33 us). Chosen so, not tuned.
constexpr std::size_t kThreadsFrom = 8192;

template <typename T>
ThreadPool* pool_of(const ImplicitSystem<T>& sys) {
    return sys.n >= kThreadsFrom ? sys.pool : nullptr;
}

/// A vector of 3 n over the particles, by particle.
template <typename T>
struct Vec3Array {
    T* x;
    T* y;
    T* z;
    Vec3<T> get(std::size_t i) const { return {x[i], y[i], z[i]}; }
    void set(std::size_t i, const Vec3<T>& v) const { x[i] = v.x, y[i] = v.y, z[i] = v.z; }
};

template <typename T>
Vec3Array<T> view(T* a, std::size_t n) {
    return {a, a + n, a + 2 * n};
}

template <typename T>
Vec3Array<T> view(AlignedVector<T>& a, std::size_t n) {
    return view(a.data(), n);
}

template <typename T>
Vec3<T> get(const Components<T>& c, std::size_t i) {
    return {c.x[i], c.y[i], c.z[i]};
}

/// The lanes of a chunk's inner product: its k-th particle's term adds into lane k % kLanes,
/// and the lanes are added in one fixed order at the end (lane_sum). Eight doubles are one
/// AVX-512 vector, two AVX2 or four SSE2 vectors: the loops vectorise with the same bits on
/// every instruction set, where one running sum would keep them scalar.
constexpr std::size_t kLanes = 8;
static_assert(kChunk % kLanes == 0);

/// The sum of t[0, count), lane by lane, then the lanes pairwise.
double lane_sum(const double* t, std::size_t count) {
    double lane[kLanes] = {};
    std::size_t k = 0;
    for (; k + kLanes <= count; k += kLanes) {
        for (std::size_t l = 0; l < kLanes; ++l)
            lane[l] += t[k + l];
    }
    for (std::size_t l = 0; k + l < count; ++l)
        lane[l] += t[k + l];
    return ((lane[0] + lane[1]) + (lane[2] + lane[3])) +
           ((lane[4] + lane[5]) + (lane[6] + lane[7]));
}

/// Calls body(i) for every particle, in ranges of whole chunks on the pool, and returns the K
/// sums of what it returns: each chunk's by lane_sum, then the chunks' in chunk order. body
/// reads and writes particle i's elements alone (the loop is vectorised on that promise), and
/// should capture by value, so that its pointers stay in registers across its stores.
template <std::size_t K, typename T, typename Body>
std::array<double, K> chunked_sums(const ImplicitSystem<T>& sys, ImplicitScratch<T>& sc,
                                   const Body& body) {
    const std::size_t n = sys.n;
    parallel_ranges(pool_of(sys), n, kChunk, [&](std::size_t begin, std::size_t end) {
        const Body term = body;
        alignas(64) double terms[K][kChunk];
        for (std::size_t c = begin / kChunk; c * kChunk < end; ++c) {
            const std::size_t first = c * kChunk;
            const std::size_t count = std::min(end, first + kChunk) - first;
            GUST_IVDEP
            for (std::size_t k = 0; k < count; ++k) {
                const std::array<double, K> t = term(first + k);
                for (std::size_t j = 0; j < K; ++j)
                    terms[j][k] = t[j];
            }
            for (std::size_t j = 0; j < K; ++j)
                sc.partial[K * c + j] = lane_sum(terms[j], count);
        }
    });
    std::array<double, K> total{};
    for (std::size_t c = 0; c * kChunk < n; ++c) {
        for (std::size_t k = 0; k < K; ++k)
            total[k] += sc.partial[K * c + k];
    }
    return total;
}

/// Calls body(i) for every particle, in ranges of whole chunks on the pool; body as for
/// chunked_sums.
template <typename T, typename Body>
void for_each_particle(const ImplicitSystem<T>& sys, const Body& body) {
    parallel_ranges(pool_of(sys), sys.n, kChunk, [&](std::size_t begin, std::size_t end) {
        const Body term = body;
        GUST_IVDEP
        for (std::size_t i = begin; i < end; ++i)
            term(i);
    });
}

/// v where keep is true, else 0; by component, so that a loop of it vectorises (GCC keeps a
/// select of whole vectors a branch).
template <typename T>
Vec3<T> kept(bool keep, const Vec3<T>& v) {
    return {keep ? v.x : T(0), keep ? v.y : T(0), keep ? v.z : T(0)};
}

/// a . b in double: CG's inner products decide its convergence.
template <typename T>
double wide_dot(const Vec3<T>& a, const Vec3<T>& b) {
    return double(a.x) * double(b.x) + double(a.y) * double(b.y) + double(a.z) * double(b.z);
}

/// Each spring's term of(s, f) on its a end summed into sc.sum, its negation (kSameSign: the
/// term itself) on its b end: split between the threads when the springs are split for them,
/// with the same bits either way (SpringSet::sum_split_of).
template <bool kSameSign = false, typename T, typename Of>
void spring_sum(const ImplicitSystem<T>& sys, ImplicitScratch<T>& sc, Of&& of) {
    const std::size_t n = sys.n;
    const Vec3Array<T> sum = view(sc.sum, n);
    const SpringSet<T>& sp = *sys.springs;
    ThreadPool* pool = pool_of(sys);
    if (pool != nullptr && sp.split().parts == pool->size()) {
        sp.template sum_split_of<kSameSign>(
            of, sum.x, sum.y, sum.z, n, [&](unsigned parts, auto&& fn) { pool->run(parts, fn); });
        return;
    }
    std::fill_n(sc.sum.data(), 3 * n, T(0));
    sp.template scatter<kSameSign>(of, sum.x, sum.y, sum.z);
}

/// y = A u; returns u . y.
template <typename T>
double multiply(const ImplicitSystem<T>& sys, ImplicitScratch<T>& sc, const T* u_data, T* y_data) {
    const std::size_t n = sys.n;
    const Components<T> u{u_data, u_data + n, u_data + 2 * n};
    const Vec3Array<T> y = view(y_data, n);
    const SpringSet<T>& sp = *sys.springs;
    // (the terms capture by value: SpringSet::scatter)
    const SpringBlock<T>* blocks = sc.blocks.data();
    const typename SpringSet<T>::Spring* springs = sp.data();
    spring_sum(sys, sc, [blocks, springs, u](std::size_t s, Vec3<T>& f) {
        f = blocks[s].times(get(u, springs[s].a) - get(u, springs[s].b));
        return true;
    });
    const Vec3Array<T> sum = view(sc.sum, n);
    const T *inv_mass = sys.inv_mass, *diagonal = sc.diagonal.data();
    return chunked_sums<1>(sys, sc, [u, y, sum, inv_mass, diagonal](std::size_t i) {
        const Vec3<T> ui = get(u, i);
        const Vec3<T> yi = kept(inv_mass[i] != T(0), diagonal[i] * ui + sum.get(i));
        y.set(i, yi);
        return std::array<double, 1>{wide_dot(ui, yi)};
    })[0];
}

/// z = P r, P the inverse diagonal blocks m (sc.inverse) of n particles.
template <typename T>
Vec3<T> precondition(const T* m, std::size_t n, std::size_t i, const Vec3<T>& r) {
    const T xx = m[i], yy = m[n + i], zz = m[2 * n + i];
    const T xy = m[3 * n + i], xz = m[4 * n + i], yz = m[5 * n + i];
    return {xx * r.x + xy * r.y + xz * r.z, xy * r.x + yy * r.y + yz * r.z,
            xz * r.x + yz * r.y + zz * r.z};
}

}  // namespace

template <typename T>
void ImplicitScratch<T>::reserve(std::size_t capacity, std::size_t springs) {
    for (AlignedVector<T>* a : {&dv, &b, &r, &z, &p, &q, &sum}) {
        if (a->size() < 3 * capacity)
            a->resize(3 * capacity, T(0));
    }
    if (inverse.size() < 6 * capacity)
        inverse.resize(6 * capacity, T(0));
    for (AlignedVector<T>* a : {&diagonal, &damping}) {
        if (a->size() < capacity)
            a->resize(capacity, T(0));
    }
    blocks.resize(springs);
    partial.resize(std::max<std::size_t>(partial.size(), 2 * ((capacity + kChunk - 1) / kChunk)));
}

template <typename T>
void build_implicit(const ImplicitSystem<T>& sys, Components<T> x, Components<T> v0,
                    Components<T> f0, ImplicitScratch<T>& sc) {
    const std::size_t n = sys.n;
    const T h = sys.h, hh = h * h;
    const SpringSet<T>& sp = *sys.springs;

    // Per spring: its block at x; its term of b = h f0 + h^2 K v0, where
    // h^2 K_s = -(iso I + (h^2 k_s - iso) d d^T); and its entries of the diagonal blocks.
    // (every term captures by value: SpringSet::scatter, chunked_sums)
    const typename SpringSet<T>::Spring* springs = sp.data();
    const T* damping = sp.damping();
    const auto block_of = [x, springs, damping, h, hh](std::size_t s) {
        const auto& [a, b, stiffness, rest] = springs[s];  // (not a copy: SpringSet::Spring)
        const Vec3<T> dx = get(x, a) - get(x, b);
        const T len = length(dx);
        const T inv_len = T(1) / (len == T(0) ? T(1) : len);  // (no division by 0 to select away)
        const T alpha = stiffness * std::max(T(0), T(1) - rest * inv_len);
        const SpringBlock<T> k{dx * inv_len, hh * alpha, hh * (stiffness - alpha) + h * damping[s]};
        return len == T(0) ? SpringBlock<T>{} : k;
    };
    SpringBlock<T>* blocks = sc.blocks.data();
    const auto rhs_of = [blocks, springs, v0, hh](std::size_t s, Vec3<T>& f) {
        const SpringBlock<T>& k = blocks[s];
        const Vec3<T> dv = get(v0, springs[s].a) - get(v0, springs[s].b);
        f = -(k.iso * dv + ((hh * springs[s].stiffness - k.iso) * dot(k.d, dv)) * k.d);
        return true;
    };
    const auto diagonal_of = [blocks](std::size_t s, Vec3<T>& f) {
        const SpringBlock<T>& k = blocks[s];
        f = {k.entry(0, 0), k.entry(1, 1), k.entry(2, 2)};
        return true;
    };
    const auto off_diagonal_of = [blocks](std::size_t s, Vec3<T>& f) {
        const SpringBlock<T>& k = blocks[s];
        f = {k.entry(0, 1), k.entry(0, 2), k.entry(1, 2)};
        return true;
    };
    // The blocks, each from its spring alone; then the spring sums of the three terms into
    // sc.sum (b's) and the preconditioner's arrays (its diagonal entries, then the others):
    // on threads, sum by sum; on one, in one pass over the springs, which adds the same terms
    // in the same order into each sum.
    parallel_ranges(pool_of(sys), sp.size(), kChunk, [&](std::size_t begin, std::size_t end) {
        const auto block = block_of;
        GUST_IVDEP
        for (std::size_t s = begin; s < end; ++s)
            blocks[s] = block(s);
    });
    T* m = sc.inverse.data();
    if (pool_of(sys) != nullptr) {
        spring_sum(sys, sc, rhs_of);
        std::copy_n(sc.sum.data(), 3 * n, sc.q.data());  // (q is free until the solve)
        spring_sum<true>(sys, sc, diagonal_of);
        std::copy_n(sc.sum.data(), 3 * n, m);
        spring_sum<true>(sys, sc, off_diagonal_of);
        std::copy_n(sc.sum.data(), 3 * n, m + 3 * n);
        std::copy_n(sc.q.data(), 3 * n, sc.sum.data());
    } else {
        std::fill_n(sc.sum.data(), 3 * n, T(0));
        std::fill_n(m, 6 * n, T(0));
        const Vec3Array<T> sum = view(sc.sum, n), diag = view(m, n), off = view(m + 3 * n, n);
        for (std::size_t s = 0; s < sp.size(); ++s) {
            const std::size_t i = springs[s].a, j = springs[s].b;
            Vec3<T> f;
            rhs_of(s, f);
            sum.set(i, sum.get(i) + f);
            sum.set(j, sum.get(j) - f);
            diagonal_of(s, f);
            diag.set(i, diag.get(i) + f);
            diag.set(j, diag.get(j) + f);
            off_diagonal_of(s, f);
            off.set(i, off.get(i) + f);
            off.set(j, off.get(j) + f);
        }
    }
    const T *mass = sys.mass, *inv_mass = sys.inv_mass, *linear = sys.damping;
    for_each_particle(sys, [b = view(sc.b, n), sum = view(sc.sum, n), diagonal = sc.diagonal.data(),
                            f0, mass, inv_mass, linear, h](std::size_t i) {
        diagonal[i] = mass[i] + h * linear[i];
        b.set(i, kept(inv_mass[i] != T(0), h * get(f0, i) + sum.get(i)));
    });

    // The preconditioner: each particle's diagonal block of A, m + h c plus its springs',
    // inverted.
    parallel_ranges(pool_of(sys), n, kChunk, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            const T d = sc.diagonal[i];
            const T a00 = d + m[i], a11 = d + m[n + i], a22 = d + m[2 * n + i];
            const T a01 = m[3 * n + i], a02 = m[4 * n + i], a12 = m[5 * n + i];
            // The adjugate over the determinant (A is symmetric positive definite: det > 0).
            const T c00 = a11 * a22 - a12 * a12, c11 = a00 * a22 - a02 * a02,
                    c22 = a00 * a11 - a01 * a01;
            const T c01 = a02 * a12 - a01 * a22, c02 = a01 * a12 - a11 * a02,
                    c12 = a01 * a02 - a00 * a12;
            const T det = a00 * c00 + a01 * c01 + a02 * c02;
            if (sys.inv_mass[i] == T(0)) {
                for (int k = 0; k < 6; ++k)
                    m[k * n + i] = T(0);  // z = 0: a pinned particle's dv stays 0
            } else if (det > T(0) && std::isfinite(det)) {
                const T inv = T(1) / det;
                m[i] = c00 * inv, m[n + i] = c11 * inv, m[2 * n + i] = c22 * inv;
                m[3 * n + i] = c01 * inv, m[4 * n + i] = c02 * inv, m[5 * n + i] = c12 * inv;
            } else {  // (rounding lost the determinant): the diagonal alone, Jacobi's
                m[i] = T(1) / a00, m[n + i] = T(1) / a11, m[2 * n + i] = T(1) / a22;
                m[3 * n + i] = m[4 * n + i] = m[5 * n + i] = T(0);
            }
        }
    });
}

template <typename T>
void apply_implicit(const ImplicitSystem<T>& sys, ImplicitScratch<T>& sc, const T* u, T* y) {
    multiply(sys, sc, u, y);
}

template <typename T>
CgResult solve_implicit(const ImplicitSystem<T>& sys, ImplicitScratch<T>& sc, double tolerance,
                        int max_iterations) {
    const std::size_t n = sys.n;
    const Vec3Array<T> dv = view(sc.dv, n), b = view(sc.b, n), r = view(sc.r, n), z = view(sc.z, n),
                       p = view(sc.p, n), q = view(sc.q, n);
    const T* inv_mass = sys.inv_mass;
    const T* m = sc.inverse.data();
    // (each pass's body captures by value: chunked_sums)
    const double bb = chunked_sums<1>(sys, sc, [dv, b, inv_mass](std::size_t i) {
        dv.set(i, inv_mass[i] != T(0) ? dv.get(i) : Vec3<T>{});
        return std::array<double, 1>{wide_dot(b.get(i), b.get(i))};
    })[0];
    if (!(bb > 0.0)) {  // b = 0 (or underflowed): dv = 0 solves it
        std::fill_n(sc.dv.data(), 3 * n, T(0));
        return {};
    }

    // r = b - A dv; a guess whose residual is not below b's is dropped for dv = 0.
    multiply(sys, sc, sc.dv.data(), sc.q.data());
    double rr = chunked_sums<1>(sys, sc, [b, q, r](std::size_t i) {
        const Vec3<T> ri = b.get(i) - q.get(i);
        r.set(i, ri);
        return std::array<double, 1>{wide_dot(ri, ri)};
    })[0];
    if (!(rr < bb)) {
        std::fill_n(sc.dv.data(), 3 * n, T(0));
        std::copy_n(sc.b.data(), 3 * n, sc.r.data());
        rr = bb;
    }
    double rz = chunked_sums<1>(sys, sc, [r, z, p, m, n](std::size_t i) {
        const Vec3<T> ri = r.get(i);
        const Vec3<T> zi = precondition(m, n, i, ri);
        z.set(i, zi);
        p.set(i, zi);
        return std::array<double, 1>{wide_dot(ri, zi)};
    })[0];

    const double tol = std::max(tolerance, 8.0 * double(std::numeric_limits<T>::epsilon()));
    const double target = tol * tol * bb;
    CgResult result;
    for (; result.iterations < max_iterations; ++result.iterations) {
        // Converged; or r . P r underflowed (denormals are flushed), which also means
        // converged, and would make beta 0 / 0.
        if (rr <= target || !(rz > 0.0))
            break;
        const double pq = multiply(sys, sc, sc.p.data(), sc.q.data());
        if (!(pq > 0.0))
            break;
        const T alpha = T(rz / pq);
        const std::array<double, 2> sums =
            chunked_sums<2>(sys, sc, [dv, p, q, r, z, m, n, alpha](std::size_t i) {
                dv.set(i, dv.get(i) + alpha * p.get(i));
                const Vec3<T> ri = r.get(i) - alpha * q.get(i);
                const Vec3<T> zi = precondition(m, n, i, ri);
                r.set(i, ri);
                z.set(i, zi);
                return std::array<double, 2>{wide_dot(ri, zi), wide_dot(ri, ri)};
            });
        const T beta = T(sums[0] / rz);
        rz = sums[0];
        rr = sums[1];
        for_each_particle(sys,
                          [p, z, beta](std::size_t i) { p.set(i, z.get(i) + beta * p.get(i)); });
    }
    result.residual = std::sqrt(rr / bb);
    return result;
}

template <typename T>
void integrate_implicit(typename World<T>::Impl& im, ParticleStore<T>& s,
                        const WorldSettings& settings, double) {
    const std::size_t n = s.count;
    const T h = T(settings.dt);
    const ForceSet<T>& fs = im.forces;
    ImplicitScratch<T>& sc = im.implicit;

    if (im.walls.any()) {
        copy_state<T>(state_of(s), 0, n, start_view<T>(im), 0);
    }

    // The first guess: the last step's dv, which f keeps as the step's mean acceleration
    // (v1 - v0) / h in the slots [0, accel_valid); 0 for the particles set since.
    const Vec3Array<T> dv = view(sc.dv, n);
    for (std::size_t i = 0; i < n; ++i) {
        dv.set(i, i < im.accel_valid ? h * Vec3<T>{s.fx[i], s.fy[i], s.fz[i]} : Vec3<T>{});
    }

    const ImplicitSystem<T> sys{
        n, h, s.mass.data(), s.inv_mass.data(), sc.damping.data(), &im.springs, im.pool.get()};
    ThreadPool* pool = pool_of(sys);

    // f0 = f(x0, v0), into the force accumulators: the spring sum (split between the threads
    // with the same bits, SpringSet::sum_split), then each particle's forces.
    if (pool != nullptr && im.springs.split().parts == pool->size()) {
        im.springs.sum_split(s.x.data(), s.y.data(), s.z.data(), s.vx.data(), s.vy.data(),
                             s.vz.data(), s.fx.data(), s.fy.data(), s.fz.data(), n,
                             [&](unsigned parts, auto&& fn) { pool->run(parts, fn); });
    } else {
        std::fill_n(s.fx.data(), n, T(0));
        std::fill_n(s.fy.data(), n, T(0));
        std::fill_n(s.fz.data(), n, T(0));
        im.springs.accumulate(s.x.data(), s.y.data(), s.z.data(), s.vx.data(), s.vy.data(),
                              s.vz.data(), s.fx.data(), s.fy.data(), s.fz.data());
    }
    dispatch_terms(im.terms, [&]<bool G, bool D, bool M, bool F>() {
        parallel_ranges(pool, n, kChunk, [&](std::size_t begin, std::size_t end) {
            for (std::size_t i = begin; i < end; ++i) {
                const Vec3<T> x{s.x[i], s.y[i], s.z[i]};
                const Vec3<T> v{s.vx[i], s.vy[i], s.vz[i]};
                const T q = M ? s.charge[i] : T(0);
                const Vec3<T> f = total_force<G, D, M, F>(fs, x, v, s.mass[i], q,
                                                          Vec3<T>{s.fx[i], s.fy[i], s.fz[i]});
                s.fx[i] = f.x, s.fy[i] = f.y, s.fz[i] = f.z;
                sc.damping[i] = linear_damping<D, F>(fs, s.mass[i]);
            }
        });
    });

    build_implicit(sys, Components<T>{s.x.data(), s.y.data(), s.z.data()},
                   Components<T>{s.vx.data(), s.vy.data(), s.vz.data()},
                   Components<T>{s.fx.data(), s.fy.data(), s.fz.data()}, sc);
    solve_implicit(sys, sc, settings.cg_tolerance, settings.cg_max_iterations);

    const T inv_h = T(1) / h;
    parallel_ranges(pool, n, kChunk, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            const Vec3<T> d = dv.get(i);
            const Vec3<T> v1 = Vec3<T>{s.vx[i], s.vy[i], s.vz[i]} + d;
            s.vx[i] = v1.x, s.vy[i] = v1.y, s.vz[i] = v1.z;
            s.x[i] += h * v1.x;
            s.y[i] += h * v1.y;
            s.z[i] += h * v1.z;
            const Vec3<T> a = inv_h * d;
            s.fx[i] = a.x, s.fy[i] = a.y, s.fz[i] = a.z;
        }
    });
    im.accel_valid = n;

    if (im.walls.any()) {
        collide_range<T>(im.walls, h, state_of(s), 0, n, start_view<T>(im), s.inv_mass.data(), {},
                         im.impact_logs);
    }
}

#define GUST_IMPLICIT_INSTANTIATE(T)                                                              \
    template struct ImplicitScratch<T>;                                                           \
    template void build_implicit<T>(const ImplicitSystem<T>&, Components<T>, Components<T>,       \
                                    Components<T>, ImplicitScratch<T>&);                          \
    template void apply_implicit<T>(const ImplicitSystem<T>&, ImplicitScratch<T>&, const T*, T*); \
    template CgResult solve_implicit<T>(const ImplicitSystem<T>&, ImplicitScratch<T>&, double,    \
                                        int);                                                     \
    template void integrate_implicit<T>(World<T>::Impl&, ParticleStore<T>&, const WorldSettings&, \
                                        double);
GUST_IMPLICIT_INSTANTIATE(float)
GUST_IMPLICIT_INSTANTIATE(double)
#undef GUST_IMPLICIT_INSTANTIATE

}  // namespace gust::detail
