#include "render/renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>

#include <Eigen/Geometry>

#include "render/camera_math.h"
#include "render/gl.h"
#include "render/shaders.h"

namespace rulelab::render {
namespace {

// Shadow map side: at least about one texel per pixel across the scene. 1024 is that up to
// 1280x720 (a 2048 map looked the same there and made frames 4 to 9 ms slower, mostly clearing
// 16 MB); 1920x1080 gets 2048 (docs/renderer.md).
int ShadowMapSize(int width, int height) { return std::max(width, height) > 1280 ? 2048 : 1024; }
constexpr int kSamples = 4;  // MSAA: about 2 ms of a 16 ms frame at 640x480 (docs/renderer.md)
constexpr int kInstanceFloats = 14;  // centre 3, rotation 4, size 3, colour 3, kind 1
constexpr Rgb kBackground{0.86f, 0.88f, 0.91f};    // sRGB, a pale grey-blue
constexpr Rgb kGroundColour{0.70f, 0.69f, 0.67f};  // sRGB, warm grey
// Towards the sun: high (about 55 degrees) and from the front left, so that in the front view
// shadows fall behind and to the right of objects, and the three visible faces of a block
// get three different brightnesses.
constexpr float kToSunRaw[3] = {-0.45f, -0.55f, 1.0f};
// Label visibility: how much nearer than the anchor the depth buffer may be (see LabelAnchor).
constexpr float kAnchorToleranceM = 0.01f;
constexpr float kAnchorToleranceRel = 0.002f;

Eigen::Vector3f ToEigen(const Vec3& v) { return {v[0], v[1], v[2]}; }

Eigen::Vector3f ToSun() { return Eigen::Vector3f(kToSunRaw[0], kToSunRaw[1], kToSunRaw[2]).normalized(); }

bool Finite(const Vec3& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }
bool Finite(const Quat& q) {
  return std::isfinite(q[0]) && std::isfinite(q[1]) && std::isfinite(q[2]) && std::isfinite(q[3]);
}

// The world's floor, if it has one: drawn with ground shading instead of the renderer's plane.
bool IsGround(const ScenePart& part) { return part.role == "floor" && part.shape == PartShape::kCuboid; }

// ---- Meshes -------------------------------------------------------------------------------

struct MeshData {
  std::vector<float> vertices;  // x y z nx ny nz
  std::vector<uint32_t> indices;
};

// A cube of side 1 centred at the origin, four vertices per face so each face has its normal.
MeshData UnitCube() {
  // Normal, then two in-face axes u, v with u x v = normal (counter-clockwise from outside).
  static constexpr float kFaces[6][3][3] = {
      {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}},  {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
      {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}},  {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
      {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {0, 1, 0}, {1, 0, 0}},
  };
  static constexpr float kCorners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  MeshData m;
  for (const auto& f : kFaces) {
    const auto base = uint32_t(m.vertices.size() / 6);
    for (const auto& c : kCorners) {
      for (int k = 0; k < 3; ++k) m.vertices.push_back(0.5f * (f[0][k] + c[0] * f[1][k] + c[1] * f[2][k]));
      for (int k = 0; k < 3; ++k) m.vertices.push_back(f[0][k]);
    }
    for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(base + i);
  }
  return m;
}

// A UV sphere of diameter 1 centred at the origin. 48 x 24 keeps the silhouette round at the
// largest size a ball takes on screen (a few hundred pixels at 1920x1080).
MeshData UnitSphere() {
  constexpr int kSlices = 48;
  constexpr int kStacks = 24;
  constexpr float kPi = 3.14159265358979f;
  MeshData m;
  for (int i = 0; i <= kStacks; ++i) {
    const float theta = kPi * float(i) / kStacks;  // from the north pole
    for (int j = 0; j <= kSlices; ++j) {
      const float phi = 2.0f * kPi * float(j) / kSlices;
      const float n[3] = {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
      for (float c : n) m.vertices.push_back(0.5f * c);
      for (float c : n) m.vertices.push_back(c);
    }
  }
  for (int i = 0; i < kStacks; ++i) {
    for (int j = 0; j < kSlices; ++j) {
      const auto a = uint32_t(i * (kSlices + 1) + j);
      const uint32_t b = a + kSlices + 1;  // one stack south: (a, b, b+1) is counter-clockwise from outside
      for (uint32_t k : {a, b, b + 1, a, b + 1, a + 1}) m.indices.push_back(k);
    }
  }
  return m;
}

// ---- GL helpers ---------------------------------------------------------------------------

Result<GLuint> CompileShader(GLenum type, const char* source, const char* name) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok == GL_TRUE) return shader;
  std::string log(4096, '\0');
  GLsizei length = 0;
  glGetShaderInfoLog(shader, GLsizei(log.size()), &length, log.data());
  log.resize(length);
  glDeleteShader(shader);
  return Error::Internal(std::string("shader ") + name + " does not compile: " + log);
}

Result<GLuint> LinkProgram(const char* vertex, const char* fragment, const char* name) {
  RULELAB_ASSIGN_OR_RETURN(const GLuint vs, CompileShader(GL_VERTEX_SHADER, vertex, name));
  auto fs = CompileShader(GL_FRAGMENT_SHADER, fragment, name);
  if (!fs.ok()) {
    glDeleteShader(vs);
    return fs.error();
  }
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, *fs);
  glLinkProgram(program);
  glDeleteShader(vs);  // flagged for deletion; freed with the program
  glDeleteShader(*fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok == GL_TRUE) return program;
  std::string log(4096, '\0');
  GLsizei length = 0;
  glGetProgramInfoLog(program, GLsizei(log.size()), &length, log.data());
  log.resize(length);
  glDeleteProgram(program);
  return Error::Internal(std::string("program ") + name + " does not link: " + log);
}

