// report.md of a sweep (report.hpp, docs/sweeps.md).
#include "swarmdrive/sweep/report.hpp"

#include <sched.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>

#include "swarmdrive/common/text.hpp"

namespace swarmdrive::sweep {
namespace {

/// One row of the report: the jobs of a scenario with one density, driver and varied values.
struct Group {
  std::string density;
  std::string driver;
  std::vector<std::string> varied;
  std::vector<const std::vector<std::string>*> rows;
};

std::string fixed(double v, int digits) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(digits) << v;
  return os.str();
}

/// Mean of the non-empty numeric cells of a column (nullopt if none).
std::optional<double> mean_of(const std::vector<const std::vector<std::string>*>& rows, int col) {
  double sum = 0.0;
  int n = 0;
  for (const auto* r : rows) {
    const std::optional<double> v = col >= 0 ? text::parse_number<double>((*r)[col]) : std::nullopt;
    if (v) {
      sum += *v;
      ++n;
    }
  }
  if (n == 0) return std::nullopt;
  return sum / n;
}

std::optional<double> min_of(const std::vector<const std::vector<std::string>*>& rows, int col) {
  std::optional<double> m;
  for (const auto* r : rows) {
    const std::optional<double> v = col >= 0 ? text::parse_number<double>((*r)[col]) : std::nullopt;
    if (v) m = m ? std::min(*m, *v) : *v;
  }
  return m;
}

std::string show(const std::optional<double>& v, int digits) {
  return v ? fixed(*v, digits) : "—";
}

}  // namespace

std::string machine_description() {
  cpu_set_t set;
  int cores = 0;
  if (sched_getaffinity(0, sizeof(set), &set) == 0) cores = CPU_COUNT(&set);
  std::string model;
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      model = text::trim(std::string_view(line).substr(line.find(':') + 1));
      break;
    }
  }
  return std::to_string(cores) + " cores" + (model.empty() ? "" : ", " + model);
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::strftime(buf, sizeof(buf), "%Y-%m-%d %H:%M UTC", &tm);
  return buf;
}

