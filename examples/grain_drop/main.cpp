// A user's program against the installed core (find_package(saltation), CMakeLists.txt here): a
// scene built from text, two grains at rest on the bottom wall and a third dropped onto them,
// stepped for 0.3 s; it prints the dropped grain's height and the kinetic energy as the grains
// collide. The contacts have no friction: the falling grain wedges the two apart, and all three
// come to rest on the wall.
#include <saltation/run/scene_run.hpp>
#include <saltation/run/scene_steps.hpp>

#include <cstdio>
#include <iostream>

int main() {
  const saltation::Scene scene = saltation::parse_scene(R"(
    [scene]
    dimension = 2
    duration_s = 0.3
    [domain]
    length_D = 10
    height_D = 20
    [contact]
    tau_c = 0.05
    restitution = 0.5
    [bed]
    source = "grains"
    [[grain]]
    x = 4.5
    y = 0.5
    [[grain]]
    x = 5.5
    y = 0.5
    [[grain]]
    x = 5.0
    y = 6.0
  )", "grain_drop");
  saltation::SceneSteps steps(scene, saltation::initial_grains(scene, std::cout));
  const std::uint64_t every = steps.steps_in(0.05);  // seconds
  std::printf("%8s %12s %14s %9s\n", "t (s)", "y_drop (D)", "kinetic (mgD)", "contacts");
  while (steps.sim().steps() < steps.total_steps()) {
    for (std::uint64_t k = 0; k < every; ++k) steps.step();
    const saltation::Grains& g = steps.sim().grains();  // in memory order: find the grain by id
    std::size_t drop = 0;
    while (g.id[drop] != 2) ++drop;
    std::printf("%8.3f %12.4f %14.6g %9zu\n", steps.time_s(), g.y[drop], g.kinetic_energy(),
                steps.sim().last_step().contacts);
  }
  const saltation::Grains& g = steps.sim().grains();
  for (std::size_t k = 0; k < g.size(); ++k) std::printf("grain %u at rest at x = %.3f D, y = %.3f D\n", g.id[k], g.x[k], g.y[k]);
  return 0;
}