Status CheckGl(const char* stage) {
  const GLenum e = glGetError();
  if (e == GL_NO_ERROR) return Status::Ok();
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", unsigned(e));
  return Error::Internal(std::string("OpenGL error ") + code + " during " + stage);
}

void UniformMatrix(GLint location, const Eigen::Matrix4f& m) {
  glUniformMatrix4fv(location, 1, GL_FALSE, m.data());  // Eigen is column-major, as GL expects
}

// ---- Per-frame geometry -------------------------------------------------------------------

// The renderer's own ground plane reaches this many scene radii from the centre in x and y.
constexpr float kGroundHalfSide = 10.0f;

// A sphere around the shadow casters (every part but the ground), the lowest point of all, and
// how far from the sphere's centre anything reaches (the ground plane included).
struct SceneBounds {
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();
  float radius = 0.0f;
  float min_z = 0.0f;
  float reach = 0.0f;
  bool has_floor = false;
};

SceneBounds ComputeBounds(const Scene& scene) {
  SceneBounds b;
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity());
  Eigen::Vector3f hi = -lo;
  float min_z = std::numeric_limits<float>::infinity();
  for (const ScenePart& p : scene.parts) {
    const Eigen::Vector3f c = ToEigen(p.position);
    Eigen::Vector3f half;  // the part's axis-aligned half extents
    if (p.shape == PartShape::kSphere) {
      half.setConstant(p.size[0]);
    } else {
      const Eigen::Quaternionf q(p.rotation[0], p.rotation[1], p.rotation[2], p.rotation[3]);
      const Eigen::Matrix3f r = q.normalized().toRotationMatrix();
      half = r.cwiseAbs() * (0.5f * ToEigen(p.size));
    }
    min_z = std::min(min_z, c.z() - half.z());
    if (IsGround(p)) {
      b.has_floor = true;
      continue;
    }
    lo = lo.cwiseMin(c - half);
    hi = hi.cwiseMax(c + half);
  }
  if (lo.x() <= hi.x()) {
    b.centre = 0.5f * (lo + hi);
    b.radius = 0.5f * (hi - lo).norm();
  } else {  // nothing but ground, or nothing at all
    b.centre = ToEigen(scene.focus);
  }
  b.radius = std::max(b.radius, std::isfinite(scene.extent) && scene.extent > 0 ? scene.extent : 1.0f);
  b.min_z = std::isfinite(min_z) ? min_z : scene.focus[2];
  b.reach = b.has_floor ? b.radius : std::sqrt(2.0f) * kGroundHalfSide * b.radius + std::abs(b.centre.z() - b.min_z);
  for (const ScenePart& p : scene.parts) {
    const float part_radius = p.shape == PartShape::kSphere ? p.size[0] : 0.5f * ToEigen(p.size).norm();
    b.reach = std::max(b.reach, (ToEigen(p.position) - b.centre).norm() + part_radius);
  }
  return b;
}

