#include "core/assets/archive.h"

#include <zip.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <sstream>

#include "core/common/check.h"
#include "core/common/files.h"

namespace toponav::assets {

namespace fs = std::filesystem;

void ZipArchive::checkEntrySize(const std::string& name, const zip_stat_t& st,
                                unsigned long long limit) const {
  if (st.size > limit)
    throw LoadError(path_, name,
                    "entry inflates to " + mebibytes(st.size) + ", above the " + mebibytes(limit) +
                        " limit; not read");
  if ((st.valid & ZIP_STAT_COMP_SIZE) && st.size > kRatioCheckBytes &&
      st.size > kMaxRatio * std::max<zip_uint64_t>(st.comp_size, 1))
    throw LoadError(path_, name,
                    "entry inflates " +
                        std::to_string(st.size / std::max<zip_uint64_t>(st.comp_size, 1)) +
                        " times its stored size (" + mebibytes(st.size) + "), above the " +
                        std::to_string(kMaxRatio) + ":1 limit of a zip bomb check; not read");
}

ZipArchive::ZipArchive(const std::string& path) : path_(path) {
  int code = 0;
  zip_ = zip_open(path.c_str(), ZIP_RDONLY, &code);
  if (!zip_) {
    zip_error_t err;
    zip_error_init_with_code(&err, code);
    std::string msg = zip_error_strerror(&err);
    zip_error_fini(&err);
    throw LoadError(path, "", "cannot open as a zip archive: " + msg);
  }
  const zip_int64_t n = zip_get_num_entries(zip_, 0);
  names_.reserve(static_cast<std::size_t>(std::max<zip_int64_t>(n, 0)));
  for (zip_int64_t i = 0; i < n; ++i) {
    const char* name = zip_get_name(zip_, static_cast<zip_uint64_t>(i), 0);
    names_.emplace_back(name ? name : "");
  }
}

ZipArchive::~ZipArchive() {
  if (zip_) zip_discard(zip_);
}

std::string ZipArchive::find(const std::string& entry) const {
  if (entry.empty()) return {};
  std::lock_guard<std::mutex> lock(mutex_);
  zip_int64_t i = zip_name_locate(zip_, entry.c_str(), 0);
  if (i < 0) i = zip_name_locate(zip_, entry.c_str(), ZIP_FL_NOCASE);
  if (i < 0) return {};
  return names_[static_cast<std::size_t>(i)];
}

bool ZipArchive::read(const std::string& entry, std::string& out, unsigned long long limit) const {
  return readEntry(entry, static_cast<std::size_t>(-1), std::min(limit, kMaxEntryBytes), out);
}

bool ZipArchive::readPrefix(const std::string& entry, std::size_t maxBytes,
                            std::string& out) const {
  return readEntry(entry, maxBytes, kMaxEntryBytes, out);
}

bool ZipArchive::readEntry(const std::string& entry, std::size_t maxBytes, unsigned long long limit,
                           std::string& out) const {
  out.clear();
  if (entry.empty()) return false;
  std::lock_guard<std::mutex> lock(mutex_);
  zip_int64_t i = zip_name_locate(zip_, entry.c_str(), 0);
  if (i < 0) i = zip_name_locate(zip_, entry.c_str(), ZIP_FL_NOCASE);
  if (i < 0) return false;
  const std::string& name = names_[static_cast<std::size_t>(i)];
  zip_stat_t st;
  zip_stat_init(&st);
  if (zip_stat_index(zip_, static_cast<zip_uint64_t>(i), 0, &st) != 0) return false;
  const bool whole = maxBytes == static_cast<std::size_t>(-1);
  if (whole && (st.valid & ZIP_STAT_SIZE)) checkEntrySize(name, st, limit);
  zip_file_t* f = zip_fopen_index(zip_, static_cast<zip_uint64_t>(i), 0);
  if (!f) return false;
  if (st.valid & ZIP_STAT_SIZE)
    out.reserve(static_cast<std::size_t>(std::min<zip_uint64_t>(st.size, maxBytes)));
  char buf[65536];
  while (out.size() < maxBytes) {
    const std::size_t want = std::min<std::size_t>(sizeof buf, maxBytes - out.size());
    const zip_int64_t got = zip_fread(f, buf, want);
    if (got < 0) {
      zip_error_t* e = zip_file_get_error(f);
      const bool crc = zip_error_code_zip(e) == ZIP_ER_CRC;
      const std::string why = zip_error_strerror(e);
      zip_fclose(f);
      out.clear();
      throw LoadError(
          path_, name,
          crc ? "corrupt entry: its CRC check failed" : "cannot read the entry: " + why);
    }
    if (got == 0) break;
    out.append(buf, static_cast<std::size_t>(got));
    if (whole && out.size() > limit) {  // the stored size may lie
      zip_fclose(f);
      out.clear();
      throw LoadError(path_, name,
                      "entry inflates to more than the " + mebibytes(limit) + " limit; not read");
    }
  }
  zip_fclose(f);
  return true;
}

std::string normalizePath(const std::string& path) {
  std::string p = path;
  std::replace(p.begin(), p.end(), '\\', '/');
  const bool absolute = !p.empty() && p[0] == '/';
  std::vector<std::string> parts;
  std::stringstream ss(p);
  std::string seg;
  while (std::getline(ss, seg, '/')) {
    if (seg.empty() || seg == ".") continue;
    if (seg == "..") {
      if (!parts.empty() && parts.back() != "..") {
        parts.pop_back();
        continue;
      }
      if (absolute) continue;
    }
    parts.push_back(seg);
  }
  std::string out = absolute ? "/" : "";
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? "/" : "") + parts[i];
  return out;
}

