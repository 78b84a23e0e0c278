// Procedural textures of the orchard scenes (cv::Mat, BGR 8-bit): bark,
// fruit skins (apple blush and lenticels, orange and lemon pores), far
// foliage and ground. Deterministic in their seed. No VTK.
#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace pushview::sim {

// Grey modulation texture (mean ~0.85): fissures along v (the branch length).
cv::Mat bark_texture(uint32_t seed);
// Coloured skin: u = longitude, v = latitude (row 0 = stem pole).
cv::Mat fruit_texture(const std::string& type, const Eigen::Vector3d& rgb, const Eigen::Vector3d& rgb2,
                      uint32_t seed);
// Grey-green modulation of far canopies (leaf-sized blotches and dark gaps).
cv::Mat foliage_texture(uint32_t seed);
// Grass and soil, colour.
cv::Mat ground_texture(const Eigen::Vector3d& rgb, uint32_t seed);

}  // namespace pushview::sim
