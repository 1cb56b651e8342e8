// libFuzzer target: the snapshot JSON reader (world::load_snapshot: duplicate-key aware parse,
// schema walk, validate). Any input must either load or throw swarmdrive::InputError; a loaded
// snapshot must survive a save/load round trip unchanged (docs/snapshot.md).
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/world/snapshot.hpp"
#include "swarmdrive/world/snapshot_json.hpp"

namespace {

/// One scratch file per fuzzing process (load_snapshot reads files only).
const std::string& scratch_path() {
  static const std::string path =
      "/tmp/swarmdrive_fuzz_snapshot_" + std::to_string(::getpid()) + ".json";
  // Registered after `path` is constructed, so it runs before `path` is destroyed.
  static const bool cleanup = std::atexit([] { std::remove(scratch_path().c_str()); }) == 0;
  (void)cleanup;
  return path;
}

void write_file(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace swarmdrive;
  const std::string& path = scratch_path();
  write_file(path, data, size);
  world::Snapshot s;
  try {
    s = world::load_snapshot(path);
  } catch (const InputError& e) {
    // Expected for bad input: a one-line message that names the file.
    const std::string what = e.what();
    if (what.rfind(path + ": ", 0) != 0 || what.find('\n') != std::string::npos) {
      std::fprintf(stderr, "error message does not name the file in one line: %s\n", what.c_str());
      std::abort();
    }
    return 0;
  }
  // A loaded snapshot is valid, and writing and reading it again gives the same document.
  if (const std::string problem = world::validate(s); !problem.empty()) {
    std::fprintf(stderr, "loaded snapshot fails validate(): %s\n", problem.c_str());
    std::abort();
  }
  const nlohmann::json once = world::to_json(s);
  const nlohmann::json twice = world::to_json(world::snapshot_from_json(once));
  if (once != twice) {
    std::fprintf(stderr, "round trip changed the snapshot:\n%s\n%s\n", once.dump().c_str(),
                 twice.dump().c_str());
    std::abort();
  }
  // Predictions of a valid snapshot are finite at any time.
  for (const world::Obstacle& o : s.obstacles) {
    for (const double t : {-1.0, 0.0, 0.1, 0.3, 1.234, 7.2, 1e6}) {
      const world::Pose2 p = world::predicted_pose(o, t);
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.yaw_rad)) {
        std::fprintf(stderr, "predicted_pose(%s, %g) is not finite\n", o.id.c_str(), t);
        std::abort();
      }
    }
  }
  return 0;
}