std::string ContentRef::key() const {
  if (!zip) return path;
  return zip->path() + "!/" + path;
}

ContentRef ContentRef::sibling(const std::string& relative) const {
  std::string rel = relative;
  std::replace(rel.begin(), rel.end(), '\\', '/');
  ContentRef out;
  out.zip = zip;
  const auto slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
  if (zip) {
    while (!rel.empty() && rel[0] == '/') rel.erase(0, 1);
    out.path = normalizePath(dir + rel);
    const std::string stored = zip->find(out.path);
    if (!stored.empty()) out.path = stored;
  } else {
    out.path = (!rel.empty() && rel[0] == '/') ? rel : normalizePath(dir + rel);
  }
  return out;
}

bool ContentRef::exists() const {
  if (!valid()) return false;
  if (zip) return zip->contains(path);
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

bool ContentRef::read(std::string& out) const {
  if (!valid()) return false;
  if (zip) return zip->read(path, out);
  return readFile(path, out);
}

ContentResolver::ContentResolver(std::shared_ptr<const ZipArchive> homeZip, std::string homeFolder,
                                 std::string jarPath)
    : homeZip_(std::move(homeZip)),
      homeFolder_(std::move(homeFolder)),
      jarPath_(std::move(jarPath)) {}

std::shared_ptr<const ZipArchive> ContentResolver::jar() {
  if (!jarTried_) {
    jarTried_ = true;
    std::error_code ec;
    if (!jarPath_.empty() && fs::is_regular_file(jarPath_, ec))
      jar_ = std::make_shared<const ZipArchive>(jarPath_);
  }
  return jar_;
}

ContentRef ContentResolver::inZip(const std::shared_ptr<const ZipArchive>& z,
                                  const std::string& entry) const {
  if (!z) return {};
  std::string e = entry;
  while (!e.empty() && e[0] == '/') e.erase(0, 1);
  if (e.empty()) return {};
  std::string stored = z->find(e);
  if (!stored.empty() && stored.back() != '/') return {z, stored};
  // A folder entry (multi-part model): its first OBJ file.
  const std::string prefix = (stored.empty() ? e : stored.substr(0, stored.size() - 1)) + "/";
  for (const auto& n : z->entryNames()) {
    if (n.size() > prefix.size() && n.compare(0, prefix.size(), prefix) == 0 && n.size() > 4 &&
        n.compare(n.size() - 4, 4, ".obj") == 0)
      return {z, n};
  }
  return {};
}

std::shared_ptr<const ZipArchive> ContentResolver::openOther(const std::string& path) {
  auto it = others_.find(path);
  if (it != others_.end()) return it->second;
  std::shared_ptr<const ZipArchive> z;
  std::error_code ec;
  if (fs::is_regular_file(path, ec)) {
    try {
      z = std::make_shared<const ZipArchive>(path);
    } catch (const LoadError&) {
      z = nullptr;
    }
  }
  others_[path] = z;
  return z;
}

namespace {
// 'file:/a%20b' -> '/a b'.
std::string fileUrlPath(const std::string& url) {
  std::string p = url.substr(5);
  if (p.rfind("//", 0) == 0) p = p.substr(2);
  std::string out;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p[i] == '%' && i + 2 < p.size() && std::isxdigit(static_cast<unsigned char>(p[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(p[i + 2]))) {
      out += static_cast<char>(std::stoi(p.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += p[i];
    }
  }
  return out;
}
}  // namespace

ContentRef ContentResolver::resolve(const std::string& attribute) {
  if (attribute.empty()) return {};
  if (attribute.rfind("jar:", 0) == 0) {
    const auto bang = attribute.find("!/");
    if (bang == std::string::npos) return {};
    const std::string url = attribute.substr(4, bang - 4);
    const std::string entry = attribute.substr(bang + 2);
    if (auto r = inZip(homeZip_, entry); r.valid()) return r;
    if (auto r = inZip(jar(), entry); r.valid()) return r;
    if (url.rfind("file:", 0) == 0) return inZip(openOther(fileUrlPath(url)), entry);
    return {};
  }
  std::error_code ec;
  if (attribute.rfind("file:", 0) == 0) {
    const std::string p = fileUrlPath(attribute);
    if (fs::is_regular_file(p, ec)) return {nullptr, p};
    return {};
  }
  if (auto r = inZip(homeZip_, attribute); r.valid()) return r;
  if (!homeFolder_.empty() || attribute[0] == '/') {
    const std::string p =
        attribute[0] == '/' ? attribute : normalizePath(homeFolder_ + "/" + attribute);
    if (fs::is_regular_file(p, ec)) return {nullptr, p};
  }
  return inZip(jar(), attribute);
}

}  // namespace toponav::assets
