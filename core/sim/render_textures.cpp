#include "core/sim/render_textures.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "core/common/check.h"
#include "core/common/log.h"
#include "core/sim/render_gl.h"

namespace toponav::sim {

TextureArray::TextureArray(int size) : size_(size) { TOPONAV_ASSERT(size >= 1); }

TextureArray::~TextureArray() {
  if (texture_) glDeleteTextures(1, &texture_);
}

int TextureArray::add(const assets::Texture& t) {
  const std::size_t n = std::size_t(size_) * size_ * 4;
  std::vector<std::uint8_t> layer(n, 128);
  if (t.width < 1 || t.height < 1 || t.rgba.size() != std::size_t(t.width) * t.height * 4) {
    TOPONAV_LOG_WARN("texture '{}' has no valid RGBA8 pixels ({}x{}, {} bytes); drawn grey", t.name,
                     t.width, t.height, t.rgba.size());
  } else {
    const cv::Mat src(t.height, t.width, CV_8UC4, const_cast<std::uint8_t*>(t.rgba.data()));
    cv::Mat dst(size_, size_, CV_8UC4, layer.data());
    const bool shrink = t.width >= size_ && t.height >= size_;
    cv::resize(src, dst, dst.size(), 0, 0, shrink ? cv::INTER_AREA : cv::INTER_LINEAR);
  }
  layers_.push_back(std::move(layer));
  return layers() - 1;
}

void TextureArray::upload() {
  if (texture_) glDeleteTextures(1, &texture_);
  glGenTextures(1, &texture_);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D_ARRAY, texture_);
  // An array needs at least one layer to be a complete texture, even when nothing samples it.
  const int count = std::max(1, layers());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_RGBA8, size_, size_, count, 0, GL_RGBA, GL_UNSIGNED_BYTE,
               nullptr);
  for (int i = 0; i < layers(); ++i)
    glTexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, 0, 0, i, size_, size_, 1, GL_RGBA, GL_UNSIGNED_BYTE,
                    layers_[std::size_t(i)].data());
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_REPEAT);
  glGenerateMipmap(GL_TEXTURE_2D_ARRAY);
  gl::checkErrors("TextureArray::upload");
}

void TextureArray::bind() const {
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D_ARRAY, texture_);
}

}  // namespace toponav::sim
