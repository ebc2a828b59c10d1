#include "core/sim/raw_baseline.h"

#include <cstring>
#include <unordered_map>

#include "core/sim/render_gl.h"
#include "core/sim/render_shaders.h"
#include "core/sim/renderer.h"

namespace toponav::sim {

RawTriangleBaseline::RawTriangleBaseline(Renderer& renderer)
    : renderer_(renderer), camera_(renderer.camera(Pose2(), 0.0)) {
  renderer_.context().makeCurrent();
  target_.resize(renderer_.intrinsics().width, renderer_.intrinsics().height);
  program_ = gl::linkProgram(shaders::kBaselineVertex, shaders::kBaselineFragment, "baseline");
  uViewProj_ = gl::uniform(program_, "uViewProj");
  uCamPos_ = gl::uniform(program_, "uCamPos");
  uCamForward_ = gl::uniform(program_, "uCamForward");
  glGenVertexArrays(1, &vao_);
  glBindVertexArray(vao_);
  glGenBuffers(1, &vbo_);
  glGenBuffers(1, &ibo_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  glBindVertexArray(0);
  gl::checkErrors("RawTriangleBaseline");
}

RawTriangleBaseline::~RawTriangleBaseline() {
  renderer_.context().makeCurrent();
  if (ibo_) glDeleteBuffers(1, &ibo_);
  if (vbo_) glDeleteBuffers(1, &vbo_);
  if (vao_) glDeleteVertexArrays(1, &vao_);
  if (program_) glDeleteProgram(program_);
}

void RawTriangleBaseline::prepare(const Pose2& pose, double cameraHeight) {
  renderer_.context().makeCurrent();
  const Intrinsics& k = renderer_.intrinsics();
  if (k.width != target_.width() || k.height != target_.height()) target_.resize(k.width, k.height);
  camera_ = renderer_.camera(pose, cameraHeight);
  xyz_.clear();
  triangles_ = renderer_.collectTriangles(pose, cameraHeight, xyz_);
  // One vertex per distinct position: no renderer can share more of them.
  struct Key {
    float p[3];
    bool operator==(const Key& o) const { return std::memcmp(p, o.p, sizeof(p)) == 0; }
  };
  struct Hash {
    std::size_t operator()(const Key& k) const {
      std::uint32_t b[3];
      std::memcpy(b, k.p, sizeof(b));
      return (std::size_t(b[0]) * 0x9E3779B1u) ^ (std::size_t(b[1]) * 0x85EBCA77u) ^
             (std::size_t(b[2]) * 0xC2B2AE3Du);
    }
  };
  std::unordered_map<Key, std::uint32_t, Hash> index;
  index.reserve(xyz_.size() / 3);
  vertices_.clear();
  indices_.clear();
  for (std::size_t i = 0; i + 2 < xyz_.size(); i += 3) {
    const Key k{{xyz_[i], xyz_[i + 1], xyz_[i + 2]}};
    const auto [it, added] = index.emplace(k, std::uint32_t(vertices_.size() / 3));
    if (added) vertices_.insert(vertices_.end(), k.p, k.p + 3);
    indices_.push_back(it->second);
  }
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices_.size() * sizeof(float)), vertices_.data(),
               GL_STATIC_DRAW);
  glBindVertexArray(vao_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices_.size() * sizeof(std::uint32_t)),
               indices_.data(), GL_STATIC_DRAW);
  glBindVertexArray(0);
  glUseProgram(program_);
  glUniformMatrix4fv(uViewProj_, 1, GL_FALSE, camera_.viewProj);
  glUniform3fv(uCamPos_, 1, camera_.position);
  glUniform3fv(uCamForward_, 1, camera_.forward);
}

void RawTriangleBaseline::draw(Observation& out) {
  renderer_.context().makeCurrent();
  target_.bind();
  target_.clear(renderer_.skyColour());
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glUseProgram(program_);
  glBindVertexArray(vao_);
  glDrawElements(GL_TRIANGLES, GLsizei(indices_.size()), GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);
  target_.read(out);
  out.intrinsics = renderer_.intrinsics();
}

}  // namespace toponav::sim
