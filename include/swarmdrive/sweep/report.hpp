#pragma once
/// report.md of a sweep: a header (sweep file, date, machine, versions, job counts) and one
/// markdown table per scenario with a row per density (and driver and varied-key values),
/// aggregated over the seeds, built from jobs.csv alone (docs/sweeps.md).
#include <string>

#include "swarmdrive/sweep/results.hpp"

namespace swarmdrive::sweep {

struct ReportHeader {
  std::string sweep_file;          ///< as given
  std::string out_dir;             ///< the sweep's output folder
  std::string date_utc;            ///< "2026-12-12 15:30 UTC"
  std::string machine;             ///< "2 cores, Intel(R) Xeon(R) ..."
  std::string swarmdrive_version;  ///< of the sweeping executable
  std::string sumo_version;        ///< from the summaries ("" if none)
};

/// The markdown text of report.md for the rows of jobs.csv.
std::string report_markdown(const Table& jobs, const ReportHeader& header);

/// "N cores, <CPU model>" of this machine (nproc and /proc/cpuinfo).
std::string machine_description();

/// The current time as "YYYY-MM-DD HH:MM UTC".
std::string utc_now();

}  // namespace swarmdrive::sweep
