#include "core/sim/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "core/common/check.h"
#include "core/common/json_util.h"
#include "core/common/log.h"
#include "core/common/stopwatch.h"
#include "core/sim/render_batch.h"
#include "core/sim/render_gl.h"
#include "core/sim/render_lighting.h"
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

}  // namespace

void checkRenderConfig(const RenderConfig& c, const std::string& file, const std::string& path) {
  checkRanges(c, path, file);  // the declared ranges (renderer.h)
  require(c.farClip > c.nearClip, file, path.empty() ? "farClip" : path + ".farClip",
          "must be greater than nearClip");
}

Renderer::Renderer(const assets::Scene& scene, const RenderConfig& config)
    : config_(config), textures_((checkRenderConfig(config), config.textureSize)) {
  context_ = std::make_unique<OffscreenContext>();
  intrinsics_ = Intrinsics::fromHfov(config_.width, config_.height, deg2rad(config_.hfovDeg));
  sky_[0] = scene.skyColor.r, sky_[1] = scene.skyColor.g, sky_[2] = scene.skyColor.b;
  ambient_[0] = scene.ambientLight.r, ambient_[1] = scene.ambientLight.g;
  ambient_[2] = scene.ambientLight.b;
  target_.resize(config_.width, config_.height);
  buffer_ = std::make_unique<SceneBuffer>();
  for (int k = 0; k < kPrograms; ++k) buildProgram(k);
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
  // Sun from above, slightly off vertical, so walls facing different ways differ in shade.
  light_.sunDir = {0.32f, 0.89f, 0.32f};
  light_.sun = float(config_.sunIntensity);
  light_.room = float(config_.roomLightIntensity);
  light_.falloff = float(config_.roomLightFalloff);
  light_.maxLights = config_.maxRoomLights;
  for (const auto& room : scene.rooms)
    if (room.polygon.size() >= 3) light_.roomLights.push_back(roomLightPosition(room));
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
  buffer_.reset();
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

void Renderer::buildProgram(int index) {
  const bool lit = config_.lighting;
  const shaders::Shading shading = index == kPlain      ? shaders::Shading::Plain
                                   : index == kTextured ? shaders::Shading::Textured
                                                        : shaders::Shading::Detail;
  const bool detail = shading == shaders::Shading::Detail;
  const std::string name = "scene(program " + std::to_string(index) + ")";
  Program& p = programs_[index];
  shaders::ShaderOptions options;
  options.lit = lit;
  options.detailOctaves = config_.detailOctaves;
  options.fineOctave = index != kDetailFar;
  p.id = gl::linkProgram(shaders::sceneVertex(shading, options).c_str(),
                         shaders::sceneFragment(shading, options).c_str(), name);
  const GLuint id = p.id;
  p.viewProj = gl::uniform(id, "uViewProj");
  p.camPos = gl::uniform(id, "uCamPos");
  p.camForward = gl::uniform(id, "uCamForward");
  p.camRight = gl::uniform(id, "uCamRight", detail);
  p.camDown = gl::uniform(id, "uCamDown", detail);
  // Uniforms that never change: set once here.
  glUseProgram(id);
  glUniform1f(gl::uniform(id, "uFar"), float(config_.farClip));
  glUniform1i(gl::uniform(id, "uSlots"), kSlotUnit);
  if (shading == shaders::Shading::Textured) glUniform1i(gl::uniform(id, "uTextures"), 0);
  if (detail) {
    glUniform1f(gl::uniform(id, "uDetailFreq"), float(config_.detailFrequency));
    glUniform1f(gl::uniform(id, "uDetailStrength"), float(config_.detailStrength));
    p.pixel = gl::uniform(id, "uPixel");
  }
  if (lit) {
    glUniform3fv(gl::uniform(id, "uAmbient"), 1, ambient_);
    const float tint[3] = {1.0f, 0.97f, 0.9f};  // a warm white
    glUniform3fv(gl::uniform(id, "uLightTint"), 1, tint);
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
  in.structure = o.kind == assets::ObjectKind::Wall || o.kind == assets::ObjectKind::Floor ||
                 o.kind == assets::ObjectKind::Ceiling;
  in.mesh = std::make_unique<RenderMesh>(o.mesh, so);
  in.slot = buffer_->addSlot();
  const auto& vertices = in.mesh->vertices();
  std::vector<SceneBuffer::Vertex> gpu(vertices.size());
  for (std::size_t v = 0; v < vertices.size(); ++v) {
    const assets::Vertex& a = vertices[v];
    gpu[v] = {{a.px, a.py, a.pz},
              {a.nx, a.ny, a.nz},
              {a.u, a.v},
              std::uint32_t(in.slot),
              materials_[std::size_t(in.mesh->vertexMaterial()[v])].packed};
  }
  in.firstVertex = buffer_->addVertices(gpu, std::vector<float>(vertices.size() * 2, 0.0f));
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
  // Largest singular value, bounded by Gershgorin's circles of M^T M (exact for a rotation
  // times an axis scale).
  double circle = 0;
  for (int i = 0; i < 3; ++i) {
    double row = 0;
    for (int j = 0; j < 3; ++j) {
      double mtm = 0;  // (M^T M)_ij: column i dot column j
      for (int r = 0; r < 3; ++r) mtm += double(m[i * 4 + r]) * m[j * 4 + r];
      row += std::abs(mtm);
    }
    circle = std::max(circle, row);
  }
  in.stretch = float(std::sqrt(circle) * (1 + 1e-6));
  in.bounds = transformBox(in.mesh->localBounds(), m);
  buffer_->setSlot(in.slot, m, in.normalMat, unsigned(in.id));
  if (config_.lighting) {
    bakeVertexLight(light_, in.mesh->vertices(), m, in.normalMat, lightScratch_);
    buffer_->setLight(in.firstVertex, lightScratch_);
  }
  if (in.occluder) {
    std::vector<float> xyz;  // the drawn triangles in world space
    for (const auto& part : in.mesh->parts(0))
      if (!materials_[std::size_t(part.material)].skip) in.mesh->appendTriangles(part, m, xyz);
    in.occluders = occluderPolygons(xyz);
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
    // Cells of a power-of-two size, so that the buffer is at most occlusionCells across.
    int cell = 1;
    while ((intrinsics_.width + cell - 1) / cell > config_.occlusionCells) cell *= 2;
    occlusion_.begin(cam, intrinsics_, config_.nearClip, cell);
    for (const auto& e : sortScratch_) {
      const Instance& in = instances_[std::size_t(e.second)];
      if (in.occluder) occlusion_.addOccluders(in.occluders);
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

int Renderer::detailProgramFor(const Instance& in, const RenderCamera& cam) const {
  // A lower bound of the detail's footprint (lattice cells per pixel) anywhere on the object: a
  // one-pixel step moves a surface at depth z by at least z / (sqrt(2) f) within a 90-degree
  // field of view (more off axis and on oblique surfaces), and the object's frame shrinks it by
  // at most the transform's largest singular value. Where the bound
  // fades an octave out entirely (shaders: 0 at >= 1/2 and >= 3/16.2 cells per pixel), the
  // program without it draws the same image for less.
  float zmin = 1e30f;
  for (int i = 0; i < 8; ++i) {
    const float p[3] = {(i & 1) ? in.bounds.hi[0] : in.bounds.lo[0],
                        (i & 2) ? in.bounds.hi[1] : in.bounds.lo[1],
                        (i & 4) ? in.bounds.hi[2] : in.bounds.lo[2]};
    float z = 0;
    for (int k = 0; k < 3; ++k) z += (p[k] - cam.position[k]) * cam.forward[k];
    zmin = std::min(zmin, z);
  }
  const double f = std::max(intrinsics_.fx, intrinsics_.fy);
  const double bound = config_.detailFrequency * std::max(0.0f, zmin) /
                       (std::sqrt(2.0) * f * std::max(in.stretch, 1e-6f));
  const double margin = 1.01;  // against rounding in the shader
  if (bound >= 0.5 * margin) return kPlain;
  if (config_.detailOctaves > 1 && bound >= 3.0 / 16.2 * margin) return kDetailFar;
  return kDetail;
}

void Renderer::render(const Pose2& pose, double cameraHeight, Observation& out) {
  context_->makeCurrent();
  const RenderCamera cam = camera(pose, cameraHeight);
  stats_ = RenderStats{};
  const auto t0 = std::chrono::steady_clock::now();
  selectVisible(cam, visible_, &stats_);
  stats_.cullSeconds = secondsSince(t0);
  // The parts' indices, grouped by program (one draw each), front to back within a program.
  for (auto& list : indexLists_) list.clear();
  for (const Visible& v : visible_) {
    const Instance& in = instances_[std::size_t(v.instance)];
    const auto& indices = in.mesh->indices();
    const int detailProgram =
        in.structure && !config_.structureDetail ? kPlain : detailProgramFor(in, cam);
    bool any = false;
    for (const auto& part : in.mesh->parts(v.level)) {
      const GpuMaterial& m = materials_[std::size_t(part.material)];
      if (m.skip || part.indexCount == 0) continue;
      const int program = m.shading == shaders::Shading::Plain      ? kPlain
                          : m.shading == shaders::Shading::Textured ? kTextured
                                                                    : detailProgram;
      auto& list = indexLists_[program];
      const std::size_t at = list.size();
      list.resize(at + part.indexCount);
      const std::uint32_t* from = indices.data() + part.firstIndex;
      for (std::uint32_t i = 0; i < part.indexCount; ++i) list[at + i] = from[i] + in.firstVertex;
      stats_.trianglesDrawn += part.indexCount / 3;
      any = true;
    }
    stats_.objectsDrawn += any;
  }
  frameIndices_.clear();
  std::size_t first[kPrograms];
  for (int k = 0; k < kPrograms; ++k) {
    first[k] = frameIndices_.size();
    frameIndices_.insert(frameIndices_.end(), indexLists_[k].begin(), indexLists_[k].end());
  }
  // The detail's footprint: the camera's down axis (pitch 0: forward x right) and pixel size.
  const float down[3] = {cam.forward[1] * cam.right[2] - cam.forward[2] * cam.right[1],
                         cam.forward[2] * cam.right[0] - cam.forward[0] * cam.right[2],
                         cam.forward[0] * cam.right[1] - cam.forward[1] * cam.right[0]};
  const float pixel[2] = {float(1.0 / intrinsics_.fx), float(1.0 / intrinsics_.fy)};

  target_.bind();
  target_.clear(sky_);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);  // models are not consistently wound
  glDisable(GL_BLEND);
  // Textures are bound before the first draw: rebinding between draws would flush llvmpipe.
  textures_.bind();
  buffer_->beginFrame(frameIndices_, kSlotUnit);
  for (int k = 0; k < kPrograms; ++k) {
    if (indexLists_[k].empty()) continue;
    const Program& p = programs_[k];
    glUseProgram(p.id);
    glUniformMatrix4fv(p.viewProj, 1, GL_FALSE, cam.viewProj);
    glUniform3fv(p.camPos, 1, cam.position);
    glUniform3fv(p.camForward, 1, cam.forward);
    if (p.camRight >= 0) {
      glUniform3fv(p.camRight, 1, cam.right);
      glUniform3fv(p.camDown, 1, down);
      glUniform2fv(p.pixel, 1, pixel);
    }
    glDrawElements(GL_TRIANGLES, GLsizei(indexLists_[k].size()), GL_UNSIGNED_INT,
                   reinterpret_cast<const void*>(first[k] * sizeof(std::uint32_t)));
    ++stats_.drawCalls;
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
  context_->makeCurrent();  // its slot and baked light are re-uploaded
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
  const Instance& in = instances_[std::size_t(i)];
  buffer_->freeVertices(in.firstVertex, std::uint32_t(in.mesh->vertices().size()));
  buffer_->freeSlot(in.slot);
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