void AppendInstance(std::vector<float>& out, const Vec3& centre, const Quat& rotation_wxyz, const Vec3& size,
                    const Rgb& colour, int kind) {
  const Eigen::Quaternionf q =
      Eigen::Quaternionf(rotation_wxyz[0], rotation_wxyz[1], rotation_wxyz[2], rotation_wxyz[3]).normalized();
  const float values[kInstanceFloats] = {centre[0], centre[1], centre[2], q.x(), q.y(), q.z(), q.w(),
                                         size[0],   size[1],   size[2],   colour[0], colour[1], colour[2],
                                         float(kind)};
  out.insert(out.end(), values, values + kInstanceFloats);
}

// Instances ordered [casting cuboids][ground][spheres], so that the shadow pass can skip the
// ground with two contiguous draws.
struct InstanceRanges {
  int casting_cuboids = 0;
  int ground = 0;
  int spheres = 0;
};

InstanceRanges BuildInstances(const Scene& scene, const SceneBounds& bounds, std::vector<float>& out) {
  out.clear();
  InstanceRanges n;
  for (const ScenePart& p : scene.parts) {
    if (p.shape != PartShape::kCuboid || IsGround(p)) continue;
    AppendInstance(out, p.position, p.rotation, p.size, p.colour, shaders::kKindCuboid);
    ++n.casting_cuboids;
  }
  for (const ScenePart& p : scene.parts) {
    if (!IsGround(p)) continue;
    AppendInstance(out, p.position, p.rotation, p.size, p.colour, shaders::kKindGround);
    ++n.ground;
  }
  if (!bounds.has_floor) {
    const float side = 2.0f * kGroundHalfSide * bounds.radius;
    const float thickness = 0.05f * bounds.radius;
    AppendInstance(out, {bounds.centre.x(), bounds.centre.y(), bounds.min_z - 0.5f * thickness}, {1, 0, 0, 0},
                   {side, side, thickness}, kGroundColour, shaders::kKindGround);
    ++n.ground;
  }
  for (const ScenePart& p : scene.parts) {
    if (p.shape != PartShape::kSphere) continue;
    const float d = 2.0f * p.size[0];
    AppendInstance(out, p.position, p.rotation, {d, d, d}, p.colour, shaders::kKindSphere);
    ++n.spheres;
  }
  return n;
}

}  // namespace

// ---- The renderer -------------------------------------------------------------------------

struct Renderer::Impl {
  struct Mesh {
    GLuint vao = 0, vertices = 0, indices = 0;
    GLsizei index_count = 0;
  };

  OSMesaContext context = nullptr;
  // OSMesa makes a context current only together with a colour buffer. Frames are drawn into
  // framebuffer objects, so the default framebuffer is a single pixel nobody reads.
  std::array<uint8_t, 4> default_buffer{};

  GLuint shadow_program = 0, main_program = 0;
  GLint shadow_u_light_vp = -1;
  GLint u_view_projection = -1, u_light_view_projection = -1, u_normal_offset = -1, u_shadow_map = -1,
        u_to_sun = -1, u_eye = -1, u_background = -1;
  Mesh cube, sphere;
  GLuint instance_buffer = 0;
  GLuint shadow_fbo = 0, shadow_map = 0;
  int shadow_map_size = 0;
  // Multisampled target, and the single-sampled one it resolves into for reading back.
  GLuint ms_fbo = 0, ms_colour = 0, ms_depth = 0;
  GLuint resolve_fbo = 0, resolve_colour = 0, resolve_depth = 0;
  int target_width = 0, target_height = 0;

