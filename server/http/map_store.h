#pragma once
// The maps the server knows: the built-in maps (data_root()/maps, read-only) and the user
// maps folder (`--maps-dir`). A user map is saved durably and atomically (a temporary file
// in the same folder, fsync, rename, fsync of the folder), so it is never half-written or
// lost; names are 1-64 characters of [A-Za-z0-9_-], so a path can never leave the folder;
// a built-in name is never written.
#include "http/errors.h"
#include "http/limits.h"

#include <filesystem>
#include <map>
#include <mutex>
#include <optional>

namespace hexplan::http {

class MapStore {
public:
  MapStore(std::filesystem::path user_dir, const Limits& limits);

  const std::filesystem::path& user_dir() const { return user_dir_; }
  bool is_builtin(const std::string& name) const;
  // Built-in maps first, then saved ones, each sorted by name:
  // [{"name", "builtin", "description"}]. Descriptions come from a small index
  // (user_dir/.index.json: name, size, modification time, description), so a listing
  // reads the folder and stats each file but parses only maps changed since they were
  // indexed (by this server or another program).
  json list() const;
  // A map by name (built-in first). nullopt when there is none; 500 corrupt_map when its
  // file cannot be read as a map (the server's data, not the client's request). Throws
  // invalid_field on a malformed name.
  std::optional<MapSpec> find(const std::string& name, const std::string& field = "name") const;
  // Saves a user map under `name` (the map's own name is set to it), as compact JSON.
  // Returns true when the map is new, false when it replaced a saved one. 409 for a
  // built-in name, 422 when the folder already holds max_user_maps maps.
  bool save(const std::string& name, MapSpec map);
  // Deletes a saved map: 404 when there is none, 409 for a built-in name.
  void remove(const std::string& name);

private:
  struct IndexEntry {
    std::uintmax_t size = 0;
    std::int64_t mtime_ns = 0;
    std::string description;
  };
  std::filesystem::path user_path(const std::string& name) const;
  std::vector<std::string> user_names() const;
  // The description of a user map, from the index when its file has not changed.
  std::string indexed_description(const std::string& name, bool& index_changed) const;
  void write_index_locked() const;  // index_mu_ held
  void load_index_locked() const;

  std::filesystem::path user_dir_;
  const Limits& limits_;
  std::mutex write_mu_;  // one save at a time (temporary names, the count limit)
  mutable std::mutex index_mu_;
  mutable bool index_loaded_ = false;
  mutable std::map<std::string, IndexEntry> index_;
};

// Writes `content` to `path` atomically and durably (temporary file in the same folder,
// fsync, rename, fsync of the folder): a reader sees the old file or the whole new one.
// A full disk (ENOSPC, EDQUOT) is 507 disk_full naming the file; any other failure a
// std::runtime_error (500 internal) naming the file and the system's reason.
void write_file_durably(const std::filesystem::path& path, const std::string& content);
// What write_file_durably throws for a failure with errno `err` writing `path`.
[[noreturn]] void throw_write_error(const std::filesystem::path& path, int err);

// Removes the temporary files of write_file_durably (".<file>.tmp.<pid>.<n>") that a crash
// left in `dir`: those of this process or of a process that is gone, and any an hour old.
// Those of another live process's write in progress are kept. Returns how many went.
std::size_t remove_stale_temporaries(const std::filesystem::path& dir);

// Checks a map name from a URL or a body; invalid_field naming `field` otherwise.
void check_map_name(const std::string& name, const std::string& field);

}  // namespace hexplan::http
