#include "core/assets/piece_mesh.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "core/assets/image_decode.h"
#include "core/common/files.h"
#include "core/common/log.h"

namespace toponav::assets {

MaterialTable::MaterialTable(Scene& scene, int maxTextureSize)
    : scene_(scene), maxTextureSize_(maxTextureSize) {
  for (std::size_t i = 0; i < scene.materials.size(); ++i) {
    const Material& m = scene.materials[i];
    materials_.emplace(std::make_tuple(m.name, m.diffuse.r, m.diffuse.g, m.diffuse.b, m.shininess,
                                       m.opacity, m.texture, m.proceduralDetail),
                       static_cast<int>(i));
  }
  for (std::size_t i = 0; i < scene.textures.size(); ++i) {
    textures_.emplace(scene.textures[i].name, static_cast<int>(i));
    textureBytes_ += scene.textures[i].rgba.size();
  }
}

int MaterialTable::material(const Material& m) {
  const auto key = std::make_tuple(m.name, m.diffuse.r, m.diffuse.g, m.diffuse.b, m.shininess,
                                   m.opacity, m.texture, m.proceduralDetail);
  auto it = materials_.find(key);
  if (it != materials_.end()) return it->second;
  const int idx = static_cast<int>(scene_.materials.size());
  scene_.materials.push_back(m);
  materials_.emplace(key, idx);
  return idx;
}

int MaterialTable::texture(const ContentRef& image) {
  if (!image.valid()) return -1;
  const std::string key = image.key();
  auto it = textures_.find(key);
  if (it != textures_.end()) return it->second;
  int idx = -1;
  std::string bytes, error;
  Texture t;
  t.name = key;
  if (!image.read(bytes)) {
    warn("texture '" + key + "' not found; surface left untextured");
  } else if (!decodeImage(bytes, maxTextureSize_, t, error)) {
    warn("texture '" + key + "': " + error + "; surface left untextured");
  } else if (textureBytes_ + t.rgba.size() > kMaxSceneTextureBytes) {
    warn("texture '" + key + "': the home's textures would exceed " +
         mebibytes(kMaxSceneTextureBytes) + "; surface left untextured");
  } else {
    textureBytes_ += t.rgba.size();
    idx = static_cast<int>(scene_.textures.size());
    scene_.textures.push_back(std::move(t));
  }
  textures_.emplace(key, idx);
  return idx;
}

void MaterialTable::warn(const std::string& message) {
  TOPONAV_LOG_WARN("{}", message);
  scene_.warnings.push_back(message);
}

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Vector3d vec(const std::array<float, 3>& a) { return {a[0], a[1], a[2]}; }

// Box projection for textures laid on a model without its own texture coordinates.
std::array<float, 2> projectUv(const Vector3d& p, const Vector3d& n, const SurfaceTexture& t) {
  const Vector3d a = n.cwiseAbs();
  double u, v;
  if (a.y() >= a.x() && a.y() >= a.z()) {
    u = p.x(), v = p.z();
  } else if (a.x() >= a.z()) {
    u = p.z(), v = p.y();
  } else {
    u = p.x(), v = p.y();
  }
  return {static_cast<float>(u / std::max(t.width, 1e-6)),
          static_cast<float>(v / std::max(t.height, 1e-6))};
}

}  // namespace