  std::vector<float> instances;  // scratch, kept to avoid reallocating every frame
  std::vector<uint8_t> rgba;

  // Destroying the context frees every GL object it owns.
  ~Impl() {
    if (context != nullptr) OSMesaDestroyContext(context);
  }

  bool MakeCurrent() {
    return OSMesaMakeCurrent(context, default_buffer.data(), GL_UNSIGNED_BYTE, 1, 1) == GL_TRUE;
  }

  Status Setup();
  Mesh Upload(const MeshData& data);
  void BindInstances(const Mesh& mesh, int first);
  void DrawInstances(const Mesh& mesh, int first, int count);
  Status EnsureTargets(int width, int height);
  Result<Frame> DrawFrame(const Scene& scene, const RenderOptions& options);
};

namespace {

// Makes a context current for a scope and leaves none current after it.
class CurrentContext {
 public:
  explicit CurrentContext(bool made_current) : ok_(made_current) {}
  ~CurrentContext() { OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0); }
  CurrentContext(const CurrentContext&) = delete;
  CurrentContext& operator=(const CurrentContext&) = delete;
  bool ok() const { return ok_; }

 private:
  bool ok_;
};

// A scene with one of each shape, drawn once by Create so llvmpipe compiles its shader variants.
Scene WarmUpScene() {
  Scene s;
  ScenePart cube;
  cube.size = {0.1f, 0.1f, 0.1f};
  s.parts.push_back(cube);
  ScenePart ball;
  ball.shape = PartShape::kSphere;
  ball.size = {0.05f, 0, 0};
  ball.position = {0.2f, 0, 0};
  s.parts.push_back(ball);
  s.extent = 0.3f;
  return s;
}

}  // namespace

Renderer::Impl::Mesh Renderer::Impl::Upload(const MeshData& data) {
  Mesh m;
  m.index_count = GLsizei(data.indices.size());
  glGenVertexArrays(1, &m.vao);
  glBindVertexArray(m.vao);
  glGenBuffers(1, &m.vertices);
  glBindBuffer(GL_ARRAY_BUFFER, m.vertices);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.vertices.size() * sizeof(float)), data.vertices.data(),
               GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
  glGenBuffers(1, &m.indices);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.indices);  // recorded in the VAO
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(data.indices.size() * sizeof(uint32_t)), data.indices.data(),
               GL_STATIC_DRAW);
  for (GLuint location = 2; location <= 5; ++location) {
    glEnableVertexAttribArray(location);
    glVertexAttribDivisor(location, 1);
  }
  glBindVertexArray(0);
  return m;
}

// Points the per-instance attributes at instance `first` of the instance buffer. (GL 3.3 has
// no base-instance draw, so the offset goes into the attribute pointers.)
void Renderer::Impl::BindInstances(const Mesh& mesh, int first) {
  constexpr GLsizei kStride = kInstanceFloats * sizeof(float);
  const auto at = [&](int float_offset) {
    return reinterpret_cast<void*>((size_t(first) * kInstanceFloats + float_offset) * sizeof(float));
  };
  glBindVertexArray(mesh.vao);
  glBindBuffer(GL_ARRAY_BUFFER, instance_buffer);
  glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, kStride, at(0));
  glVertexAttribPointer(3, 4, GL_FLOAT, GL_FALSE, kStride, at(3));
  glVertexAttribPointer(4, 3, GL_FLOAT, GL_FALSE, kStride, at(7));
  glVertexAttribPointer(5, 4, GL_FLOAT, GL_FALSE, kStride, at(10));
}

