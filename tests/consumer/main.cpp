// Drops a ball for one second of simulated time and prints where it is.
#include <gust/physics.h>
#include <cstdio>

int main() {
    gust::WorldDesc desc;
    desc.settings.dt = 1.0 / 100.0;
    desc.forces.push_back(gust::GravityDesc{{0.0, -10.0, 0.0}});
    desc.particles.push_back({.position = {0.0, 10.0, 0.0}});
    auto made = gust::World<double>::create(desc);
    if (!made.ok()) {
        std::fputs(gust::format_errors(made.errors()).c_str(), stderr);
        return 1;
    }
    gust::World<double> world = std::move(made).value();
    for (int i = 0; i < 100; ++i) {
        if (world.step() != gust::StepStatus::Ok)
            return 1;
    }
    // Constant gravity is integrated exactly: y = 10 - 10 t^2 / 2 = 5 at t = 1.
    std::printf("y=%.12f\n", world.particles().y[0]);
    return 0;
}
