// The camera's matrices (Eigen), private to render/ and its tests: the renderer draws with them.
// Public users of the camera see render/camera.h, which has no Eigen, so that they need not
// mind include order: <resolv.h>, which httplib.h includes, defines a `_res` macro that breaks
// Eigen 3.4 when it comes first.
#pragma once

#include <Eigen/Core>

#include "render/camera.h"

namespace rulelab::render {

// Where the eye is, in scene coordinates. REQUIRES: ValidateCamera(camera).ok().
Eigen::Vector3f EyePosition(const Camera& camera);

// World to eye coordinates (right-handed, looking down -z). REQUIRES: ValidateCamera(camera).ok().
Eigen::Matrix4f ViewMatrix(const Camera& camera);

// OpenGL's perspective projection (clip z in [-w, w]) for `aspect` = width / height.
// REQUIRES: ValidateCamera(camera).ok(), aspect > 0, 0 < near_m < far_m.
Eigen::Matrix4f ProjectionMatrix(const Camera& camera, float aspect, float near_m, float far_m);

// A right-handed look-at matrix; `up` must not be parallel to eye - centre.
Eigen::Matrix4f LookAt(const Eigen::Vector3f& eye, const Eigen::Vector3f& centre, const Eigen::Vector3f& up);

}  // namespace rulelab::render