void Renderer::Impl::DrawInstances(const Mesh& mesh, int first, int count) {
  if (count == 0) return;
  BindInstances(mesh, first);
  glDrawElementsInstanced(GL_TRIANGLES, mesh.index_count, GL_UNSIGNED_INT, nullptr, count);
}

Status Renderer::Impl::Setup() {
  RULELAB_ASSIGN_OR_RETURN(shadow_program,
                           LinkProgram(shaders::kShadowVertex, shaders::kShadowFragment, "shadow"));
  RULELAB_ASSIGN_OR_RETURN(main_program, LinkProgram(shaders::kMainVertex, shaders::kMainFragment, "main"));
  shadow_u_light_vp = glGetUniformLocation(shadow_program, "u_light_view_projection");
  u_view_projection = glGetUniformLocation(main_program, "u_view_projection");
  u_light_view_projection = glGetUniformLocation(main_program, "u_light_view_projection");
  u_normal_offset = glGetUniformLocation(main_program, "u_normal_offset");
  u_shadow_map = glGetUniformLocation(main_program, "u_shadow_map");
  u_to_sun = glGetUniformLocation(main_program, "u_to_sun");
  u_eye = glGetUniformLocation(main_program, "u_eye");
  u_background = glGetUniformLocation(main_program, "u_background");

  glGenBuffers(1, &instance_buffer);
  cube = Upload(UnitCube());
  sphere = Upload(UnitSphere());

  glGenTextures(1, &shadow_map);
  glBindTexture(GL_TEXTURE_2D, shadow_map);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  // Outside the map nothing casts: the border is "far", i.e. lit.
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_BORDER);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_BORDER);
  const float border[4] = {1, 1, 1, 1};
  glTexParameterfv(GL_TEXTURE_2D, GL_TEXTURE_BORDER_COLOR, border);
  glGenFramebuffers(1, &shadow_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo);
  glDrawBuffer(GL_NONE);
  glReadBuffer(GL_NONE);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);

  glUseProgram(main_program);
  glUniform1i(u_shadow_map, 0);
  const Eigen::Vector3f to_sun = ToSun();
  glUniform3f(u_to_sun, to_sun.x(), to_sun.y(), to_sun.z());
  glUniform3f(u_background, kBackground[0], kBackground[1], kBackground[2]);
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_CULL_FACE);  // every mesh is closed
  return CheckGl("setup");
}

// (Re)allocates the render targets and the shadow map when the frame size changes; a pool
// serving mixed sizes pays this (a few allocations) only on a change.
Status Renderer::Impl::EnsureTargets(int width, int height) {
  if (width == target_width && height == target_height) return Status::Ok();
  const int shadow_size = ShadowMapSize(width, height);
  if (shadow_size != shadow_map_size) {
    glBindTexture(GL_TEXTURE_2D, shadow_map);
    // Fixed-point depth: the lookup's reference depth is clamped to [0, 1], so ground beyond
    // the light's far plane compares as "at the far plane" rather than as always shadowed.
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, shadow_size, shadow_size, 0, GL_DEPTH_COMPONENT,
                 GL_UNSIGNED_INT, nullptr);
    glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, shadow_map, 0);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      target_width = target_height = 0;
      return Error::Internal("shadow map framebuffer is incomplete");
    }
    shadow_map_size = shadow_size;
  }
  if (ms_fbo == 0) {
    glGenFramebuffers(1, &ms_fbo);
    glGenFramebuffers(1, &resolve_fbo);
    glGenRenderbuffers(1, &ms_colour);
    glGenRenderbuffers(1, &ms_depth);
    glGenRenderbuffers(1, &resolve_colour);
    glGenRenderbuffers(1, &resolve_depth);
  }
  glBindRenderbuffer(GL_RENDERBUFFER, ms_colour);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, kSamples, GL_RGBA8, width, height);
  glBindRenderbuffer(GL_RENDERBUFFER, ms_depth);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, kSamples, GL_DEPTH_COMPONENT24, width, height);
  glBindRenderbuffer(GL_RENDERBUFFER, resolve_colour);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  glBindRenderbuffer(GL_RENDERBUFFER, resolve_depth);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
  for (auto [fbo, colour, depth] : {std::array<GLuint, 3>{ms_fbo, ms_colour, ms_depth},
                                    std::array<GLuint, 3>{resolve_fbo, resolve_colour, resolve_depth}}) {
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      target_width = target_height = 0;
      return Error::Internal("render target framebuffer is incomplete at " + std::to_string(width) + "x" +
                             std::to_string(height));
    }
  }
  target_width = width;
  target_height = height;
  return CheckGl("allocating render targets");
}

