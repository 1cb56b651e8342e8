// sweep results: statuses, job records, summary metrics and jobs.csv (results.hpp).
#include "swarmdrive/sweep/results.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "swarmdrive/common/child_process.hpp"
#include "swarmdrive/common/exit_code.hpp"
#include "swarmdrive/common/run_files.hpp"
#include "swarmdrive/common/text.hpp"

namespace swarmdrive::sweep {
namespace fs = std::filesystem;

namespace {

/// The metric columns and where each comes from in summary.json ("" = not from the summary).
struct Metric {
  const char* column;
  const char* key;      ///< top-level key
  const char* sub_key;  ///< nested key (plan_ms) or nullptr
};
const std::vector<Metric>& metrics() {
  static const std::vector<Metric> m = {
      {"outcome", "outcome", nullptr},
      {"goal_reached", "goal_reached", nullptr},
      {"sim_time_s", "sim_time_s", nullptr},
      {"travel_time_s", "travel_time_s", nullptr},
      {"distance_m", "distance_m", nullptr},
      {"mean_speed_mps", "mean_speed_mps", nullptr},
      {"collisions", "collisions", nullptr},
      {"min_clearance_m", "min_clearance_m", nullptr},
      {"max_abs_accel_mps2", "max_abs_accel_mps2", nullptr},
      {"rms_jerk_mps3", "rms_jerk_mps3", nullptr},
      {"plan_ms_p50", "plan_ms", "p50"},
      {"plan_ms_p99", "plan_ms", "p99"},
      {"fallback_cycles", "fallback_cycles", nullptr},
      {"real_time_factor", "real_time_factor", nullptr},
      {"swarmdrive_version", "swarmdrive_version", nullptr},  // of the build that ran the job
  };
  return m;
}

/// A JSON value as a CSV cell: numbers in shortest form, booleans 0/1, strings as they are,
/// null or anything else empty.
std::string cell(const nlohmann::json& v) {
  if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number_unsigned()) return std::to_string(v.get<unsigned long long>());
  if (v.is_number()) return text::format_number(v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  return {};
}

}  // namespace

const char* to_string(Status s) {
  switch (s) {
    case Status::ok:
      return "ok";
    case Status::failed:
      return "failed";
    case Status::crashed:
      return "crashed";
    case Status::timeout:
      return "timeout";
    case Status::interrupted:
      return "interrupted";
    case Status::pending:
      return "pending";
  }
  return "pending";
}

std::optional<Status> status_from_string(const std::string& s) {
  for (const Status st : {Status::ok, Status::failed, Status::crashed, Status::timeout,
                          Status::interrupted, Status::pending}) {
    if (s == to_string(st)) return st;
  }
  return std::nullopt;
}

nlohmann::json read_json_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return nullptr;
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return nullptr;
  }
}

nlohmann::json read_summary(const std::string& job_dir) {
  nlohmann::json j = read_json_file((fs::path(job_dir) / run_files::kSummary).string());
  if (j.is_object() && j.contains("outcome") && j["outcome"].is_string()) return j;
  return nullptr;
}

int exit_code_of(int wait_status) {
  return process::exit_code_of_status(wait_status);
}

Status classify(int wait_status, bool timed_out, bool interrupted, const nlohmann::json& summary) {
  const bool exited = WIFEXITED(wait_status);
  const int code = exited ? WEXITSTATUS(wait_status) : -1;
  const bool finished = !summary.is_null() && summary.value("outcome", "") != "interrupted";
  if (exited && is_driving_outcome(code) && finished) return Status::ok;
  if (timed_out) return Status::timeout;
  if (interrupted || (exited && code == to_int(ExitCode::kInterrupted))) {
    return Status::interrupted;
  }
  if (WIFSIGNALED(wait_status)) return Status::crashed;
  return Status::failed;
}

