#pragma once
// The maps the server knows: the built-in maps (data_root()/maps, read-only) and the user
// maps folder (`--maps-dir`). A user map is saved durably and atomically (a temporary file
// in the same folder, fsync, rename, fsync of the folder), so it is never half-written or
// lost; names are 1-64 characters of [A-Za-z0-9_-], so a path can never leave the folder;
// a built-in name is never written.
#include "http/errors.h"
#include "http/limits.h"

#include <filesystem>
#include <mutex>
#include <optional>

namespace hexplan::http {

class MapStore {
public:
  MapStore(std::filesystem::path user_dir, const Limits& limits);

  const std::filesystem::path& user_dir() const { return user_dir_; }
  bool is_builtin(const std::string& name) const;
  // Built-in maps first, then saved ones, each sorted by name:
  // [{"name", "builtin", "description"}].
  json list() const;
  // A map by name (built-in first). nullopt when there is none; InputError when its file
  // is broken. Throws invalid_field on a malformed name.
  std::optional<MapSpec> find(const std::string& name, const std::string& field = "name") const;
  // Saves a user map under `name` (the map's own name is set to it). Returns true when the
  // map is new, false when it replaced a saved one. 409 for a built-in name, 422 when the
  // folder already holds max_user_maps maps.
  bool save(const std::string& name, MapSpec map);

private:
  std::filesystem::path user_path(const std::string& name) const;
  std::vector<std::string> user_names() const;

  std::filesystem::path user_dir_;
  const Limits& limits_;
  std::mutex write_mu_;  // one save at a time (temporary names, the count limit)
};

// Checks a map name from a URL or a body; invalid_field naming `field` otherwise.
void check_map_name(const std::string& name, const std::string& field);

}  // namespace hexplan::http