Result<Frame> Renderer::Impl::DrawFrame(const Scene& scene, const RenderOptions& options) {
  const int width = options.width;
  const int height = options.height;
  RULELAB_RETURN_IF_ERROR(EnsureTargets(width, height));

  // Stage 1: instances, and the bounds that fit the shadow map, the ground and the depth range.
  const SceneBounds bounds = ComputeBounds(scene);
  const InstanceRanges ranges = BuildInstances(scene, bounds, instances);
  glBindBuffer(GL_ARRAY_BUFFER, instance_buffer);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(instances.size() * sizeof(float)), instances.data(), GL_STREAM_DRAW);
  const int first_sphere = ranges.casting_cuboids + ranges.ground;

  // Stage 2: the shadow map, an orthographic view from the sun that just holds the casters.
  const Eigen::Vector3f to_sun = ToSun();
  const float r = bounds.radius;
  const Eigen::Matrix4f light_view = LookAt(bounds.centre + 2.0f * r * to_sun, bounds.centre, Eigen::Vector3f::UnitZ());
  Eigen::Matrix4f light_projection = Eigen::Matrix4f::Identity();  // glOrtho(-r, r, -r, r, r, 4r)
  light_projection(0, 0) = 1.0f / r;
  light_projection(1, 1) = 1.0f / r;
  light_projection(2, 2) = -2.0f / (3.0f * r);
  light_projection(2, 3) = -5.0f / 3.0f;
  const Eigen::Matrix4f light_vp = light_projection * light_view;
  glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo);
  glViewport(0, 0, shadow_map_size, shadow_map_size);
  glClear(GL_DEPTH_BUFFER_BIT);
  glUseProgram(shadow_program);
  UniformMatrix(shadow_u_light_vp, light_vp);
  // Slope-scaled offset: faces at a grazing angle to the sun need more to stay unshadowed.
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(2.0f, 2.0f);
  DrawInstances(cube, 0, ranges.casting_cuboids);
  DrawInstances(sphere, first_sphere, ranges.spheres);
  glDisable(GL_POLYGON_OFFSET_FILL);

  // Stage 3: the lit frame, multisampled.
  const Camera& camera = options.camera;
  const Eigen::Vector3f eye = EyePosition(camera);
  const float near_m = 0.02f * camera.distance;
  const float far_m = camera.distance + (ToEigen(camera.target) - bounds.centre).norm() + bounds.reach;
  const Eigen::Matrix4f view_projection =
      ProjectionMatrix(camera, float(width) / float(height), near_m, far_m) * ViewMatrix(camera);
  glBindFramebuffer(GL_FRAMEBUFFER, ms_fbo);
  glViewport(0, 0, width, height);
  glClearColor(kBackground[0], kBackground[1], kBackground[2], 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glUseProgram(main_program);
  UniformMatrix(u_view_projection, view_projection);
  UniformMatrix(u_light_view_projection, light_vp);
  glUniform1f(u_normal_offset, 1.5f * 2.0f * r / float(shadow_map_size));
  glUniform3f(u_eye, eye.x(), eye.y(), eye.z());
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, shadow_map);
  DrawInstances(cube, 0, first_sphere);
  DrawInstances(sphere, first_sphere, ranges.spheres);

  // Stage 4: resolve the samples (depth takes one sample per pixel), then read the colour back.
  glBindFramebuffer(GL_READ_FRAMEBUFFER, ms_fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo);
  glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo);
  glFinish();  // llvmpipe renders asynchronously; finish before reading (docs/design.md §5.2)
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  rgba.resize(size_t(width) * height * 4);
  // RGBA is Mesa's fast path (a copy); dropping alpha and flipping rows here costs less than
  // asking GL for RGB.
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  Frame frame;
  frame.image.width = width;
  frame.image.height = height;
  frame.image.rgb.resize(size_t(width) * height * 3);
  for (int y = 0; y < height; ++y) {
    const uint8_t* src = rgba.data() + size_t(height - 1 - y) * width * 4;  // GL's rows start at the bottom
    uint8_t* dst = frame.image.rgb.data() + size_t(y) * width * 3;
    for (int x = 0; x < width; ++x, src += 4, dst += 3) {
      dst[0] = src[0];
      dst[1] = src[1];
      dst[2] = src[2];
    }
  }

  // Stage 5: label anchors, tested against the resolved depth buffer.
  frame.anchors.reserve(scene.objects.size());
  for (const SceneObject& object : scene.objects) {
    LabelAnchor a;
    a.id = object.id;
    const Eigen::Vector4f clip = view_projection * ToEigen(object.anchor).homogeneous();
    if (clip.w() > 0.0f) {
      a.x = (0.5f + 0.5f * clip.x() / clip.w()) * float(width);
      a.y = (0.5f - 0.5f * clip.y() / clip.w()) * float(height);
      const float anchor_depth = clip.w();  // for a perspective projection, w is the eye-space depth
      if (a.x >= 0 && a.x < float(width) && a.y >= 0 && a.y < float(height) && anchor_depth <= far_m) {
        float stored = 1.0f;
        glReadPixels(int(a.x), height - 1 - int(a.y), 1, 1, GL_DEPTH_COMPONENT, GL_FLOAT, &stored);
        const float ndc = 2.0f * stored - 1.0f;
        const float surface_depth = 2.0f * far_m * near_m / (far_m + near_m - ndc * (far_m - near_m));
        a.visible = surface_depth >= anchor_depth - (kAnchorToleranceM + kAnchorToleranceRel * anchor_depth);
      }
    }
    frame.anchors.push_back(a);
  }
  RULELAB_RETURN_IF_ERROR(CheckGl("rendering a frame"));
  return frame;
}

