#include "core/assets/obj_model.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
#include <unordered_map>

#include "core/assets/obj_faces.h"

namespace toponav::assets {

namespace {

// mtllib name that stands for Sweet Home 3D's default library; prepended to every OBJ so that
// the model's own mtllib (read later) overrides materials of the same name.
const char* const kDefaultLibName = "__toponav_sh3d_default_materials__.mtl";

class ContentMaterialReader : public tinyobj::MaterialReader {
 public:
  ContentMaterialReader(const ContentRef& obj, const std::string& defaults)
      : obj_(obj), defaults_(defaults) {}

  bool operator()(const std::string& matId, std::vector<tinyobj::material_t>* materials,
                  std::map<std::string, int>* matMap, std::string* warn,
                  std::string* err) override {
    std::string text;
    ContentRef base;
    if (matId == kDefaultLibName) {
      if (defaults_.empty()) return true;
      text = defaults_;
    } else {
      base = obj_.sibling(matId);
      if (!base.read(text)) {
        if (warn) *warn += "mtllib '" + matId + "' not found\n";
        return false;
      }
    }
    std::istringstream in(text);
    tinyobj::LoadMtl(matMap, materials, &in, warn, err);
    origin.resize(materials->size(), base);
    return true;
  }

  std::vector<ContentRef> origin;  // per material: the MTL file it came from

