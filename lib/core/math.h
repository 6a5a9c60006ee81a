// Vector types used across shadelab. Rendering is in float; set-up that needs it uses double.
#pragma once

#include <glm/glm.hpp>

namespace shadelab {

using Vec2 = glm::vec2;
using Vec3 = glm::vec3;
using Vec4 = glm::vec4;
using Mat4 = glm::mat4;
using DVec3 = glm::dvec3;
using Color = glm::vec3;  // linear RGB intensity, one float per channel

inline bool IsFinite(float v) { return v - v == 0.0f; }
inline bool IsFinite(const Vec3& v) { return IsFinite(v.x) && IsFinite(v.y) && IsFinite(v.z); }

}  // namespace shadelab
