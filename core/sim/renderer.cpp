#include "core/sim/renderer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/common/check.h"
#include "core/common/log.h"
#include "core/sim/render_gl.h"
#include "core/sim/render_mesh.h"
#include "core/sim/render_shaders.h"

namespace toponav::sim {

namespace {

void require(bool ok, const std::string& file, const std::string& field, const std::string& what) {
  if (!ok) throw LoadError(file, field, what);
}

// Inverse transpose of the upper 3x3 (column-major in and out), for normals under scaling.
void normalMatrix(const assets::Mat4& m, float out[9]) {
  const double a[3][3] = {{m[0], m[4], m[8]}, {m[1], m[5], m[9]}, {m[2], m[6], m[10]}};
  double cof[3][3];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      const int r1 = (r + 1) % 3, r2 = (r + 2) % 3, c1 = (c + 1) % 3, c2 = (c + 2) % 3;
      cof[r][c] = a[r1][c1] * a[r2][c2] - a[r1][c2] * a[r2][c1];
    }
  const double det = a[0][0] * cof[0][0] + a[0][1] * cof[0][1] + a[0][2] * cof[0][2];
  const double inv = std::abs(det) > 1e-20 ? 1.0 / det : 0.0;
  // inverse^T = cof / det; stored column-major.
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out[c * 3 + r] = static_cast<float>(cof[r][c] * inv);
}

assets::Aabb transformBox(const assets::Aabb& b, const assets::Mat4& m) {
  assets::Aabb out;
  if (!b.valid()) return out;
  for (int i = 0; i < 8; ++i) {
    const float p[3] = {(i & 1) ? b.hi[0] : b.lo[0], (i & 2) ? b.hi[1] : b.lo[1],
                        (i & 4) ? b.hi[2] : b.lo[2]};
    out.add(m[0] * p[0] + m[4] * p[1] + m[8] * p[2] + m[12],
            m[1] * p[0] + m[5] * p[1] + m[9] * p[2] + m[13],
            m[2] * p[0] + m[6] * p[1] + m[10] * p[2] + m[14]);
  }
  return out;
}

// Area centroid of a room outline (vertex mean if degenerate).
std::array<float, 3> roomLight(const assets::Room& room) {
  double a = 0, cx = 0, cz = 0, mx = 0, mz = 0;
  const auto& p = room.polygon;
  for (std::size_t i = 0, n = p.size(); i < n; ++i) {
    const auto& q = p[i];
    const auto& r = p[(i + 1) % n];
    const double cross = q.x * r.z - r.x * q.z;
    a += cross;
    cx += (q.x + r.x) * cross;
    cz += (q.z + r.z) * cross;
    mx += q.x;
    mz += q.z;
  }
  double x = mx / double(p.size()), z = mz / double(p.size());
  if (std::abs(a) > 1e-9) {
    x = cx / (3 * a);
    z = cz / (3 * a);
  }
  // Just under the ceiling, so the ceiling itself is lit only at grazing angles.
  const double y = room.ceilingY - std::min(0.1, 0.25 * (room.ceilingY - room.floorY));
  return {float(x), float(y), float(z)};
}

}  // namespace

void checkRenderConfig(const RenderConfig& c, const std::string& file, const std::string& path) {
  const auto f = [&](const char* name) {
    return path.empty() ? std::string(name) : path + "." + name;
  };
  require(c.width >= 1 && c.width <= 8192, file, f("width"), "must be in 1..8192 pixels");
  require(c.height >= 1 && c.height <= 8192, file, f("height"), "must be in 1..8192 pixels");
  require(c.hfovDeg > 0 && c.hfovDeg < 180, file, f("hfovDeg"), "must be in (0, 180) degrees");
  require(c.nearClip > 0, file, f("nearClip"), "must be > 0 metres");
  require(c.farClip > c.nearClip, file, f("farClip"), "must be greater than nearClip");
  require(c.maxRoomLights >= 0 && c.maxRoomLights <= shaders::kMaxRoomLights, file,
          f("maxRoomLights"), "must be in 0..16");
  require(c.detailStrength >= 0 && c.detailStrength < 1, file, f("detailStrength"),
          "must be in [0, 1)");
  require(c.detailFrequency > 0, file, f("detailFrequency"), "must be > 0 per metre");
  require(c.detailOctaves == 1 || c.detailOctaves == 2, file, f("detailOctaves"), "must be 1 or 2");
  require(c.simplifyTargetError >= 0, file, f("simplifyTargetError"), "must be >= 0");
  require(c.simplifyMinTriangles >= 0, file, f("simplifyMinTriangles"), "must be >= 0");
  require(c.lodLevels >= 1 && c.lodLevels <= 8, file, f("lodLevels"), "must be in 1..8");
  require(c.lodErrorStep >= 1, file, f("lodErrorStep"), "must be >= 1");
  require(c.lodPixelError >= 0, file, f("lodPixelError"), "must be >= 0 pixels");
  require(c.textureSize >= 1 && c.textureSize <= 4096, file, f("textureSize"),
          "must be in 1..4096 pixels");
}

