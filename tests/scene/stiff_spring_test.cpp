// The stiff-spring warning: w_max dt against the integrator's stability limit.
#include <catch2/catch.hpp>
#include <string>

#include "engine/scene/stiff_spring_check.h"
#include "gust/scene_loader.h"
#include "gust/step_plan.h"
#include "tests/scene/scene_compare.h"

using namespace gust;
using namespace gust::scene;

namespace {

/// Two unit masses on a spring of stiffness 50 (w = sqrt(2 * 50) = 10 rad/s exactly, which is
/// also the Gershgorin bound), then a second, stiffer one (k = 200 against a pinned particle:
/// w^2 = 200). dt and the integrator are filled in.
std::string pair_scene(const std::string& integrator, double dt) {
    return "[simulation]\n"
           "integrator = \"" +
           integrator +
           "\"\n"
           "dt = " +
           std::to_string(dt) +
           "\n"
           "[[particles]]\nposition = [0, 0, 0]\n"
           "[[particles]]\nposition = [1, 0, 0]\n"
           "[[springs]]\na = 0\nb = 1\nstiffness = 50.0\n";
}

std::vector<Diagnostic> warnings(const std::string& text, const LoadOptions& options = {}) {
    auto result = parse_scene(text, "stiff.toml", options);
    for (const auto& e : result.errors)
        UNSCOPED_INFO(e.to_string());
    REQUIRE(result);
    return result.scene->warnings;
}

}  // namespace

TEST_CASE("a spring past the stability limit is warned about at its stiffness key",
          "[scene][warning]") {
    REQUIRE(stability_limit(Integrator::Verlet, 0.0) == Approx(2.0).epsilon(1e-9));
    // w dt = 10 * 0.19 = 1.9 < 2: stable.
    CHECK(warnings(pair_scene("verlet", 0.19)).empty());
    // w dt = 2.1 > 2.
    const auto w = warnings(pair_scene("verlet", 0.21));
    REQUIRE(w.size() == 1);
    CHECK(w[0].severity == Severity::Warning);
    CHECK(w[0].location == Location{11, 1});
    CHECK_THAT(w[0].to_string(),
               Catch::StartsWith("stiff.toml:11:1: warning: spring 0 (stiffness 50 N/m) is too "
                                 "stiff for integrator 'verlet' at dt = 0.21 s: w*dt = 2.1"));
    CHECK_THAT(w[0].message, Catch::Contains("use dt <= 0.2 s"));
}

TEST_CASE("the warning points at the stiffest spring", "[scene][warning]") {
    const std::string text = pair_scene("symplectic_euler", 0.1) +
                             "[[particles]]\nposition = [0, 5, 0]\npinned = true\n"
                             "[[springs]]\na = 1\nb = 2\nstiffness = 900.0\ndamping = 3.0\n";
    const auto w = warnings(text);
    REQUIRE(w.size() == 1);
    CHECK(w[0].location == Location{18, 1});
    CHECK_THAT(w[0].message, Catch::StartsWith("spring 1 (stiffness 900 N/m)"));
    // zeta = k_d / (2 sqrt(k_s m)) = 3 / (2 * 30) = 0.05
    CHECK_THAT(w[0].message, Catch::Contains("at damping ratio 0.05"));
}

TEST_CASE("no stiff-spring warning for auto and implicit Euler", "[scene][warning]") {
    CHECK(warnings(pair_scene("auto", 1.0)).empty());
    CHECK(warnings(pair_scene("implicit_euler", 1.0)).empty());
}

TEST_CASE("explicit Euler is warned about on an undamped spring at any dt", "[scene][warning]") {
    const auto w = warnings(pair_scene("euler", 0.001));
    REQUIRE(w.size() == 1);
    CHECK_THAT(w[0].message, Catch::Contains("unstable on an undamped spring at any dt"));
}

TEST_CASE("the warning follows the command-line dt and integrator", "[scene][warning]") {
    const std::string text = pair_scene("verlet", 0.01);
    CHECK(warnings(text).empty());
    LoadOptions larger_dt;
    larger_dt.dt = 0.5;
    CHECK(warnings(text, larger_dt).size() == 1);
    LoadOptions implicit;
    implicit.dt = 0.5;
    implicit.integrator = Integrator::ImplicitEuler;
    CHECK(warnings(text, implicit).empty());
}

TEST_CASE("a scene built in code gets an unlocated warning", "[scene][warning]") {
    SceneDesc s;
    s.world.settings.integrator = Integrator::Verlet;
    s.world.settings.dt = 1.0;
    s.world.particles.resize(2);
    s.world.particles[1].position = {1.0, 0.0, 0.0};
    s.world.springs = {SpringDesc{0, 1, 50.0, 0.0, -1.0}};
    const auto w = check_spring_stiffness(s);
    REQUIRE(w);
    CHECK_FALSE(w->location.known());
}

TEST_CASE("auto is checked as the integrator it resolves to", "[scene][warning]") {
    // A magnetic field and a charge make auto pick Boris, whatever the springs.
    const std::string text = pair_scene("auto", 0.5) +
                             "[[forces]]\ntype = \"magnetic\"\nfield = [0, 0, 1]\n"
                             "[[particles]]\nposition = [0, 3, 0]\ncharge = 1.0\n";
    const auto w = warnings(text);
    REQUIRE(w.size() == 1);
    CHECK_THAT(w[0].message, Catch::Contains("integrator 'boris' (chosen by 'auto') at dt = 0.5"));
    CHECK_THAT(w[0].message, Catch::EndsWith("or integrator 'implicit_euler'"));
}