namespace {

/// Model → world for one piece: its box scaled to the piece's size, mirrored, turned by its
/// angle and set on its elevation.
struct PieceTransform {
  Matrix3d local;      ///< model → piece frame (before the angle)
  Matrix3d yaw;        ///< rotation about +y by −angle
  Matrix3d lin;        ///< yaw · local
  Matrix3d normalMat;  ///< for normals: lin⁻ᵀ
  Vector3d centre;     ///< model box centre, model frame
  Vector3d trans;      ///< world = lin · model + trans
  bool flip = false;   ///< mirrored: winding reversed
};

PieceTransform pieceTransform(const ModelData& model, const PiecePlacement& p) {
  Matrix3d rot = Matrix3d::Identity();
  if (p.hasModelRotation)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) rot(r, c) = p.modelRotation[3 * r + c];
  Vector3d lo = Vector3d::Constant(1e300), hi = Vector3d::Constant(-1e300);
  for (const auto& q : model.positions) {
    const Vector3d r = rot * vec(q);
    lo = lo.cwiseMin(r);
    hi = hi.cwiseMax(r);
  }
  PieceTransform x;
  const Vector3d size = hi - lo;
  x.centre = 0.5 * (lo + hi);
  const Vector3d target(p.width, p.height, p.depth);
  Matrix3d scale = Matrix3d::Identity();
  for (int k = 0; k < 3; ++k) scale(k, k) = size[k] > 1e-12 ? target[k] / size[k] : 1.0;
  if (p.mirrored) scale(0, 0) = -scale(0, 0);
  const double c = std::cos(p.angle), s = std::sin(p.angle);
  x.yaw << c, 0, -s, 0, 1, 0, s, 0, c;
  x.local = scale * rot;
  x.lin = x.yaw * x.local;
  x.trans = Vector3d(p.x, p.elevation + 0.5 * p.height, p.z) - x.lin * x.centre;
  x.normalMat = x.lin.inverse().transpose();
  x.flip = x.lin.determinant() < 0;
  return x;
}

/// Per corner: its own normal, its smoothing group's area-weighted sum, or its face's.
std::vector<Vector3d> cornerNormals(const ModelData& model, const std::vector<Vector3d>& world,
                                    const PieceTransform& x) {
  // Face normals (after the winding fix) and smoothing-group sums.
  std::vector<Vector3d> faceN(model.triangles.size());
  std::vector<Vector3d> slotN(static_cast<std::size_t>(model.smoothSlots), Vector3d::Zero());
  for (std::size_t t = 0; t < model.triangles.size(); ++t) {
    const auto& tri = model.triangles[t];
    const Vector3d& a = world[model.corners[tri[0]].position];
    Vector3d b = world[model.corners[tri[1]].position];
    Vector3d d = world[model.corners[tri[2]].position];
    if (x.flip) std::swap(b, d);
    const Vector3d n = (b - a).cross(d - a);  // area-weighted
    faceN[t] = n.norm() > 0 ? n.normalized() : Vector3d(0, 1, 0);
    for (int k = 0; k < 3; ++k) {
      const int slot = model.corners[tri[k]].smooth;
      if (slot >= 0) slotN[slot] += n;
    }
  }
  for (auto& n : slotN) n = n.norm() > 0 ? n.normalized() : Vector3d(0, 1, 0);
  std::vector<Vector3d> cornerN(model.corners.size());
  for (std::size_t i = 0; i < model.corners.size(); ++i) {
    const ModelCorner& mc = model.corners[i];
    Vector3d n;
    if (mc.normal >= 0) {
      n = x.normalMat * vec(model.normals[mc.normal]);
      n = n.norm() > 0 ? n.normalized() : Vector3d(0, 1, 0);
    } else if (mc.smooth >= 0) {
      n = slotN[mc.smooth];
    } else {
      n = faceN[mc.face];
    }
    cornerN[i] = n;
  }
  return cornerN;
}

/// A part's material after the home's overrides: `tex` the image to draw, `laid` a texture the
/// home lays on it (box-projected where the model has no uv).
Material overriddenMaterial(const ModelMaterial& mm, const PieceAppearance& look, ContentRef& tex,
                            SurfaceTexture& laid) {
  Material m;
  m.name = mm.name;
  m.diffuse = mm.diffuse;
  m.shininess = mm.shininess;
  m.opacity = mm.opacity;
  tex = mm.texture;
  laid = look.texture;
  if (look.color) {
    m.diffuse = *look.color;
    tex = {};
    laid = {};
  }
  if (look.shininess) m.shininess = *look.shininess;
  for (const auto& o : look.materials) {
    if (o.name != mm.name) continue;
    if (o.color) {
      m.diffuse = *o.color;
      tex = {};
      laid = {};
    }
    if (o.shininess) m.shininess = *o.shininess;
    if (o.texture.valid()) laid = o.texture;
  }
  return m;
}

}  // namespace

