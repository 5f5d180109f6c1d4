// The spring sum in the kernels' instruction set. A kernel header includes it inside its
// instruction set's region (after kernel_isa_begin.h), like field_forces.h.
#pragma once

#ifndef GUST_KERNEL_ISA
#error "spring_sum.h is included by a kernel header, inside kernel_isa_begin.h's region"
#endif

// What it calls (spring_set.h) the kernel header includes before the region.

namespace gust::detail::block::GUST_KERNEL_ISA {

/// SpringSet::accumulate, in the kernels' instruction set: the set's own is a function of the
/// baseline, whose runs' loops (SpringSet::ForceTerm::run) would run in SSE2 under every
/// instruction set. One function a unit and precision, not inlined into each kernel.
template <typename T>
[[gnu::noinline]] void add_spring_forces(const SpringSet<T>& sp, const T* __restrict px,
                                         const T* __restrict py, const T* __restrict pz,
                                         const T* __restrict vx, const T* __restrict vy,
                                         const T* __restrict vz, T* __restrict fx, T* __restrict fy,
                                         T* __restrict fz) {
    // Its own dispatch on damped(), not with_force_term's: through that lambda GCC gave this
    // function 4% more instructions, and Verlet on the 32 pairs ran 4-7% slower (2026-12-25).
    using Set = SpringSet<T>;
    if (sp.damped())
        sp.scatter(typename Set::template ForceTerm<true>{&sp, px, py, pz, vx, vy, vz}, fx, fy, fz);
    else
        sp.scatter(typename Set::template ForceTerm<false>{&sp, px, py, pz, vx, vy, vz}, fx, fy,
                   fz);
}

/// The force loop over a run's springs (SpringSet::ForceTerm::run) in the kernels' instruction
/// set, out of line: the split sum's parts are inlined into every kernel that sums springs,
/// and these loops with them made a fused kernels' unit 17% longer to compile (measured beside
/// another build; docs/benchmarks.md, "Runs of springs in vectors"). (In
/// add_spring_forces, one a unit, they are inlined: out of line they cost 8-10 ns a sum on the
/// accuracy problems' 32 pairs, measured.)
template <typename T, bool Damped>
[[gnu::noinline]] void run_spring_forces(
    const typename SpringSet<T>::template ForceTerm<Damped>& term,
    const typename SpringSet<T>::Run& r, std::size_t first, std::size_t last, T* __restrict fx,
    T* __restrict fy, T* __restrict fz) {
    term.run_forces(r, first, last, fx, fy, fz);
}

/// SpringSet's ForceTerm, its runs' loops those of run_spring_forces.
template <typename T, bool Damped>
struct SplitForceTerm : SpringSet<T>::template ForceTerm<Damped> {
    void run_forces(const typename SpringSet<T>::Run& r, std::size_t first, std::size_t last,
                    T* __restrict fx, T* __restrict fy, T* __restrict fz) const {
        run_spring_forces<T, Damped>(*this, r, first, last, fx, fy, fz);
    }
};

/// SpringSet::sum_split, its runs' loops in the kernels' instruction set (SplitForceTerm).
template <typename T, typename RunParts>
inline void sum_spring_forces_split(const SpringSet<T>& sp, const T* __restrict px,
                                    const T* __restrict py, const T* __restrict pz,
                                    const T* __restrict vx, const T* __restrict vy,
                                    const T* __restrict vz, T* __restrict fx, T* __restrict fy,
                                    T* __restrict fz, std::size_t n, RunParts&& run_parts) {
    if (sp.damped())
        sp.sum_split_of(SplitForceTerm<T, true>{{&sp, px, py, pz, vx, vy, vz}}, fx, fy, fz, n,
                        run_parts);
    else
        sp.sum_split_of(SplitForceTerm<T, false>{{&sp, px, py, pz, vx, vy, vz}}, fx, fy, fz, n,
                        run_parts);
}

}  // namespace gust::detail::block::GUST_KERNEL_ISA