Renderer::Renderer(const assets::Scene& scene, const RenderConfig& config)
    : config_(config), textures_((checkRenderConfig(config), config.textureSize)) {
  context_ = std::make_unique<OffscreenContext>();
  intrinsics_ = Intrinsics::fromHfov(config_.width, config_.height, deg2rad(config_.hfovDeg));
  sky_[0] = scene.skyColor.r, sky_[1] = scene.skyColor.g, sky_[2] = scene.skyColor.b;
  ambient_[0] = scene.ambientLight.r, ambient_[1] = scene.ambientLight.g;
  ambient_[2] = scene.ambientLight.b;
  target_.resize(config_.width, config_.height);
  for (int k = 0; k < shaders::kShadingCount; ++k) buildProgram(shaders::Shading(k));
  std::vector<int> layerOf(scene.textures.size());
  for (std::size_t i = 0; i < scene.textures.size(); ++i)
    layerOf[i] = textures_.add(scene.textures[i]);
  textures_.upload();
  for (const auto& m : scene.materials) {
    const bool hasTexture = m.texture >= 0 && std::size_t(m.texture) < layerOf.size();
    if (m.texture >= 0 && !hasTexture)
      TOPONAV_LOG_WARN("material '{}' names texture {} of {}; drawn untextured", m.name, m.texture,
                       layerOf.size());
    materials_.push_back(gpuMaterial(m, hasTexture ? layerOf[std::size_t(m.texture)] : -1));
  }
  for (const auto& room : scene.rooms)
    if (room.polygon.size() >= 3) roomLights_.push_back(roomLight(room));
  for (const auto& o : scene.objects) {
    TOPONAV_ASSERT_MSG(o.id >= 1 && find(o.id) < 0,
                       "object ids must be >= 1 and unique, got " << o.id);
    for (const auto& p : o.mesh.parts)
      TOPONAV_ASSERT_MSG(
          p.material >= 0 && std::size_t(p.material) < materials_.size(),
          "object " << o.id << " names material " << p.material << " of " << materials_.size());
    upload(o);
  }
  gl::checkErrors("Renderer::Renderer");
}

Renderer::~Renderer() {
  context_->makeCurrent();
  instances_.clear();
  for (auto& p : programs_)
    if (p.id) glDeleteProgram(p.id);
}

Renderer::GpuMaterial Renderer::gpuMaterial(const assets::Material& m, int layer) const {
  GpuMaterial g;
  const auto byte = [](float c) { return unsigned(std::lround(std::clamp(c, 0.0f, 1.0f) * 255)); };
  g.packed = layer >= 0 ? unsigned(layer)
                        : byte(m.diffuse.r) | byte(m.diffuse.g) << 8 | byte(m.diffuse.b) << 16;
  if (layer >= 0)
    g.shading = shaders::Shading::Textured;
  else if (config_.proceduralDetail && m.proceduralDetail && config_.detailStrength > 0)
    g.shading = shaders::Shading::Detail;
  g.skip = m.opacity < config_.glassOpacity;
  return g;
}

