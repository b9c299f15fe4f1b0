// Helpers shared by the scene builders (scene.cpp, scene_road.cpp).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "auriga/render/scene.hpp"

namespace auriga::render::detail {

/// Appends one triangle with a flat normal and colour.
void add_triangle(Batch& b, const Eigen::Vector3d& a, const Eigen::Vector3d& c, const Eigen::Vector3d& d,
                  const Eigen::Vector3d& normal, const std::array<double, 3>& rgb, std::uint32_t id,
                  const std::array<Eigen::Vector2d, 3>& uv);
/// Appends a quad (two triangles) a-b-c-d with uvs (0,0) (1,0) (1,1) (0,1).
void add_quad(Batch& b, const Eigen::Vector3d& a, const Eigen::Vector3d& c, const Eigen::Vector3d& d,
              const Eigen::Vector3d& e, const Eigen::Vector3d& normal, const std::array<double, 3>& rgb,
              std::uint32_t id);
/// A square floor of side config.ground_size_m centred on `center`.
void add_ground(Scene& scene, const SceneConfig& config, const Eigen::Vector2d& center);
/// A box standing on `base` (its bottom face centre), yawed; five faces (no bottom).
void add_box(Batch& b, const Eigen::Vector3d& base, double yaw, double lx, double ly, double lz,
             const std::array<double, 3>& rgb, std::uint32_t id);
/// Boxes, signs and traffic lights.
void add_props(Scene& scene, const std::vector<tracks::Prop>& props, const SceneConfig& config);


}  // namespace auriga::render::detail
