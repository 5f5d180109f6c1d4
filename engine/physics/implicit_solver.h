// The linear system of one implicit Euler step and its solver (world_implicit.cpp), apart from
// World so that a benchmark can give the same system to a peer (bench/implicit_bench.cpp).
//
//   A dv = b,   A = M - h D - h^2 K,   b = h (f0 + h K v0),
// rows of pinned particles filtered out (their dv is 0). A is applied matrix-free: the
// per-particle diagonal m + h c, and each spring's 3x3 block S (SpringBlock, spring_set.h).
// It is solved by conjugate gradients with a block-Jacobi preconditioner (each particle's 3x3
// diagonal block of A, inverted), from a first guess. Every sum has one order whatever the
// thread count: the spring sums are SpringSet::sum_split_of's, the inner products are taken
// in fixed chunks of particles whose partial sums are added in chunk order; so the solution
// has the same bits on any number of threads.
#pragma once

#include <cstddef>
#include <vector>

#include "engine/physics/spring_set.h"
#include "gust/aligned_vector.h"

namespace gust {
class ThreadPool;
}

namespace gust::detail {

/// Three arrays of n: the x, y and z components of one vector over the particles.
template <typename T>
struct Components {
    const T* x;
    const T* y;
    const T* z;
};

/// The solver's arrays, sized once (reserve) so that a step never allocates. The vectors of
/// 3 n hold the x components of the n particles, then the y, then the z.
template <typename T>
struct ImplicitScratch {
    AlignedVector<T> dv;                 // 3 n: the solution; on entry to solve, the first guess
    AlignedVector<T> b;                  // 3 n: the right-hand side, 0 at pinned particles
    AlignedVector<T> r, z, p, q;         // 3 n: residual, preconditioned residual, direction, A p
    AlignedVector<T> sum;                // 3 n: a product's spring sum
    AlignedVector<T> inverse;            // 6 n: the inverse diagonal blocks (xx yy zz xy xz yz)
    AlignedVector<T> diagonal;           // n: m + h c
    AlignedVector<T> damping;            // n: c, where World keeps it for ImplicitSystem::damping
    std::vector<SpringBlock<T>> blocks;  // per spring
    std::vector<double> partial;         // an inner product's per-chunk sums

    /// Sizes every array for `capacity` particles and `springs` springs.
    void reserve(std::size_t capacity, std::size_t springs);
};

/// What a solve reads besides the scratch. No pointer is owned.
template <typename T>
struct ImplicitSystem {
    std::size_t n = 0;                      // particles
    T h = 0;                                // the step, s
    const T* mass = nullptr;                // kg, per particle
    const T* inv_mass = nullptr;            // 1/kg, per particle; 0 marks a pinned particle
    const T* damping = nullptr;             // kg/s, per particle: the linear damping c of D = -c I
    const SpringSet<T>* springs = nullptr;  // its split must have the pool's size, or none
    ThreadPool* pool = nullptr;             // null: the calling thread alone
};

struct CgResult {
    int iterations = 0;
    double residual = 0.0;  // ||b - A dv|| / ||b|| as CG last updated it (0 when b = 0)
};

/// Fills the springs' blocks at positions x, the diagonal and its preconditioner, and
/// b = h (f0 + h K v0) from the velocities v0 and the forces f0 (N) at (x, v0).
template <typename T>
void build_implicit(const ImplicitSystem<T>& sys, Components<T> x, Components<T> v0,
                    Components<T> f0, ImplicitScratch<T>& sc);

/// y = A u for u and y of 3 n (sc.sum is overwritten).
template <typename T>
void apply_implicit(const ImplicitSystem<T>& sys, ImplicitScratch<T>& sc, const T* u, T* y);

/// Solves A dv = b to the relative residual `tolerance` (at least 8 epsilon) or for
/// `max_iterations`, from the guess in sc.dv (its pinned rows are set to 0). A guess farther
/// from the solution than 0, by the residual, is dropped for 0.
template <typename T>
CgResult solve_implicit(const ImplicitSystem<T>& sys, ImplicitScratch<T>& sc, double tolerance,
                        int max_iterations);

/// Calls fn(row, col, value) for the nonzeros of A, row i + n k for component k of particle
/// i; a pinned particle's rows and columns are those of the identity (its b is 0). An entry
/// may come more than once: the values of one (row, col) add up (as Eigen's setFromTriplets
/// sums them).
template <typename T, typename Fn>
void for_each_entry(const ImplicitSystem<T>& sys, const ImplicitScratch<T>& sc, Fn&& fn) {
    const std::size_t n = sys.n;
    auto free = [&](std::size_t i) { return sys.inv_mass[i] != T(0); };
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t k = 0; k < 3; ++k)
            fn(i + n * k, i + n * k, free(i) ? sc.diagonal[i] : T(1));
    }
    const SpringSet<T>& sp = *sys.springs;
    for (std::size_t s = 0; s < sp.size(); ++s) {
        const std::size_t a = sp[s].a, b = sp[s].b;
        for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c) {
                const T e = sc.blocks[s].entry(r, c);
                if (free(a))
                    fn(a + n * r, a + n * c, e);
                if (free(b))
                    fn(b + n * r, b + n * c, e);
                if (free(a) && free(b)) {
                    fn(a + n * r, b + n * c, -e);
                    fn(b + n * r, a + n * c, -e);
                }
            }
        }
    }
}

}  // namespace gust::detail