namespace {

using Rows = std::vector<const std::vector<std::string>*>;

/// The rows of jobs.csv grouped for the report: scenarios, drivers and groups in first-appearance
/// order (the grid's order), the varied keys (the columns between seed and status).
struct Grouped {
  std::vector<std::string> varied_keys;
  std::vector<std::string> scenarios;
  std::vector<std::string> drivers;
  std::map<std::string, std::vector<Group>> groups;  ///< per scenario
  std::map<std::string, int> status_counts;
};

Grouped group_rows(const Table& jobs) {
  const int c_scenario = jobs.column("scenario");
  const int c_driver = jobs.column("driver");
  const int c_density = jobs.column("density");
  const int c_seed = jobs.column("seed");
  const int c_status = jobs.column("status");
  Grouped g;
  std::vector<int> varied_cols;
  for (int c = c_seed + 1; c_seed >= 0 && c < c_status; ++c) {
    g.varied_keys.push_back(jobs.header[c]);
    varied_cols.push_back(c);
  }
  for (const auto& row : jobs.rows) {
    ++g.status_counts[row[c_status]];
    const std::string& sc = row[c_scenario];
    if (std::find(g.scenarios.begin(), g.scenarios.end(), sc) == g.scenarios.end()) {
      g.scenarios.push_back(sc);
    }
    if (std::find(g.drivers.begin(), g.drivers.end(), row[c_driver]) == g.drivers.end()) {
      g.drivers.push_back(row[c_driver]);
    }
    std::vector<std::string> varied;
    for (const int c : varied_cols) varied.push_back(row[c]);
    auto& list = g.groups[sc];
    auto it = std::find_if(list.begin(), list.end(), [&](const Group& x) {
      return x.density == row[c_density] && x.driver == row[c_driver] && x.varied == varied;
    });
    if (it == list.end()) {
      list.push_back({row[c_density], row[c_driver], varied, {}});
      it = list.end() - 1;
    }
    it->rows.push_back(&row);
  }
  return g;
}

/// The title, the sweep's header lines and the paragraph that explains the columns.
void write_header(std::ostream& md, const Table& jobs, const ReportHeader& h, Grouped& g) {
  md << "# Sweep report: " << h.sweep_file << "\n\n";
  md << "- sweep file: `" << h.sweep_file << "`, outputs: `" << h.out_dir << "`\n";
  md << "- date: " << h.date_utc << "\n";
  md << "- machine: " << h.machine << "\n";
  md << "- swarmdrive " << h.swarmdrive_version;
  if (!h.sumo_version.empty()) md << ", " << h.sumo_version;
  md << "\n- jobs: " << jobs.rows.size();
  bool first = true;
  for (const char* st : {"ok", "failed", "crashed", "timeout", "interrupted", "pending"}) {
    if (g.status_counts[st] == 0) continue;
    md << (first ? " (" : ", ") << g.status_counts[st] << ' ' << st;
    first = false;
  }
  md << (first ? "" : ")") << "\n\n";
  md << "One row per density" << (g.drivers.size() > 1 ? ", driver" : "")
     << (g.varied_keys.empty() ? "" : " and value of the varied keys")
     << ", aggregated over the seeds. *ran*: jobs that ran / jobs; *success*: goal reached "
        "without collision, of the jobs that ran; *collisions*: collision episodes, summed; "
        "*min clearance*: the smallest over the seeds; the other columns: means over the seeds "
        "(travel time over the runs that reached the goal). Per-job values: `jobs.csv`.\n";
}

/// One row of a scenario's table: a group aggregated over its seeds.
void write_group_row(std::ostream& md, const Table& jobs, const Group& g, bool show_driver) {
  const int c_status = jobs.column("status");
  const int c_goal = jobs.column("goal_reached");
  const int c_coll = jobs.column("collisions");
  Rows ran;
  for (const auto* r : g.rows) {
    if ((*r)[c_status] == "ok") ran.push_back(r);
  }
  int success = 0;
  long collisions = 0;
  for (const auto* r : ran) {
    const std::optional<double> coll =
        c_coll >= 0 ? text::parse_number<double>((*r)[c_coll]) : std::nullopt;
    if (coll) collisions += std::lround(*coll);
    if (c_goal >= 0 && (*r)[c_goal] == "1" && coll && *coll == 0.0) ++success;
  }
  md << "| " << g.density << " |";
  if (show_driver) md << ' ' << g.driver << " |";
  for (const std::string& v : g.varied) md << ' ' << v << " |";
  md << ' ' << ran.size() << '/' << g.rows.size() << " | ";
  if (ran.empty()) {
    md << "— | — | — | — | — | — | — | — |\n";
    return;
  }
  md << fixed(100.0 * success / static_cast<double>(ran.size()), 0) << " % | " << collisions
     << " | " << show(mean_of(ran, jobs.column("mean_speed_mps")), 2) << " | "
     << show(min_of(ran, jobs.column("min_clearance_m")), 2) << " | "
     << show(mean_of(ran, jobs.column("rms_jerk_mps3")), 2) << " | "
     << show(mean_of(ran, jobs.column("travel_time_s")), 1) << " | "
     << show(mean_of(ran, jobs.column("plan_ms_p50")), 1) << " | "
     << show(mean_of(ran, jobs.column("plan_ms_p99")), 1) << " |\n";
}

/// A scenario's section: its table, one row per group in density order.
void write_scenario(std::ostream& md, const Table& jobs, const std::string& sc, Grouped& g) {
  const bool show_driver = g.drivers.size() > 1;
  auto& list = g.groups[sc];
  std::stable_sort(list.begin(), list.end(), [](const Group& a, const Group& b) {
    const std::optional<double> x = text::parse_number<double>(a.density);
    const std::optional<double> y = text::parse_number<double>(b.density);
    if (x && y) return *x < *y;
    return x && !y;
  });
  md << "\n## " << sc << "\n\n| density (veh/h/lane) |";
  if (show_driver) md << " driver |";
  for (const std::string& k : g.varied_keys) md << ' ' << k << " |";
  md << " ran | success | collisions | mean speed (m/s) | min clearance (m) | RMS jerk (m/s³) |"
        " travel time (s) | plan ms p50 | plan ms p99 |\n|---:|";
  if (show_driver) md << "---|";
  for (std::size_t k = 0; k < g.varied_keys.size(); ++k) md << "---:|";
  md << "---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const Group& row : list) write_group_row(md, jobs, row, show_driver);
}

/// The jobs that did not run, with where to look (nothing if every job ran).
void write_not_run(std::ostream& md, const Table& jobs) {
  const int c_status = jobs.column("status");
  const int c_job = jobs.column("job");
  const int c_exit = jobs.column("exit_code");
  const int c_slurm = jobs.column("slurm_state");  // Slurm backend only
  bool any = false;
  for (const auto& row : jobs.rows) {
    if (row[c_status] == "ok") continue;
    if (!any)
      md << "\n## Jobs that did not run\n\n| job | status | exit code | log "
            "|\n|---|---|---:|---|\n";
    any = true;
    md << "| " << row[c_job] << " | " << row[c_status]
       << (c_slurm >= 0 && !row[c_slurm].empty() ? " (Slurm " + row[c_slurm] + ")" : "") << " | "
       << (c_exit >= 0 && !row[c_exit].empty() ? row[c_exit] : "—") << " | `logs/" << row[c_job]
       << ".log` |\n";
  }
}

}  // namespace

std::string report_markdown(const Table& jobs, const ReportHeader& h) {
  Grouped g = group_rows(jobs);
  std::ostringstream md;
  write_header(md, jobs, h, g);
  for (const std::string& sc : g.scenarios) write_scenario(md, jobs, sc, g);
  write_not_run(md, jobs);
  return md.str();
}

}  // namespace swarmdrive::sweep
