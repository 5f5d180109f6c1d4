// The references of `gust bench throughput`: for each scene a hand-written fused loop for the
// same physics, as a game programmer who knows the scene would write it, and a bandwidth probe
// with the particle access pattern. Float, structure of arrays 64-byte aligned as gust's are
// (AlignedVector), compiled with the same flags as gust (-O2/-O3 of the build type,
// -ffp-contract=off, no -march) and, like its kernels, for each instruction set of the build
// (handwritten_loops.h): handwritten() gives the loops of the instruction set gust's kernels
// run in (gust/isa.h). Each step splits its particles into contiguous ranges on `pool` (null:
// one thread), as World does; the cloth's spring sum stays on one thread.
//
// What each hand-written loop knows that gust does not: every particle has the same mass (no
// mass or inverse-mass arrays are read), which forces exist (nothing is dispatched), and for
// the cloth that the springs form a grid (no spring index arrays). Walls are a plain reflection
// (y < 0: y = -e y, v_y = -e v_y, tangential velocity scaled by 1 - friction): no swept time of
// impact and no resting contact, so they are a lower bound of the work gust does there.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/core/thread_pool.h"
#include "engine/physics/curl_noise.h"
#include "gust/aligned_vector.h"
#include "gust/vec3.h"

namespace gust::bench {

/// Six float arrays: positions and velocities.
struct SoaState {
    AlignedVector<float> x, y, z, vx, vy, vz;
    std::size_t size() const { return x.size(); }
    void resize(std::size_t n);
};

/// The tornado field of force_set.h (vortex, lift and inflow about a vertical axis through the
/// origin) with the same constants, for Handwritten::tornado_step.
struct TornadoField {
    float magnitude = 0, half_tightness = 0, core2 = 0, core = 0;
    float coupling = 0, lift = 0, inv_lift_radius2 = 0, inflow = 0;
};

/// A side x side cloth of structural springs (right and down neighbours, stiffness k, rest
/// length rest), uniform mass m, drag c = k_drag/m, gravity, the two corners of the first row
/// pinned; velocity Verlet in three passes (kick and drift, spring forces at x1, second
/// half-kick with the drag implicit), the acceleration cached in (ax, ay, az).
struct ClothGrid {
    std::size_t side = 0;
    float stiffness = 0, rest = 0, inv_mass = 0, drag_rate = 0;
    AlignedVector<float> fx, fy, fz;  // scratch, side^2
};

/// collisions: balls of one radius and one mass in an open-topped box (the floor y = low.y and
/// four side walls), colliding with each other, as a game programmer who knows the box would
/// write it: the exact gravity update, the walls as a clamp at the radius, a dense grid over
/// the box (cells as wide as a pair's reach, x the slowest index), the particles counting-sorted
/// by cell and moved into that order (so the state's order changes every step), the pairs of each
/// cell with itself and its 13 forward neighbours, then `iterations` velocity sweeps (normal
/// impulses kept >= 0, Coulomb friction, the same speculative margin as gust) and as many position
/// sweeps, in Gauss-Seidel order within slabs of whole x columns (the even slabs on the pool, then
/// the odd ones). What gust does beyond it: impacts at their time inside the step, warm starting
/// from the last step's impulses, walls of any kind in the sweeps, and a grid that needs no bounds
/// (hashed cells).
struct BallBox {
    Vec3<float> low, high;  // the box's inside: floor, walls at x and z
    float radius = 0, restitution = 0, friction = 0;
    int iterations = 8;
    // Scratch, sized by the first step.
    std::size_t cells_x = 0, cells_y = 0, cells_z = 0;
    float inv_cell = 0;
    std::vector<std::uint32_t> cell, start, offset, order;
    SoaState sorted;  // the particles in cell order, swapped in
    struct Pair {
        std::uint32_t i, j;
        float nx, ny, nz, gap;
        float lambda, fx, fy, fz;
    };
    std::vector<std::vector<Pair>> slabs;  // pairs by slab of whole x columns
};

/// The references of one instruction set.
struct Handwritten {
    /// The bandwidth probe: x += h v for each axis and v *= s, six arrays updated in place
    /// (24 bytes read and 24 written a particle).
    void (*probe_pass)(SoaState& s, float h, float s_scale, ThreadPool* pool);

    /// gravity_only: the exact constant-acceleration update x += h v + (h^2/2) g, v += h g.
    void (*gravity_step)(SoaState& s, float h, Vec3<float> g, ThreadPool* pool);

    /// fountain: velocity Verlet with linear drag c = k/m solved implicitly in the second
    /// half-kick (the scheme gust's Verlet uses), then the floor y = 0.
    ///   a0 = g - c v0;  v* = v0 + (h/2) a0;  x1 = x0 + h v*;  v1 = (v* + (h/2) g) / (1 + h c / 2)
    void (*fountain_step)(SoaState& s, float h, Vec3<float> g, float c, float restitution,
                          float friction, ThreadPool* pool);

    /// tornado: velocity Verlet under gravity and f = m c (u(x) - v), with the acceleration
    /// cached in (ax, ay, az) between steps as gust caches it (the field costs a pow a
    /// particle), and the floor. The cache must hold a(x0, v0) on the first call
    /// (tornado_acceleration).
    void (*tornado_step)(SoaState& s, AlignedVector<float>& ax, AlignedVector<float>& ay,
                         AlignedVector<float>& az, float h, Vec3<float> g,
                         const TornadoField& field, float restitution, float friction,
                         ThreadPool* pool);
    void (*tornado_acceleration)(const SoaState& s, AlignedVector<float>& ax,
                                 AlignedVector<float>& ay, AlignedVector<float>& az, Vec3<float> g,
                                 const TornadoField& field);

    /// turbulence: as tornado_step, in the air of a turbulence, evaluated by the function
    /// gust's kernels call (engine/physics/curl_noise.h), so that the ratio is what World adds
    /// around the same noise.
    void (*turbulence_step)(SoaState& s, AlignedVector<float>& ax, AlignedVector<float>& ay,
                            AlignedVector<float>& az, float h, Vec3<float> g,
                            const detail::Turbulence<float>& noise, float restitution,
                            float friction, ThreadPool* pool);
    void (*turbulence_acceleration)(const SoaState& s, AlignedVector<float>& ax,
                                    AlignedVector<float>& ay, AlignedVector<float>& az,
                                    Vec3<float> g, const detail::Turbulence<float>& noise);

    /// cloth: one step of a ClothGrid, and the acceleration of its first step.
    void (*cloth_step)(SoaState& s, AlignedVector<float>& ax, AlignedVector<float>& ay,
                       AlignedVector<float>& az, ClothGrid& cloth, float h, Vec3<float> g,
                       ThreadPool* pool);
    void (*cloth_acceleration)(const SoaState& s, AlignedVector<float>& ax,
                               AlignedVector<float>& ay, AlignedVector<float>& az, ClothGrid& cloth,
                               Vec3<float> g);

    /// collisions: one step of a BallBox.
    void (*collisions_step)(SoaState& s, BallBox& box, float h, Vec3<float> g, ThreadPool* pool);
};

/// The references compiled for the instruction set gust's kernels run in (gust::active_isa).
const Handwritten& handwritten();

}  // namespace gust::bench
