#include "gust/integrator.h"

#include <array>

namespace gust {
namespace {

constexpr std::array<std::string_view, 8> kNames = {
    "auto", "euler", "symplectic_euler", "midpoint", "rk4", "verlet", "boris", "implicit_euler"};

}  // namespace

std::string_view integrator_name(Integrator integrator) {
    return kNames[static_cast<std::size_t>(integrator)];
}

std::optional<Integrator> parse_integrator(std::string_view name) {
    for (std::size_t i = 0; i < kNames.size(); ++i) {
        if (kNames[i] == name)
            return static_cast<Integrator>(i);
    }
    return std::nullopt;
}

std::span<const std::string_view> integrator_names() {
    return kNames;
}

int integrator_order(Integrator integrator) {
    switch (integrator) {
        case Integrator::Auto:
            return 0;
        case Integrator::Euler:
            return 1;
        case Integrator::SymplecticEuler:
            return 1;
        case Integrator::Midpoint:
            return 2;
        case Integrator::Rk4:
            return 4;
        case Integrator::Verlet:
            return 2;
        case Integrator::Boris:
            return 2;
        case Integrator::ImplicitEuler:
            return 1;
    }
    return 0;
}

double constant_force_drift(Integrator integrator) {
    switch (integrator) {
        case Integrator::Auto:
        case Integrator::Euler:
            return 0.0;
        case Integrator::SymplecticEuler:
        case Integrator::ImplicitEuler:
            return 1.0;
        case Integrator::Midpoint:
        case Integrator::Rk4:
        case Integrator::Verlet:
        case Integrator::Boris:
            return 0.5;
    }
    return 0.0;
}

}  // namespace gust
