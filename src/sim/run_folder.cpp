// The run folder: preparing it, start-up cleanup, cycle dumps (docs/outputs.md).
#include "swarmdrive/sim/run_folder.hpp"

#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string_view>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/common/run_files.hpp"
#include "swarmdrive/planner/plan_json.hpp"
#include "swarmdrive/world/snapshot_json.hpp"

namespace swarmdrive::sim {

namespace fs = std::filesystem;

void prepare_out_dir(const std::string& out_dir, bool overwrite) {
  const fs::path dir(out_dir);
  std::error_code ec;
  if (fs::exists(dir / run_files::kSummary, ec) || fs::exists(dir / run_files::kCycles, ec)) {
    if (!overwrite) {
      throw InputError(out_dir + ": run folder exists (use --overwrite to replace it)");
    }
    for (const char* f : run_files::kAll) fs::remove(dir / f, ec);
    fs::remove_all(dir / run_files::kSnapshotsDir, ec);
  }
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw InputError(out_dir + ": cannot create the run folder (" + ec.message() + ")");
  }
}

StartupCleanup::StartupCleanup(std::string dir)
    : dir_(std::move(dir)), exceptions_(std::uncaught_exceptions()) {}

StartupCleanup::~StartupCleanup() {
  if (!armed_ || std::uncaught_exceptions() <= exceptions_) return;
  std::error_code ec;
  for (const char* f : run_files::kAll) {
    if (std::string_view(f) != run_files::kSumoLog) fs::remove(fs::path(dir_) / f, ec);
  }
}

void write_cycle_dump(const std::string& out_dir, int cycle, const world::Snapshot& snapshot,
                      const planner::Plan& plan) {
  const fs::path dir = fs::path(out_dir) / run_files::kSnapshotsDir;
  fs::create_directories(dir);
  char name[32];
  std::snprintf(name, sizeof name, "cycle_%06d.json", cycle);
  nlohmann::json j = {{"cycle", cycle},
                      {"snapshot", world::to_json(snapshot)},
                      {"plan", planner::plan_to_json(plan, true)}};
  std::ofstream out(dir / name);
  out << j.dump() << '\n';
  if (!out) {
    throw InputError((dir / name).string() + ": cannot write the cycle dump");
  }
}

}  // namespace swarmdrive::sim