 private:
  ContentRef obj_;
  const std::string& defaults_;
};

std::string lowerExtension(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  std::string e = path.substr(dot + 1);
  for (auto& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

bool looksLikeObj(const std::string& text) {
  const std::string head = text.substr(0, 8192);
  return head.rfind("v ", 0) == 0 || head.find("\nv ") != std::string::npos;
}

std::string firstLine(const std::string& s) {
  std::string out = s.substr(0, s.find('\n'));
  while (!out.empty() && std::isspace(static_cast<unsigned char>(out.back()))) out.pop_back();
  return out;
}

}  // namespace

ContentRef resolveTexture(const ContentRef& mtl, const std::string& mapKd) {
  if (mapKd.empty()) return {};
  ContentRef r = mtl.sibling(mapKd);
  if (r.exists()) return r;
  std::string base = mapKd;
  std::replace(base.begin(), base.end(), '\\', '/');
  base = base.substr(base.find_last_of('/') == std::string::npos ? 0 : base.find_last_of('/') + 1);
  r = mtl.sibling(base);
  return r.exists() ? r : ContentRef{};
}

bool mtlHasTexture(const ContentRef& mtl) {
  std::string text;
  if (!mtl.read(text)) return false;
  std::map<std::string, int> map;
  std::vector<tinyobj::material_t> mats;
  std::string warn, err;
  std::istringstream in(text);
  tinyobj::LoadMtl(&map, &mats, &in, &warn, &err);
  for (const auto& m : mats)
    if (resolveTexture(mtl, m.diffuse_texname).valid()) return true;
  return false;
}

std::string extractDefaultMaterials(const std::string& b) {
  auto u1 = [&](std::size_t p) { return static_cast<unsigned>(static_cast<unsigned char>(b[p])); };
  auto u2 = [&](std::size_t p) { return (u1(p) << 8) | u1(p + 1); };
  std::string out;
  if (b.size() < 10 || u1(0) != 0xCA || u1(1) != 0xFE || u1(2) != 0xBA || u1(3) != 0xBE) return out;
  const unsigned count = u2(8);
  std::size_t p = 10;
  for (unsigned i = 1; i < count; ++i) {
    if (p >= b.size()) break;
    const unsigned tag = u1(p++);
    switch (tag) {
      case 1: {  // CONSTANT_Utf8
        if (p + 2 > b.size()) return out;
        const std::size_t len = u2(p);
        p += 2;
        if (p + len > b.size()) return out;
        const std::string s = b.substr(p, len);
        p += len;
        if (s.find("newmtl ") != std::string::npos && s.find("Kd ") != std::string::npos)
          out += s + "\n";
        break;
      }
      case 3:
      case 4:
      case 9:
      case 10:
      case 11:
      case 12:
      case 17:
      case 18:
        p += 4;
        break;
      case 5:
      case 6:
        p += 8;
        ++i;
        break;  // 8-byte constants take two slots
      case 7:
      case 8:
      case 16:
      case 19:
      case 20:
        p += 2;
        break;
      case 15:
        p += 3;
        break;
      default:
        return out;  // not a constant pool we understand
    }
  }
  return out;
}

namespace {
/// "" or why the model is too large to parse: the first face line with more than
/// kMaxFaceVertices corners (tinyobjloader's triangulation is quadratic in a face's corners,
/// and one face of 200 000 took hours; faces above kEarClippingMaxPoints corners now go to the
/// plane sweep first, splitLargeFaces), or more triangles or vertices than the model limits.
std::string oversizedModel(const std::string& text) {
  std::size_t triangles = 0, vertices = 0;
  std::string error;
  forEachVertexOrFace(
      text, [&](char keyword, std::size_t start, std::size_t end, std::size_t line) {
        if (keyword == 'v') {
          ++vertices;
          return true;
        }
        const std::size_t corners = countTokens(text, start + 1, end);
        if (corners > kMaxFaceVertices) {
          error = "line " + std::to_string(line) + ": a face with " + std::to_string(corners) +
                  " corners, above the limit of " + std::to_string(kMaxFaceVertices);
          return false;
        }
        if (corners >= 3) triangles += corners - 2;
        return true;
      });
  if (!error.empty()) return error;
  if (triangles > kMaxModelTriangles)
    return std::to_string(triangles) + " triangles, above the limit of " +
           std::to_string(kMaxModelTriangles) + " for one model";
  if (vertices > kMaxModelVertices)
    return std::to_string(vertices) + " vertices, above the limit of " +
           std::to_string(kMaxModelVertices) + " for one model";
  return "";
}
}  // namespace

namespace {

/// Positions (finite, else an error), normals and texture coordinates.
bool copyAttributes(const tinyobj::attrib_t& attrib, ModelData& m, std::string& error) {
  const std::size_t nv = attrib.vertices.size() / 3, nn = attrib.normals.size() / 3,
                    nt = attrib.texcoords.size() / 2;
  m.positions.resize(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    for (int k = 0; k < 3; ++k) {
      const float v = attrib.vertices[3 * i + k];
      if (!std::isfinite(v)) {
        error = "vertex " + std::to_string(i + 1) + " is not finite";
        return false;
      }
      m.positions[i][k] = v;
    }
  }
  m.normals.resize(nn);
  for (std::size_t i = 0; i < nn; ++i)
    for (int k = 0; k < 3; ++k) m.normals[i][k] = attrib.normals[3 * i + k];
  m.uvs.resize(nt);
  for (std::size_t i = 0; i < nt; ++i)
    for (int k = 0; k < 2; ++k) m.uvs[i][k] = attrib.texcoords[2 * i + k];
  return true;
}

void copyMaterials(const std::vector<tinyobj::material_t>& mats, ContentMaterialReader& reader,
                   const ContentRef& ref, ModelData& m) {
  reader.origin.resize(mats.size());
  for (std::size_t i = 0; i < mats.size(); ++i) {
    const auto& t = mats[i];
    ModelMaterial mm;
    mm.name = t.name;
    mm.diffuse = {t.diffuse[0], t.diffuse[1], t.diffuse[2]};
    mm.shininess = std::clamp(static_cast<float>(t.shininess) / 128.f, 0.f, 1.f);
    mm.opacity = std::clamp(static_cast<float>(t.dissolve), 0.f, 1.f);
    if (!t.diffuse_texname.empty()) {
      const ContentRef& base = reader.origin[i].valid() ? reader.origin[i] : ref;
      mm.texture = resolveTexture(base, t.diffuse_texname);
      if (!mm.texture.valid()) m.missingTextures.push_back(t.diffuse_texname);
    }
    m.materials.push_back(std::move(mm));
  }
}

struct Tri {
  tinyobj::index_t c[3];
  unsigned smooth;
};

/// The non-degenerate triangles per material (a face without a valid one gets a default
/// material); false with `error` on an index out of range.
bool trianglesByMaterial(const std::vector<tinyobj::shape_t>& shapes, ModelData& m, std::size_t nn,
                         std::size_t nt, std::map<int, std::vector<Tri>>& out, std::string& error) {
  const std::size_t nv = m.positions.size();
  int defaultMaterial = -1;
  for (const auto& sh : shapes) {
    const auto& mesh = sh.mesh;
    std::size_t off = 0;
    for (std::size_t f = 0; f < mesh.num_face_vertices.size(); ++f) {
      const unsigned fv = mesh.num_face_vertices[f];
      if (fv != 3 || off + 3 > mesh.indices.size()) {
        off += fv;
        continue;
      }
      Tri t;
      for (int k = 0; k < 3; ++k) {
        t.c[k] = mesh.indices[off + k];
        const auto& ix = t.c[k];
        if (ix.vertex_index < 0 || static_cast<std::size_t>(ix.vertex_index) >= nv ||
            ix.normal_index >= static_cast<int>(nn) || ix.texcoord_index >= static_cast<int>(nt)) {
          error =
              "face index out of range" + (sh.name.empty() ? "" : " in group '" + sh.name + "'");
          return false;
        }
      }
      off += 3;
      if (t.c[0].vertex_index == t.c[1].vertex_index ||
          t.c[1].vertex_index == t.c[2].vertex_index || t.c[0].vertex_index == t.c[2].vertex_index)
        continue;
      t.smooth = f < mesh.smoothing_group_ids.size() ? mesh.smoothing_group_ids[f] : 0;
      int mat = f < mesh.material_ids.size() ? mesh.material_ids[f] : -1;
      if (mat < 0 || mat >= static_cast<int>(m.materials.size())) {
        if (defaultMaterial < 0) {
          defaultMaterial = static_cast<int>(m.materials.size());
          m.materials.push_back(ModelMaterial{"default", Rgb{}, 0.f, 1.f, {}});
        }
        mat = defaultMaterial;
      }
      out[mat].push_back(t);
    }
  }
  return true;
}

/// Corners shared where position, uv, normal and smoothing group agree; a flat corner of its
/// own otherwise. One part per material.
void buildParts(const std::map<int, std::vector<Tri>>& byMaterial, ModelData& m) {
  std::unordered_map<std::uint64_t, int> smoothSlots;
  std::map<std::array<int, 4>, std::uint32_t> shared;  // (pos, uv, normal, smooth) -> corner
  for (const auto& [mat, tris] : byMaterial) {
    ModelPart part;
    part.material = mat;
    part.first = static_cast<std::uint32_t>(m.triangles.size());
    for (const auto& t : tris) {
      const int face = static_cast<int>(m.triangles.size());
      std::array<std::uint32_t, 3> tri{};
      for (int k = 0; k < 3; ++k) {
        ModelCorner c;
        c.position = t.c[k].vertex_index;
        c.uv = t.c[k].texcoord_index;
        c.normal = t.c[k].normal_index;
        if (c.normal < 0 && t.smooth != 0) {
          const std::uint64_t key = (static_cast<std::uint64_t>(c.position) << 32) | t.smooth;
          auto it = smoothSlots.emplace(key, static_cast<int>(smoothSlots.size())).first;
          c.smooth = it->second;
        }
        if (c.normal < 0 && c.smooth < 0) {  // flat: a corner of its own
          c.face = face;
          tri[k] = static_cast<std::uint32_t>(m.corners.size());
          m.corners.push_back(c);
          continue;
        }
        const std::array<int, 4> key{c.position, c.uv, c.normal, c.smooth};
        auto it = shared.find(key);
        if (it == shared.end()) {
          it = shared.emplace(key, static_cast<std::uint32_t>(m.corners.size())).first;
          m.corners.push_back(c);
        }
        tri[k] = it->second;
      }
      m.triangles.push_back(tri);
    }
    part.count = static_cast<std::uint32_t>(m.triangles.size()) - part.first;
    m.parts.push_back(part);
  }
  m.smoothSlots = static_cast<int>(smoothSlots.size());
}

}  // namespace

std::shared_ptr<const ModelData> parseObjModel(const std::string& objText, const ContentRef& ref,
                                               const std::string& defaultMtl, std::string& error) {
  error = oversizedModel(objText);
  if (!error.empty()) return nullptr;
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> mats;
  std::string warn, err;
  std::istringstream in(std::string("mtllib ") + kDefaultLibName + "\n" + splitLargeFaces(objText));
  ContentMaterialReader reader(ref, defaultMtl);
  if (!tinyobj::LoadObj(&attrib, &shapes, &mats, &warn, &err, &in, &reader, true, false)) {
    error = err.empty() ? "cannot parse the OBJ file" : firstLine(err);
    return nullptr;
  }
  auto m = std::make_shared<ModelData>();
  m->source = ref.key();
  if (!copyAttributes(attrib, *m, error)) return nullptr;
  copyMaterials(mats, reader, ref, *m);
  std::map<int, std::vector<Tri>> byMaterial;
  if (!trianglesByMaterial(shapes, *m, m->normals.size(), m->uvs.size(), byMaterial, error))
    return nullptr;
  buildParts(byMaterial, *m);
  if (m->triangles.empty()) {
    error = "the OBJ file holds no triangles";
    return nullptr;
  }
  return m;
}

const std::string& ModelCache::defaultMaterials() {
  if (!defaultsLoaded_) {
    defaultsLoaded_ = true;
    std::string bytes;
    if (jar_ && jar_->read("com/eteks/sweethome3d/j3d/OBJLoader.class", bytes))
      defaults_ = extractDefaultMaterials(bytes);
  }
  return defaults_;
}

std::shared_ptr<const ModelData> ModelCache::get(const ContentRef& ref, std::string& error) {
  const std::string key = ref.key();
  auto it = models_.find(key);
  if (it == models_.end()) {
    Entry e;
    std::string text;
    const std::string ext = lowerExtension(ref.path);
    if (!ref.read(text)) {
      e.error = "cannot read the model file";
    } else if (ext == "obj" || (ext.empty() && looksLikeObj(text))) {
      e.model = parseObjModel(text, ref, defaultMaterials(), e.error);
    } else {
      e.error = "unsupported model format" + (ext.empty() ? "" : " '." + ext + "'") +
                " (only OBJ is read)";
    }
    it = models_.emplace(key, std::move(e)).first;
  }
  error = it->second.error;
  return it->second.model;
}

}  // namespace toponav::assets
