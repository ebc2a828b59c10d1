#pragma once
// Archive access for Sweet Home 3D content: zip archives (.jar, .sh3d, .sh3f) read in place
// through libzip, and the resolution of a home's `model=` / `image=` attributes to bytes.
//
// Resolution order for an attribute (ContentResolver::resolve):
//   1. 'jar:<url>!/<entry>': the entry in the home's archive, then in the Sweet Home 3D jar,
//      then in the archive named by a 'file:' url when it exists;
//   2. 'file:<path>': that file on disk;
//   3. an entry of the home's own archive (.sh3d), with or without a leading '/'; an entry that
//      names a folder resolves to the first .obj inside it (multi-part models);
//   4. a file relative to the folder of a plain Home.xml (or an absolute path);
//   5. an entry of the Sweet Home 3D jar (the example homes' models).

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

struct zip;  // libzip's zip_t
struct zip_stat;

namespace toponav::assets {

/// A read-only zip archive. Reads are serialised by a mutex, so one archive may be shared.
class ZipArchive {
 public:
  /// Opens `path`; LoadError if it is missing or not a zip.
  explicit ZipArchive(const std::string& path);
  ~ZipArchive();
  ZipArchive(const ZipArchive&) = delete;
  ZipArchive& operator=(const ZipArchive&) = delete;

  const std::string& path() const { return path_; }
  /// The stored name of `entry` (exact match first, then case-insensitive); empty if absent.
  std::string find(const std::string& entry) const;
  bool contains(const std::string& entry) const { return !find(entry).empty(); }
  /// Reads a whole entry (exact or case-insensitive name); false if absent. LoadError naming the
  /// archive and entry if it is corrupt (CRC), inflates beyond kMaxEntryBytes, or beyond
  /// kMaxRatio times its compressed size (zip bombs: a 400 KB file must not take 1.5 GB).
  /// `limit` lowers kMaxEntryBytes for entries with a smaller bound of their own (Home.xml).
  bool read(const std::string& entry, std::string& out,
            unsigned long long limit = kMaxEntryBytes) const;
  static constexpr unsigned long long kMaxEntryBytes = 256ull << 20;
  static constexpr unsigned long long kRatioCheckBytes = 16ull << 20;  ///< smaller: no ratio check
  static constexpr unsigned kMaxRatio = 1000;
  /// Reads at most `maxBytes` from the start of an entry (a header peek).
  bool readPrefix(const std::string& entry, std::size_t maxBytes, std::string& out) const;
  /// All entry names, in archive order.
  const std::vector<std::string>& entryNames() const { return names_; }

 private:
  void checkEntrySize(const std::string& name, const struct zip_stat& st,
                      unsigned long long limit) const;
  /// A prefix of at most `maxBytes` (no size check), or the whole entry (maxBytes = -1) checked
  /// against `limit`.
  bool readEntry(const std::string& entry, std::size_t maxBytes, unsigned long long limit,
                 std::string& out) const;
  std::string path_;
  struct zip* zip_ = nullptr;
  std::vector<std::string> names_;
  mutable std::mutex mutex_;
};

/// Where one piece of content lives: an entry of a zip archive, or a file on disk.
struct ContentRef {
  std::shared_ptr<const ZipArchive> zip;  ///< null: `path` is a file on disk
  std::string path;                       ///< entry name ('/'-separated) or file path

  bool valid() const { return !path.empty(); }
  /// Unique name for caches and messages: "<archive>!/<entry>" or the file path.
  std::string key() const;
  /// The content at `relative` to this one's folder (mtllib, map_Kd); '..' and '\' handled.
  ContentRef sibling(const std::string& relative) const;
  /// Reads the bytes; false if missing.
  bool read(std::string& out) const;
  /// The entry or file exists.
  bool exists() const;
};

/// Joins '/'-separated paths and removes '.', '..' and repeated separators.
std::string normalizePath(const std::string& path);

/// Resolves the content attributes of one home (see the order at the top of this file).
class ContentResolver {
 public:
  /// `homeZip` is the .sh3d archive (or null), `homeFolder` the folder of a plain Home.xml (or
  /// empty), `jarPath` the Sweet Home 3D jar (opened on first use; may be absent).
  ContentResolver(std::shared_ptr<const ZipArchive> homeZip, std::string homeFolder,
                  std::string jarPath);

  /// Invalid ref if the attribute matches nothing.
  ContentRef resolve(const std::string& attribute);
  /// The Sweet Home 3D jar, opened once; nullptr when it is absent.
  std::shared_ptr<const ZipArchive> jar();
  /// Uses an already opened jar instead of opening `jarPath` again.
  void useJar(std::shared_ptr<const ZipArchive> jar) {
    jar_ = std::move(jar);
    jarTried_ = true;
  }

 private:
  ContentRef inZip(const std::shared_ptr<const ZipArchive>& z, const std::string& entry) const;
  std::shared_ptr<const ZipArchive> openOther(const std::string& path);

  std::shared_ptr<const ZipArchive> homeZip_;
  std::string homeFolder_;
  std::string jarPath_;
  std::shared_ptr<const ZipArchive> jar_;
  bool jarTried_ = false;
  std::map<std::string, std::shared_ptr<const ZipArchive>> others_;
};

}  // namespace toponav::assets
