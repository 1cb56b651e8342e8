#pragma once
/// JSON (de)serialisation of world::Snapshot with nlohmann-json. Schema: docs/snapshot.md.
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "swarmdrive/world/snapshot.hpp"

namespace swarmdrive::world {

/// Parses a snapshot. Throws swarmdrive::InputError naming the JSON path of a missing or
/// mistyped field (e.g. "snapshot: /obstacles/2/predicted: expected an array of [x, y, yaw]").
Snapshot snapshot_from_json(const nlohmann::json& j);
nlohmann::json to_json(const Snapshot& s);

/// Reads and validates a snapshot file; errors name the file.
Snapshot load_snapshot(const std::string& path);
/// Writes a snapshot file (pretty-printed).
void save_snapshot(const Snapshot& s, const std::string& path);

}  // namespace swarmdrive::world