void Renderer::buildProgram(shaders::Shading shading) {
  const bool lit = config_.lighting;
  const std::string name = "scene(shading " + std::to_string(int(shading)) + ")";
  Program& p = programs_[int(shading)];
  shaders::ShaderOptions options;
  options.lit = lit;
  options.detailOctaves = config_.detailOctaves;
  p.id = gl::linkProgram(shaders::sceneVertex(shading, options).c_str(),
                         shaders::sceneFragment(shading, options).c_str(), name);
  const GLuint id = p.id;
  p.viewProj = gl::uniform(id, "uViewProj");
  p.camPos = gl::uniform(id, "uCamPos");
  p.camForward = gl::uniform(id, "uCamForward");
  p.model = gl::uniform(id, "uModel");
  p.objectId = gl::uniform(id, "uId");
  const bool textured = shading == shaders::Shading::Textured;
  p.material = gl::uniform(id, "uMaterial");
  p.normalMat = gl::uniform(id, "uNormalMat", lit);
  p.lightCount = gl::uniform(id, "uNumLights", lit);
  p.lightPos = gl::uniform(id, "uLightPos", lit);
  // Uniforms that never change: set once here.
  glUseProgram(id);
  glUniform1f(gl::uniform(id, "uFar"), float(config_.farClip));
  if (textured) glUniform1i(gl::uniform(id, "uTextures"), 0);
  if (shading == shaders::Shading::Detail) {
    glUniform1f(gl::uniform(id, "uDetailFreq"), float(config_.detailFrequency));
    glUniform1f(gl::uniform(id, "uDetailStrength"), float(config_.detailStrength));
  }
  if (lit) {
    glUniform3fv(gl::uniform(id, "uAmbient"), 1, ambient_);
    // Sun from above, slightly off vertical, so walls facing different ways differ in shade.
    const float sun[3] = {0.32f, 0.89f, 0.32f};
    glUniform3fv(gl::uniform(id, "uSunDir"), 1, sun);
    glUniform1f(gl::uniform(id, "uSun"), float(config_.sunIntensity));
    glUniform1f(gl::uniform(id, "uRoomLight"), float(config_.roomLightIntensity));
    glUniform1f(gl::uniform(id, "uFalloff"), float(config_.roomLightFalloff));
    const float tint[3] = {1.0f, 0.97f, 0.9f};  // a warm white
    glUniform3fv(gl::uniform(id, "uLightTint"), 1, tint);
    glUniform1i(p.lightCount, 0);
  }
}

int Renderer::find(int id) const {
  for (std::size_t i = 0; i < instances_.size(); ++i)
    if (instances_[i].id == id) return int(i);
  return -1;
}

void Renderer::upload(const assets::SceneObject& o) {
  SimplifyOptions so;
  so.enabled = config_.simplify;
  so.targetError = float(config_.simplifyTargetError);
  so.minTriangles = config_.simplifyMinTriangles;
  so.levels = config_.lodLevels;
  so.errorStep = float(config_.lodErrorStep);
  Instance in;
  in.id = o.id;
  in.occluder = o.kind == assets::ObjectKind::Wall;
  in.mesh = std::make_unique<RenderMesh>(o.mesh, so);
  updateInstanceTransform(in, o.transform);
  instances_.push_back(std::move(in));
}

void Renderer::updateInstanceTransform(Instance& in, const assets::Mat4& m) {
  in.transform = m;
  normalMatrix(m, in.normalMat);
  in.scale = 0;
  for (int c = 0; c < 3; ++c)
    in.scale = std::max(in.scale, std::sqrt(m[c * 4] * m[c * 4] + m[c * 4 + 1] * m[c * 4 + 1] +
                                            m[c * 4 + 2] * m[c * 4 + 2]));
  in.bounds = transformBox(in.mesh->localBounds(), m);
  if (in.occluder) {
    in.occluderXyz.clear();
    for (const auto& part : in.mesh->parts(0))
      if (!materials_[std::size_t(part.material)].skip)
        in.mesh->appendTriangles(part, m, in.occluderXyz);
    in.occluderOutline = outlineEdges(in.occluderXyz);
  }
}

RenderCamera Renderer::camera(const Pose2& pose, double cameraHeight) const {
  return RenderCamera(intrinsics_, config_.nearClip, config_.farClip, pose, cameraHeight);
}