nlohmann::json job_record(const Job& job, const std::vector<std::string>& args,
                          const std::string& status, const JobResult* result) {
  nlohmann::json r = {{"job", job.name}, {"args", args}, {"status", status}};
  if (result != nullptr) {
    r["exit_code"] = result->exit_code ? nlohmann::json(*result->exit_code) : nlohmann::json();
    r["wall_s"] = result->wall_s >= 0.0 ? nlohmann::json(result->wall_s) : nlohmann::json();
  }
  return r;
}

std::optional<JobResult> resumable_result(const nlohmann::json& record,
                                          const std::vector<std::string>& args,
                                          const std::string& job_dir) {
  if (!record.is_object() || record.value("status", "") != "ok") return std::nullopt;
  if (!record.contains("args") || record["args"] != nlohmann::json(args)) return std::nullopt;
  JobResult r;
  r.summary = read_summary(job_dir);
  if (r.summary.is_null() || r.summary.value("outcome", "") == "interrupted") return std::nullopt;
  r.status = Status::ok;
  r.skipped = true;
  if (record.contains("exit_code") && record["exit_code"].is_number_integer()) {
    r.exit_code = record["exit_code"].get<int>();
  }
  if (record.contains("wall_s") && record["wall_s"].is_number()) {
    r.wall_s = record["wall_s"].get<double>();
  }
  return r;
}

const std::vector<std::string>& metric_columns() {
  static const std::vector<std::string> c = [] {
    std::vector<std::string> out;
    for (const Metric& m : metrics()) out.emplace_back(m.column);
    out.emplace_back("wall_s");
    return out;
  }();
  return c;
}

std::vector<std::string> jobs_csv_header(const Grid& grid, bool slurm_state) {
  std::vector<std::string> h = {"job", "scenario", "driver", "density", "seed"};
  h.insert(h.end(), grid.varied_keys.begin(), grid.varied_keys.end());
  h.emplace_back("status");
  h.emplace_back("exit_code");
  if (slurm_state) h.emplace_back("slurm_state");
  h.insert(h.end(), metric_columns().begin(), metric_columns().end());
  h.emplace_back("dir");
  return h;
}

std::string jobs_csv(const Grid& grid, const std::vector<JobResult>& results,
                     const std::vector<std::string>& dirs, bool slurm_state) {
  std::string out;
  const auto line = [&out](const std::vector<std::string>& fields) {
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (i > 0) out += ',';
      text::append_csv_field(out, fields[i]);
    }
    out += '\n';
  };
  line(jobs_csv_header(grid, slurm_state));
  for (std::size_t i = 0; i < grid.jobs.size(); ++i) {
    const Job& job = grid.jobs[i];
    const JobResult& r = results[i];
    std::vector<std::string> f = {job.name, job.scenario, job.driver, job.density, job.seed};
    f.insert(f.end(), job.varied.begin(), job.varied.end());
    f.emplace_back(to_string(r.status));
    f.push_back(r.exit_code ? std::to_string(*r.exit_code) : std::string());
    if (slurm_state) f.push_back(r.slurm_state);
    for (const Metric& m : metrics()) {
      std::string v;
      if (r.summary.is_object() && r.summary.contains(m.key)) {
        const nlohmann::json& top = r.summary[m.key];
        if (m.sub_key == nullptr) {
          v = cell(top);
        } else if (top.is_object() && top.contains(m.sub_key) &&
                   top.value("count", 1) != 0) {  // count 0: nothing planned (--driver sumo)
          v = cell(top[m.sub_key]);
        }
      }
      f.push_back(v);
    }
    f.push_back(r.wall_s >= 0.0 ? text::format_number(r.wall_s) : std::string());
    f.push_back(dirs[i]);
    line(f);
  }
  return out;
}

int Table::column(const std::string& name) const {
  const auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? -1 : static_cast<int>(it - header.begin());
}

Table parse_table(const std::string& csv_text) {
  Table t;
  std::vector<std::vector<std::string>> records = text::parse_csv(csv_text);
  if (records.empty()) return t;
  t.header = std::move(records.front());
  for (std::size_t i = 1; i < records.size(); ++i) {
    records[i].resize(t.header.size());
    t.rows.push_back(std::move(records[i]));
  }
  return t;
}

}  // namespace swarmdrive::sweep
