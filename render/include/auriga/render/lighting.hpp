// Scene lighting and the sensor's response: ambient + one directional light, specular
// glare, exposure, gamma, seeded per-frame sensor noise and optional vignetting.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace auriga::render {

/// Light and sensor settings. Colours are linear RGB, 0..1 per channel.
struct LightingConfig {
  std::array<double, 3> ambient_rgb = {0.30, 0.30, 0.32};  // ambient light colour x intensity
  std::array<double, 3> light_rgb = {1.0, 1.0, 1.0};       // directional light colour
  double light_intensity = 1.0;        // directional light scale
  double light_azimuth_deg = 200.0;    // direction the light comes FROM, world, from +x CCW
  double light_elevation_deg = 55.0;   // height of the light above the horizon
  double specular_scale = 1.0;         // multiplies every material's specular strength
  double exposure = 1.0;               // linear gain before gamma
  double gamma = 2.2;                  // display gamma (output = linear^(1/gamma))
  double noise_sigma = 2.0;            // sensor noise, standard deviation in 8-bit levels
  double vignetting = 0.0;             // brightness loss at the image corners, 0..1
  std::array<double, 3> sky_rgb = {0.55, 0.56, 0.58};      // what lies beyond the floor (walls)
};

template <class Ar>
void fields(Ar& ar, LightingConfig& c) {
  ar("ambient_rgb", c.ambient_rgb, "", 0, 4, "ambient light, linear RGB");
  ar("light_rgb", c.light_rgb, "", 0, 4, "directional light colour, linear RGB");
  ar("light_intensity", c.light_intensity, "", 0, 20, "directional light scale");
  ar("light_azimuth_deg", c.light_azimuth_deg, "deg", -360, 360,
     "direction the light comes from, world frame, from +x counter-clockwise");
  ar("light_elevation_deg", c.light_elevation_deg, "deg", 0, 90, "light height above the horizon");
  ar("specular_scale", c.specular_scale, "", 0, 20, "scale of every material's specular term");
  ar("exposure", c.exposure, "", 0.01, 100, "linear gain before gamma");
  ar("gamma", c.gamma, "", 0.5, 4, "display gamma");
  ar("noise_sigma", c.noise_sigma, "DN", 0, 64, "sensor noise std-dev in 8-bit levels");
  ar("vignetting", c.vignetting, "", 0, 1, "brightness loss at the corners");
  ar("sky_rgb", c.sky_rgb, "", 0, 1, "background beyond the floor, linear RGB");
}

/// Throws std::invalid_argument "lighting.field = value: rule".
void validate(const LightingConfig& c);

/// Named presets spanning the paper's "varying lighting conditions":
/// "nominal", "dim", "bright", "low_sun_glare", "coloured".
std::vector<std::string> lighting_preset_names();
/// Throws std::invalid_argument listing the known names.
LightingConfig lighting_preset(const std::string& name);

}  // namespace auriga::render