void Renderer::selectVisible(const RenderCamera& cam, std::vector<Visible>& out,
                             RenderStats* stats) const {
  sortScratch_.clear();
  for (std::size_t i = 0; i < instances_.size(); ++i) {
    const Instance& in = instances_[i];
    if (!in.visible) {
      if (stats) ++stats->objectsHidden;
      continue;
    }
    if (!cam.intersects(in.bounds)) {
      if (stats) ++stats->objectsCulled;
      continue;
    }
    float d2 = 0;  // squared distance from the camera to the box
    for (int k = 0; k < 3; ++k) {
      const float e =
          std::max({in.bounds.lo[k] - cam.position[k], 0.0f, cam.position[k] - in.bounds.hi[k]});
      d2 += e * e;
    }
    sortScratch_.emplace_back(d2, int(i));
  }
  // Front to back: llvmpipe tests depth before shading, so near objects hide the rest cheaply.
  std::sort(sortScratch_.begin(), sortScratch_.end());
  if (config_.occlusionCulling) {
    occlusion_.begin(cam, intrinsics_, config_.nearClip);
    for (const auto& e : sortScratch_) {
      const Instance& in = instances_[std::size_t(e.second)];
      if (in.occluder)
        occlusion_.addOccluders(in.occluderXyz.data(), in.occluderOutline.data(),
                                in.occluderOutline.size());
    }
    occlusion_.finish();
    const auto hidden = [&](const std::pair<float, int>& e) {
      const Instance& in = instances_[std::size_t(e.second)];
      return !in.occluder && occlusion_.occluded(in.bounds);
    };
    const auto kept = std::remove_if(sortScratch_.begin(), sortScratch_.end(), hidden);
    if (stats) stats->objectsOccluded = int(sortScratch_.end() - kept);
    sortScratch_.erase(kept, sortScratch_.end());
  }
  // Level of detail: the coarsest whose error, seen at the box's nearest point, stays within
  // lodPixelError pixels.
  const double metresPerPixel = config_.lodPixelError / std::max(intrinsics_.fx, intrinsics_.fy);
  out.clear();
  for (const auto& [d2, i] : sortScratch_) {
    const Instance& in = instances_[std::size_t(i)];
    const double maxError = metresPerPixel * std::max(std::sqrt(double(d2)), config_.nearClip) /
                            std::max(in.scale, 1e-6f);
    out.push_back({i, in.mesh->levelFor(float(maxError))});
  }
}

void Renderer::chooseRoomLights(const float camPos[3]) {
  const std::size_t n =
      std::min<std::size_t>(roomLights_.size(), std::size_t(config_.maxRoomLights));
  lightCandidates_.resize(roomLights_.size());
  for (std::size_t i = 0; i < roomLights_.size(); ++i) lightCandidates_[i] = int(i);
  if (n < roomLights_.size()) {
    const auto dist = [&](int i) {
      const auto& p = roomLights_[std::size_t(i)];
      const float dx = p[0] - camPos[0], dz = p[2] - camPos[2];
      return dx * dx + dz * dz;
    };
    std::nth_element(lightCandidates_.begin(), lightCandidates_.begin() + long(n),
                     lightCandidates_.end(), [&](int a, int b) {
                       const float da = dist(a), db = dist(b);
                       return da < db || (da == db && a < b);
                     });
  }
  lightCandidates_.resize(n);
  std::sort(lightCandidates_.begin(), lightCandidates_.end());
  if (lightCandidates_ == lightSet_ && lightVersion_ > 0) return;
  lightSet_.swap(lightCandidates_);
  lightPositions_.clear();
  for (int i : lightSet_)
    lightPositions_.insert(lightPositions_.end(), roomLights_[std::size_t(i)].begin(),
                           roomLights_[std::size_t(i)].end());
  ++lightVersion_;
}

void Renderer::render(const Pose2& pose, double cameraHeight, Observation& out) {
  context_->makeCurrent();
  const RenderCamera cam = camera(pose, cameraHeight);
  stats_ = RenderStats{};
  selectVisible(cam, visible_, &stats_);
  // Group the parts by shading kind (one program each), keeping front-to-back order within.
  for (auto& list : drawLists_) list.clear();
  for (const Visible& v : visible_) {
    const auto& parts = instances_[std::size_t(v.instance)].mesh->parts(v.level);
    bool any = false;
    for (std::size_t k = 0; k < parts.size(); ++k) {
      const GpuMaterial& m = materials_[std::size_t(parts[k].material)];
      if (m.skip || parts[k].indexCount == 0) continue;
      drawLists_[int(m.shading)].push_back({v.instance, v.level, int(k)});
      stats_.trianglesDrawn += parts[k].indexCount / 3;
      any = true;
    }
    stats_.objectsDrawn += any;
  }
  if (config_.lighting) chooseRoomLights(cam.position);

  target_.bind();
  target_.clear(sky_);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);  // models are not consistently wound
  glDisable(GL_BLEND);
  for (int k = 0; k < shaders::kShadingCount; ++k) {
    if (drawLists_[k].empty()) continue;
    Program& p = programs_[k];
    glUseProgram(p.id);
    if (k == int(shaders::Shading::Textured)) textures_.bind();
    glUniformMatrix4fv(p.viewProj, 1, GL_FALSE, cam.viewProj);
    glUniform3fv(p.camPos, 1, cam.position);
    glUniform3fv(p.camForward, 1, cam.forward);
    if (config_.lighting && p.lightVersion != lightVersion_) {
      if (!lightSet_.empty())
        glUniform3fv(p.lightPos, GLsizei(lightSet_.size()), lightPositions_.data());
      glUniform1i(p.lightCount, int(lightSet_.size()));
      p.lightVersion = lightVersion_;
    }
    int lastInstance = -1, lastMaterial = -1;
    for (const DrawItem& d : drawLists_[k]) {
      const Instance& in = instances_[std::size_t(d.instance)];
      const RenderMesh::Part& part = in.mesh->parts(d.level)[std::size_t(d.part)];
      if (d.instance != lastInstance) {
        in.mesh->bind();
        glUniformMatrix4fv(p.model, 1, GL_FALSE, in.transform.data());
        if (config_.lighting) glUniformMatrix3fv(p.normalMat, 1, GL_FALSE, in.normalMat);
        glUniform1ui(p.objectId, GLuint(in.id));
        lastInstance = d.instance;
      }
      if (part.material != lastMaterial) {
        glUniform1ui(p.material, materials_[std::size_t(part.material)].packed);
        lastMaterial = part.material;
      }
      glDrawElements(GL_TRIANGLES, GLsizei(part.indexCount), GL_UNSIGNED_INT,
                     reinterpret_cast<const void*>(std::size_t(part.firstIndex) * 4));
      ++stats_.drawCalls;
    }
  }
  glBindVertexArray(0);
  target_.read(out);
  out.intrinsics = intrinsics_;
