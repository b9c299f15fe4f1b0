#include "auriga/render/lighting.hpp"

#include <stdexcept>

#include "check.hpp"

namespace auriga::render {

void validate(const LightingConfig& c) {
  using detail::check_range;
  const std::string s = "lighting";
  check_range(s, "ambient_rgb", c.ambient_rgb, 0, 4);
  check_range(s, "light_rgb", c.light_rgb, 0, 4);
  check_range(s, "light_intensity", c.light_intensity, 0, 20);
  check_range(s, "light_azimuth_deg", c.light_azimuth_deg, -360, 360);
  check_range(s, "light_elevation_deg", c.light_elevation_deg, 0, 90);
  check_range(s, "specular_scale", c.specular_scale, 0, 20);
  check_range(s, "exposure", c.exposure, 0.01, 100);
  check_range(s, "gamma", c.gamma, 0.5, 4);
  check_range(s, "noise_sigma", c.noise_sigma, 0, 64);
  check_range(s, "vignetting", c.vignetting, 0, 1);
  check_range(s, "sky_rgb", c.sky_rgb, 0, 1);
}

std::vector<std::string> lighting_preset_names() {
  return {"nominal", "dim", "bright", "low_sun_glare", "coloured"};
}

LightingConfig lighting_preset(const std::string& name) {
  LightingConfig c;  // nominal: an evenly lit room, light from behind-left and above
  if (name == "nominal") return c;
  if (name == "dim") {
    c.ambient_rgb = {0.07, 0.07, 0.08};
    c.light_intensity = 0.30;
    c.noise_sigma = 5.0;
    c.vignetting = 0.35;
    c.sky_rgb = {0.14, 0.14, 0.15};
    return c;
  }
  if (name == "bright") {
    c.ambient_rgb = {0.55, 0.55, 0.56};
    c.light_intensity = 1.5;
    c.light_elevation_deg = 70.0;
    c.noise_sigma = 1.5;
    c.sky_rgb = {0.80, 0.80, 0.82};
    return c;
  }
  if (name == "low_sun_glare") {
    // a low light ahead of a car heading +x: its reflection on the glossy mat blinds part of the road
    c.ambient_rgb = {0.22, 0.22, 0.24};
    c.light_rgb = {1.0, 0.95, 0.85};
    c.light_intensity = 2.2;
    c.light_azimuth_deg = 0.0;
    c.light_elevation_deg = 12.0;
    c.specular_scale = 3.0;
    c.sky_rgb = {0.75, 0.72, 0.65};
    return c;
  }
  if (name == "coloured") {
    c.ambient_rgb = {0.12, 0.16, 0.30};
    c.light_rgb = {1.0, 0.70, 0.40};
    c.light_intensity = 1.1;
    c.light_azimuth_deg = 120.0;
    c.light_elevation_deg = 35.0;
    c.sky_rgb = {0.40, 0.33, 0.45};
    return c;
  }
  std::string known;
  for (const auto& n : lighting_preset_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("lighting preset '" + name + "': unknown (known: " + known + ")");
}

}  // namespace auriga::render
