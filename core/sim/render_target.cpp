#include "core/sim/render_target.h"

#include <stdexcept>
#include <string>

#include "core/sim/render_gl.h"

namespace toponav::sim {

namespace {
GLuint makeAttachment(GLenum internalFormat, GLenum format, GLenum type, int w, int h) {
  GLuint t = 0;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_2D, t);
  glTexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(internalFormat), w, h, 0, format, type,
               nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glBindTexture(GL_TEXTURE_2D, 0);
  return t;
}
}  // namespace

RenderTarget::~RenderTarget() { release(); }

void RenderTarget::release() {
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  const GLuint tex[] = {colour_, ids_, depth_};
  for (GLuint t : tex)
    if (t) glDeleteTextures(1, &t);
  if (depthBuffer_) glDeleteRenderbuffers(1, &depthBuffer_);
  fbo_ = colour_ = ids_ = depth_ = depthBuffer_ = 0;
}

void RenderTarget::resize(int width, int height) {
  if (width < 1 || height < 1)
    throw std::runtime_error("render target: invalid size " + std::to_string(width) + "x" +
                             std::to_string(height));
  release();
  width_ = width;
  height_ = height;
  colour_ = makeAttachment(GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, width, height);
  ids_ = makeAttachment(GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, width, height);
  depth_ = makeAttachment(GL_R32F, GL_RED, GL_FLOAT, width, height);
  glGenRenderbuffers(1, &depthBuffer_);
  glBindRenderbuffer(GL_RENDERBUFFER, depthBuffer_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
  glBindRenderbuffer(GL_RENDERBUFFER, 0);
  glGenFramebuffers(1, &fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, colour_, 0);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_TEXTURE_2D, ids_, 0);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT2, GL_TEXTURE_2D, depth_, 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depthBuffer_);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("render target: framebuffer incomplete (status " +
                             std::to_string(status) + ")");
  bind();
  gl::checkErrors("RenderTarget::resize");
}

void RenderTarget::bind() const {
  static const GLenum kBuffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1,
                                    GL_COLOR_ATTACHMENT2};
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glDrawBuffers(3, kBuffers);
  glViewport(0, 0, width_, height_);
}

void RenderTarget::clear(const float sky[3]) const {
  const GLfloat colour[4] = {sky[0], sky[1], sky[2], 1.0f};
  const GLuint noId[4] = {0, 0, 0, 0};
  const GLfloat noDepth[4] = {0, 0, 0, 0};
  const GLfloat far = 1.0f;
  glClearBufferfv(GL_COLOR, 0, colour);
  glClearBufferuiv(GL_COLOR, 1, noId);
  glClearBufferfv(GL_COLOR, 2, noDepth);
  glClearBufferfv(GL_DEPTH, 0, &far);
}

void RenderTarget::read(Observation& out) {
  const std::size_t n = static_cast<std::size_t>(width_) * height_;
  out.rgb.resize(n * 3);
  out.depth.resize(n);
  out.ids.resize(n);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glReadPixels(0, 0, width_, height_, GL_RGB, GL_UNSIGNED_BYTE, out.rgb.data());
  glReadBuffer(GL_COLOR_ATTACHMENT1);
  glReadPixels(0, 0, width_, height_, GL_RED_INTEGER, GL_UNSIGNED_INT, out.ids.data());
  glReadBuffer(GL_COLOR_ATTACHMENT2);
  glReadPixels(0, 0, width_, height_, GL_RED, GL_FLOAT, out.depth.data());
}

}  // namespace toponav::sim
