#pragma once
/// The names of the files a `swarmdrive run` writes into its run folder (docs/outputs.md), one
/// list for every C++ user: the run itself (recorder, SUMO's arguments, the run folder's
/// preparation and clean-up) and the sweep that reads the runs' summaries.
#include <array>

namespace swarmdrive::run_files {

inline constexpr const char* kSummary = "summary.json";         ///< the run's summary
inline constexpr const char* kSummaryTmp = "summary.json.tmp";  ///< summary being written
inline constexpr const char* kCycles = "cycles.csv";            ///< one row per SUMO step
inline constexpr const char* kTripinfo = "tripinfo.xml";        ///< SUMO's --tripinfo-output
inline constexpr const char* kCollisions = "collisions.xml";    ///< SUMO's --collision-output
inline constexpr const char* kFcd = "fcd.xml";                  ///< SUMO's --fcd-output (--fcd)
inline constexpr const char* kSumoLog = "sumo.log";             ///< SUMO's --log and start-up
inline constexpr const char* kSnapshotsDir = "snapshots";       ///< the cycle dumps (a folder)
/// The ego's no-teleport vType, an additional file for SUMO (a .sumocfg that teleports).
inline constexpr const char* kNoTeleportType = "ego_no_teleport.add.xml";

/// Every file a run writes directly into its folder (kSnapshotsDir is a folder of its own).
inline constexpr std::array<const char*, 8> kAll = {
    kSummary, kSummaryTmp, kCycles, kTripinfo, kCollisions, kFcd, kSumoLog, kNoTeleportType};

}  // namespace swarmdrive::run_files