Mesh placeModel(const ModelData& model, const PiecePlacement& p, const PieceAppearance& look,
                MaterialTable& table) {
  const PieceTransform x = pieceTransform(model, p);
  std::vector<Vector3d> world(model.positions.size());
  for (std::size_t i = 0; i < world.size(); ++i)
    world[i] = x.lin * vec(model.positions[i]) + x.trans;
  const std::vector<Vector3d> cornerN = cornerNormals(model, world, x);

  Mesh mesh;
  mesh.vertices.resize(model.corners.size());
  for (std::size_t i = 0; i < model.corners.size(); ++i) {
    const ModelCorner& mc = model.corners[i];
    const Vector3d& n = cornerN[i];
    Vertex& v = mesh.vertices[i];
    const Vector3d& w = world[mc.position];
    v.px = float(w.x()), v.py = float(w.y()), v.pz = float(w.z());
    v.nx = float(n.x()), v.ny = float(n.y()), v.nz = float(n.z());
    if (mc.uv >= 0) v.u = model.uvs[mc.uv][0], v.v = model.uvs[mc.uv][1];
  }

  // Materials after the home's overrides; textures laid by the home get box-projected uv on
  // corners that have none (in the piece frame, so they move with the piece).
  std::vector<bool> needsUv(model.corners.size(), false);
  std::vector<SurfaceTexture> partTex(model.parts.size());
  for (std::size_t pi = 0; pi < model.parts.size(); ++pi) {
    const ModelPart& part = model.parts[pi];
    ContentRef tex;
    SurfaceTexture laid;
    Material m = overriddenMaterial(model.materials[part.material], look, tex, laid);
    if (laid.valid()) {
      tex = laid.image;
      partTex[pi] = laid;
      m.diffuse = {1.f, 1.f, 1.f};
    }
    m.texture = tex.valid() ? table.texture(tex) : -1;
    m.proceduralDetail = m.texture < 0 ? look.proceduralDetail : false;
    SubMesh sm;
    sm.material = table.material(m);
    sm.firstIndex = static_cast<std::uint32_t>(mesh.indices.size());
    for (std::uint32_t t = part.first; t < part.first + part.count; ++t) {
      auto tri = model.triangles[t];
      if (x.flip) std::swap(tri[1], tri[2]);
      for (int k = 0; k < 3; ++k) {
        mesh.indices.push_back(tri[k]);
        if (partTex[pi].valid() && model.corners[tri[k]].uv < 0) needsUv[tri[k]] = true;
      }
    }
    sm.indexCount = static_cast<std::uint32_t>(mesh.indices.size()) - sm.firstIndex;
    if (sm.indexCount > 0) mesh.parts.push_back(sm);
    if (partTex[pi].valid() && m.texture >= 0) {
      for (std::uint32_t t = part.first; t < part.first + part.count; ++t)
        for (std::uint32_t ci : model.triangles[t]) {
          if (!needsUv[ci]) continue;
          const Vector3d pl =
              x.local * (vec(model.positions[model.corners[ci].position]) - x.centre);
          const Vector3d nl = x.yaw.transpose() * cornerN[ci];
          const auto uv = projectUv(pl, nl, partTex[pi]);
          mesh.vertices[ci].u = uv[0];
          mesh.vertices[ci].v = uv[1];
        }
    }
  }
  return mesh;
}

Footprint pieceFootprint(const PiecePlacement& p) {
  Footprint f;
  f.cx = p.x;
  f.cz = p.z;
  f.halfWidth = 0.5 * p.width;
  f.halfDepth = 0.5 * p.depth;
  f.angle = wrapAngle(-p.angle);
  f.yMin = p.elevation;
  f.yMax = p.elevation + p.height;
  return f;
}

Aabb meshBounds(const Mesh& mesh, const Mat4& m) {
  Aabb b;
  for (const auto& v : mesh.vertices) {
    const float x = m[0] * v.px + m[4] * v.py + m[8] * v.pz + m[12];
    const float y = m[1] * v.px + m[5] * v.py + m[9] * v.pz + m[13];
    const float z = m[2] * v.px + m[6] * v.py + m[10] * v.pz + m[14];
    b.add(x, y, z);
  }
  return b;
}

}  // namespace toponav::assets