#ifndef NDEBUG
  gl::checkErrors("Renderer::render");
#endif
}

std::size_t Renderer::collectTriangles(const Pose2& pose, double cameraHeight,
                                       std::vector<float>& xyz) const {
  std::vector<Visible> list;
  selectVisible(camera(pose, cameraHeight), list, nullptr);
  std::size_t n = 0;
  for (const Visible& v : list) {
    const Instance& in = instances_[std::size_t(v.instance)];
    for (const auto& part : in.mesh->parts(v.level)) {
      if (materials_[std::size_t(part.material)].skip || part.indexCount == 0) continue;
      in.mesh->appendTriangles(part, in.transform, xyz);
      n += part.indexCount / 3;
    }
  }
  return n;
}

bool Renderer::setObjectTransform(int id, const assets::Mat4& m) {
  const int i = find(id);
  if (i < 0) {
    TOPONAV_LOG_WARN("renderer: setObjectTransform for unknown object id {}", id);
    return false;
  }
  updateInstanceTransform(instances_[std::size_t(i)], m);
  return true;
}

bool Renderer::setVisible(int id, bool visible) {
  const int i = find(id);
  if (i < 0) {
    TOPONAV_LOG_WARN("renderer: setVisible for unknown object id {}", id);
    return false;
  }
  instances_[std::size_t(i)].visible = visible;
  return true;
}

bool Renderer::addObject(const assets::SceneObject& o) {
  if (o.id < 1 || find(o.id) >= 0) {
    TOPONAV_LOG_WARN("renderer: cannot add object '{}' with id {} (must be >= 1 and unused)",
                     o.name, o.id);
    return false;
  }
  for (const auto& p : o.mesh.parts)
    if (p.material < 0 || std::size_t(p.material) >= materials_.size()) {
      TOPONAV_LOG_WARN("renderer: object '{}' (id {}) names material {} of {}", o.name, o.id,
                       p.material, materials_.size());
      return false;
    }
  context_->makeCurrent();
  upload(o);
  return true;
}

bool Renderer::removeObject(int id) {
  const int i = find(id);
  if (i < 0) {
    TOPONAV_LOG_WARN("renderer: removeObject for unknown object id {}", id);
    return false;
  }
  context_->makeCurrent();
  instances_.erase(instances_.begin() + i);
  return true;
}

int Renderer::addMaterial(const assets::Material& material, const assets::Texture* texture) {
  int layer = -1;
  if (texture) {
    context_->makeCurrent();
    layer = textures_.add(*texture);
    textures_.upload();
  }
  materials_.push_back(gpuMaterial(material, layer));
  return int(materials_.size()) - 1;
}

bool Renderer::setResolution(int width, int height) {
  if (width < 1 || width > 8192 || height < 1 || height > 8192) {
    TOPONAV_LOG_WARN("renderer: cannot render {}x{} pixels", width, height);
    return false;
  }
  context_->makeCurrent();
  target_.resize(width, height);
  config_.width = width;
  config_.height = height;
  intrinsics_ = Intrinsics::fromHfov(width, height, deg2rad(config_.hfovDeg));
  return true;
}

assets::Aabb Renderer::objectBounds(int id) const {
  const int i = find(id);
  return i < 0 ? assets::Aabb{} : instances_[std::size_t(i)].bounds;
}

}  // namespace toponav::sim
