#pragma once
// All scene textures in ONE mipmapped 2D texture array, each resampled to size × size, so a
// frame never rebinds a texture (a rebind costs a flush on llvmpipe, see render_shaders.h).
// Uv mapping is unchanged by the resampling: [0, 1]² still covers the whole image.

#include <cstdint>
#include <vector>

#include "core/assets/scene.h"

namespace toponav::sim {

class TextureArray {
 public:
  explicit TextureArray(int size = 256);
  ~TextureArray();
  TextureArray(const TextureArray&) = delete;
  TextureArray& operator=(const TextureArray&) = delete;

  /// Resamples and stores a layer; returns its index. Call upload() before drawing.
  int add(const assets::Texture& texture);
  /// (Re)creates the GL array from all layers and builds mipmaps. Context must be current.
  void upload();
  /// Binds the array to texture unit 0.
  void bind() const;
  int layers() const { return static_cast<int>(layers_.size()); }
  int size() const { return size_; }

 private:
  int size_;
  unsigned texture_ = 0;
  std::vector<std::vector<std::uint8_t>> layers_;  // RGBA8, size_ × size_, top row first
};

}  // namespace toponav::sim
