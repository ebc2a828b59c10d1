#include "core/assets/furniture_catalog.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

#include "core/assets/archive.h"
#include "core/assets/obj_model.h"
#include "core/assets/piece_mesh.h"
#include "core/common/check.h"
#include "core/common/log.h"
#include "core/common/parse_digits.h"
#include "core/common/paths.h"

namespace toponav::assets {

namespace fs = std::filesystem;

namespace {

void appendUtf8(std::string& out, unsigned cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

// Resolves escapes of a key or value (ISO-8859-1 bytes in, UTF-8 out).
std::string unescape(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c != '\\' || i + 1 >= s.size()) {
      appendUtf8(out, c);
      continue;
    }
    const char e = s[++i];
    if (e == 'u' && i + 4 < s.size()) {
      const std::string hex = s.substr(i + 1, 4);
      if (hex.size() == 4 && std::all_of(hex.begin(), hex.end(), [](char h) {
            return std::isxdigit(static_cast<unsigned char>(h));
          })) {
        unsigned cp = static_cast<unsigned>(std::strtoul(hex.c_str(), nullptr, 16));
        i += 4;
        // A surrogate pair written as two escapes.
        if (cp >= 0xD800 && cp < 0xDC00 && i + 6 < s.size() && s.compare(i + 1, 2, "\\u") == 0) {
          const unsigned lo =
              static_cast<unsigned>(std::strtoul(s.substr(i + 3, 4).c_str(), nullptr, 16));
          if (lo >= 0xDC00 && lo < 0xE000) {
            cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
            i += 6;
          }
        }
        appendUtf8(out, cp);
        continue;
      }
    }
    switch (e) {
      case 't':
        out += '\t';
        break;
      case 'n':
        out += '\n';
        break;
      case 'r':
        out += '\r';
        break;
      case 'f':
        out += '\f';
        break;
      default:
        appendUtf8(out, static_cast<unsigned char>(e));
    }
  }
  return out;
}

bool isBlank(char c) { return c == ' ' || c == '\t' || c == '\f'; }

double toNumber(const std::string& s, bool& ok) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  ok = end != s.c_str() && std::isfinite(v);
  return v;
}

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

std::map<std::string, std::string> parseJavaProperties(const std::string& text) {
  std::vector<std::string> lines;
  {
    std::size_t i = 0;
    while (i <= text.size()) {
      const std::size_t e = text.find_first_of("\r\n", i);
      if (e == std::string::npos) {
        lines.push_back(text.substr(i));
        break;
      }
      lines.push_back(text.substr(i, e - i));
      i = e + ((text[e] == '\r' && e + 1 < text.size() && text[e + 1] == '\n') ? 2 : 1);
    }
  }
  std::map<std::string, std::string> out;
  for (std::size_t li = 0; li < lines.size(); ++li) {
    std::string line = lines[li];
    std::size_t b = 0;
    while (b < line.size() && isBlank(line[b])) ++b;
    line.erase(0, b);
    if (line.empty() || line[0] == '#' || line[0] == '!') continue;
    // Join continuation lines (an odd number of trailing backslashes).
    auto trailing = [](const std::string& l) {
      std::size_t n = 0;
      while (n < l.size() && l[l.size() - 1 - n] == '\\') ++n;
      return n;
    };
    while (trailing(line) % 2 == 1 && li + 1 < lines.size()) {
      line.pop_back();
      std::string next = lines[++li];
      std::size_t nb = 0;
      while (nb < next.size() && isBlank(next[nb])) ++nb;
      line += next.substr(nb);
    }
    // Key: up to an unescaped '=', ':' or blank.
    std::size_t k = 0;
    while (k < line.size()) {
      if (line[k] == '\\') {
        k += 2;
        continue;
      }
      if (line[k] == '=' || line[k] == ':' || isBlank(line[k])) break;
      ++k;
    }
    const std::string key = line.substr(0, std::min(k, line.size()));
    std::size_t v = k;
    while (v < line.size() && isBlank(line[v])) ++v;
    if (v < line.size() && (line[v] == '=' || line[v] == ':')) ++v;
    while (v < line.size() && isBlank(line[v])) ++v;
    out[unescape(key)] = unescape(v < line.size() ? line.substr(v) : std::string());
  }
  return out;
}

FurnitureCatalog::FurnitureCatalog() : FurnitureCatalog(sweetHome3dDir() + "/furniture") {}

FurnitureCatalog::FurnitureCatalog(const std::string& folder)
    : models_(std::make_unique<ModelCache>(nullptr)) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return;
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(folder, ec))
    if (e.is_regular_file() && lower(e.path().extension().string()) == ".sh3f")
      files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    try {
      readCatalog(f);
    } catch (const LoadError& e) {
      warnings_.push_back(e.what());
      TOPONAV_LOG_WARN("{}", e.what());
    }
  }
}

FurnitureCatalog::~FurnitureCatalog() = default;

