#include "sim/sim_config.h"

namespace rvinav {

void SimConfig::validate(const std::string& source) const {
  check_range(source, "forward_step", forward_step, 0.01, 2.0);
  check_range(source, "turn_angle_deg", turn_angle_deg, 1.0, 180.0);
  check_range(source, "max_steps", max_steps, 1, 100000);
  check_range(source, "num_views", num_views, 1, 72);
  check_range(source, "stop_radius", stop_radius, 0.0, 5.0);
  camera.validate(source + ".camera");
}

FollowerConfig SimConfig::follower() const {
  FollowerConfig f;
  f.forward_step = forward_step;
  f.turn_angle_deg = turn_angle_deg;
  f.stop_radius = stop_radius;
  f.max_steps = max_steps;
  return f;
}

RenderFlags SimConfig::render_flags() const {
  RenderFlags f;
  f.rgb = true;
  f.depth = true;
  f.semantic = render_semantic;
  f.instance = render_instance;
  return f;
}

void to_json(Json& j, const SimConfig& c) {
  j = Json{{"forward_step", c.forward_step}, {"turn_angle_deg", c.turn_angle_deg}, {"max_steps", c.max_steps},
           {"num_views", c.num_views},       {"camera", c.camera},                 {"render_semantic", c.render_semantic},
           {"render_instance", c.render_instance}, {"stop_radius", c.stop_radius}, {"navmesh", c.navmesh}};
}

void from_json(const Json& j, SimConfig& c) {
  c = SimConfig{};
  c.forward_step = j.value("forward_step", c.forward_step);
  c.turn_angle_deg = j.value("turn_angle_deg", c.turn_angle_deg);
  c.max_steps = j.value("max_steps", c.max_steps);
  c.num_views = j.value("num_views", c.num_views);
  if (j.contains("camera")) j.at("camera").get_to(c.camera);
  c.render_semantic = j.value("render_semantic", c.render_semantic);
  c.render_instance = j.value("render_instance", c.render_instance);
  c.stop_radius = j.value("stop_radius", c.stop_radius);
  if (j.contains("navmesh")) j.at("navmesh").get_to(c.navmesh);
}

}  // namespace rvinav