// ---- Public interface ---------------------------------------------------------------------

Renderer::Renderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Renderer::~Renderer() = default;

Result<std::unique_ptr<Renderer>> Renderer::Create() {
  auto impl = std::make_unique<Impl>();
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            0,  // the default framebuffer is never drawn into
                            OSMESA_STENCIL_BITS,
                            0,
                            OSMESA_ACCUM_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            3,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            3,
                            0};
  impl->context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (impl->context == nullptr)
    return Error::Unsupported("OSMesa cannot create an OpenGL 3.3 core context (is Mesa's llvmpipe installed?)");
  {
    CurrentContext current(impl->MakeCurrent());
    if (!current.ok()) return Error::Internal("OSMesaMakeCurrent failed for a new context");
    RULELAB_RETURN_IF_ERROR(impl->Setup());
  }
  std::unique_ptr<Renderer> renderer(new Renderer(std::move(impl)));
  RenderOptions warm_up;
  warm_up.width = 96;
  warm_up.height = 72;
  for (int i = 0; i < 2; ++i) RULELAB_RETURN_IF_ERROR(renderer->Render(WarmUpScene(), warm_up));
  return renderer;
}

Result<Frame> Renderer::Render(const Scene& scene, const RenderOptions& options) {
  RULELAB_RETURN_IF_ERROR(ValidateOptions(options));
  RULELAB_RETURN_IF_ERROR(ValidateScene(scene));
  CurrentContext current(impl_->MakeCurrent());
  if (!current.ok()) return Error::Internal("OSMesaMakeCurrent failed");
  return impl_->DrawFrame(scene, options);
}

}  // namespace rulelab::render