void FurnitureCatalog::readCatalog(const std::string& path) {
  auto zip = std::make_shared<const ZipArchive>(path);
  std::string text;
  if (!zip->read("PluginFurnitureCatalog.properties", text))
    throw LoadError(path, "PluginFurnitureCatalog.properties", "entry missing");
  const auto props = parseJavaProperties(text);
  std::vector<int> indices;
  for (const auto& [key, value] : props)
    if (key.rfind("id#", 0) == 0)
      if (const auto n = parseDigits(key.substr(3))) indices.push_back(*n);
  std::sort(indices.begin(), indices.end());
  std::map<std::string, bool> mtlTextured;  // MTL entry -> uses an image
  auto get = [&](const std::string& field, int n) {
    auto it = props.find(field + "#" + std::to_string(n));
    return it == props.end() ? std::string() : it->second;
  };
  for (int n : indices) {
    CatalogEntry e;
    e.id = get("id", n);
    e.name = get("name", n);
    e.category = get("category", n);
    e.creator = get("creator", n);
    e.catalogFile = path;
    e.model = get("model", n);
    while (!e.model.empty() && e.model[0] == '/') e.model.erase(0, 1);
    bool okW = false, okD = false, okH = false, okE = true;
    e.width = toNumber(get("width", n), okW) * 0.01;
    e.depth = toNumber(get("depth", n), okD) * 0.01;
    e.height = toNumber(get("height", n), okH) * 0.01;
    if (const std::string el = get("elevation", n); !el.empty())
      e.elevation = toNumber(el, okE) * 0.01;
    e.doorOrWindow = get("doorOrWindow", n) == "true";
    if (const std::string rot = get("modelRotation", n); !rot.empty()) {
      std::istringstream in(rot);
      int k = 0;
      while (k < 9 && in >> e.modelRotation[k]) ++k;
      e.hasModelRotation = k == 9;
    }
    const std::string where = "entry #" + std::to_string(n) + " '" + e.id + "'";
    if (e.model.empty() || !okW || !okD || !okH || !okE || e.width <= 0 || e.depth <= 0 ||
        e.height <= 0 || !zip->contains(e.model)) {
      warnings_.push_back(path + ": " + where + ": missing model or size; skipped");
      continue;
    }
    // Textured: an mtllib named near the top of the OBJ uses an image.
    std::string head;
    zip->readPrefix(e.model, 16384, head);
    std::istringstream lines(head);
    std::string line;
    const ContentRef obj{zip, e.model};
    while (std::getline(lines, line) && !e.textured) {
      if (line.rfind("mtllib", 0) != 0) continue;
      std::istringstream names(line.substr(6));
      std::string mtl;
      while (names >> mtl && !e.textured) {
        const ContentRef ref = obj.sibling(mtl);
        auto it = mtlTextured.find(ref.path);
        if (it == mtlTextured.end()) it = mtlTextured.emplace(ref.path, mtlHasTexture(ref)).first;
        e.textured = it->second;
      }
    }
    entries_.push_back(std::move(e));
  }
  archives_[path] = zip;
}

const CatalogEntry* FurnitureCatalog::find(const std::string& idOrName) const {
  for (const auto& e : entries_)
    if (e.id == idOrName) return &e;
  for (const auto& e : entries_)
    if (e.name == idOrName) return &e;
  return nullptr;
}

SceneObject FurnitureCatalog::loadCatalogObject(const std::string& catalogIdOrName, int id,
                                                Scene& scene, const HomeLoadConfig& cfg) const {
  TOPONAV_ASSERT(id >= 1);
  const CatalogEntry* e = find(catalogIdOrName);
  if (!e)
    throw LoadError("", "catalog model",
                    "unknown furniture catalog id or name '" + catalogIdOrName + "' (" +
                        std::to_string(entries_.size()) + " entries listed)");
  std::lock_guard<std::mutex> lock(mutex_);
  const ContentRef ref{archives_.at(e->catalogFile), e->model};
  std::string error;
  const auto model = models_->get(ref, error);
  if (!model) throw LoadError(e->catalogFile, e->model, "model of '" + e->id + "': " + error);
  PiecePlacement pl;
  pl.width = e->width, pl.depth = e->depth, pl.height = e->height;
  pl.hasModelRotation = e->hasModelRotation;
  pl.modelRotation = e->modelRotation;
  PieceAppearance look;
  look.proceduralDetail = cfg.proceduralDetail;
  MaterialTable table(scene, cfg.maxTextureSize);
  for (const auto& t : model->missingTextures)
    table.warn("catalog model '" + e->id + "': texture '" + t + "' not found; left untextured");
  SceneObject obj;
  obj.id = id;
  obj.kind = e->doorOrWindow ? ObjectKind::Window : ObjectKind::Furniture;
  obj.name = e->name;
  obj.catalogId = e->id;
  obj.mesh = placeModel(*model, pl, look, table);
  obj.transform = identityMat4();
  obj.bounds = meshBounds(obj.mesh);
  const std::string n = lower(e->name + " " + e->id);
  const bool flat = e->height < cfg.flatItemHeight || n.find("rug") != std::string::npos ||
                    n.find("carpet") != std::string::npos;
  if (!flat) obj.collision.push_back(pieceFootprint(pl));
  return obj;
}

void placeObject(SceneObject& obj, double x, double z, double yaw) {
  const Mat4& m = obj.transform;
  TOPONAV_ASSERT_MSG(std::abs(m[5] - 1.f) < 1e-4f, "placeObject needs an upright transform");
  const double yaw0 = std::atan2(-static_cast<double>(m[2]), static_cast<double>(m[0]));
  const Pose2 before(m[12], m[14], yaw0), after(x, z, yaw);
  const double y = m[13];
  for (auto& f : obj.collision) {
    const Vec2 w = after.transform(before.inverseTransform({f.cx, f.cz}));
    f.cx = w.x, f.cz = w.z;
    f.angle = wrapAngle(f.angle - yaw0 + yaw);
  }
  obj.transform = poseMat4(x, y, z, yaw);
  obj.bounds = meshBounds(obj.mesh, obj.transform);
}

}  // namespace toponav::assets
