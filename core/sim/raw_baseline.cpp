#include "core/sim/raw_baseline.h"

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
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  glBindVertexArray(0);
  gl::checkErrors("RawTriangleBaseline");
}

RawTriangleBaseline::~RawTriangleBaseline() {
  renderer_.context().makeCurrent();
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
  const std::size_t bytes = xyz_.size() * sizeof(float);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  if (bytes > capacity_) {
    capacity_ = bytes;
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(capacity_), xyz_.data(), GL_STATIC_DRAW);
  } else if (bytes > 0) {
    glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(bytes), xyz_.data());
  }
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
  glDrawArrays(GL_TRIANGLES, 0, GLsizei(triangles_ * 3));
  glBindVertexArray(0);
  target_.read(out);
  out.intrinsics = renderer_.intrinsics();
}

}  // namespace toponav::sim
