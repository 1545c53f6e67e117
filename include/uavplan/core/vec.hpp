#pragma once
// Positions in the local frame: x east, y north, z up, metres (SPEC §2).
#include <Eigen/Core>

namespace uavplan {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

/// Horizontal projection of a local-frame position.
inline Vec2 horizontal(const Vec3& p) { return p.head<2>(); }

}  // namespace uavplan
