// sim::Recorder: cycles.csv and summary.json (columns and fields: docs/outputs.md).
#include "swarmdrive/sim/recorder.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <system_error>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/common/run_files.hpp"
#include "swarmdrive/common/text.hpp"
#include "swarmdrive/planner/cost_terms.hpp"

namespace swarmdrive::sim {
namespace fs = std::filesystem;

namespace {

using text::append_number;  // shortest round-trip text; "nan", "inf", "-inf" when not finite

using text::append_csv_field;  // RFC 4180: quoted only with a comma, quote or line break

template <class T>
nlohmann::json or_null(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json destination_json(const DestinationReport& d) {
  return {{"rule", d.rule},
          {"edge", d.edge},
          {"arrival_pos_m", or_null(d.arrival_pos_m)},
          {"arrival_lane", or_null(d.arrival_lane)},
          {"arrival_speed_mps", or_null(d.arrival_speed_mps)},
          {"tolerance_m", d.tolerance_m}};
}

nlohmann::json stuck_json(const std::optional<StuckReport>& s) {
  if (!s) return nullptr;
  return {{"since_s", s->since_s},
          {"time_s", s->time_s},
          {"x_m", s->x_m},
          {"y_m", s->y_m},
          {"edge", s->edge},
          {"lane", s->lane},
          {"cause", stuck_cause_name(s->cause)},
          {"vehicle", s->vehicle.empty() ? nlohmann::json(nullptr) : nlohmann::json(s->vehicle)},
          {"stop_line", s->stop_line}};
}

double mean(const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  double sum = 0.0;
  for (const double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

}  // namespace

std::vector<std::string> cycle_columns() {
  std::vector<std::string> cols = {"time_s",    "x_m",        "y_m",       "yaw_rad",
                                   "speed_mps", "accel_mps2", "jerk_mps3", "yaw_rate_radps"};
  for (const char* name : planner::kCostTermNames) cols.push_back(std::string("cost_") + name);
  for (const char* c :
       {"total_cost", "valid_initial", "valid_final", "valid_personal_best", "iterations",
        "stop_reason", "plan_ms", "min_clearance_m", "fallback", "stop_line", "obstacles"}) {
    cols.emplace_back(c);
  }
  return cols;
}

Recorder::Recorder(const std::string& dir) : dir_(dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    throw InputError(dir + ": cannot create the output directory (" + ec.message() + ")");
  }
  if (!fs::is_directory(dir, ec)) throw InputError(dir + ": not a directory");
  csv_path_ = (fs::path(dir) / run_files::kCycles).string();
  csv_.open(csv_path_, std::ios::out | std::ios::trunc | std::ios::binary);
  if (!csv_) {
    throw InputError(csv_path_ + ": cannot open for writing (" + std::strerror(errno) + ")");
  }
  std::string header;
  for (const std::string& c : cycle_columns()) header += (header.empty() ? "" : ",") + c;
  csv_ << header << '\n' << std::flush;
  if (!csv_) throw InputError(csv_path_ + ": cannot write");
}

void Recorder::record(const CycleRecord& row) {
  std::string line;
  line.reserve(256);
  const auto num = [&line](double v) {
    append_number(line, v);
    line += ',';
  };
  const auto integer = [&line](long v) {
    line += std::to_string(v);
    line += ',';
  };
  num(row.time_s);
  num(row.x);
  num(row.y);
  num(row.yaw_rad);
  num(row.speed_mps);
  num(row.accel_mps2);
  num(row.jerk_mps3);
  num(row.yaw_rate_radps);
  if (const planner::Plan* p = row.plan) {
    for (const double c : p->weighted_costs) num(c);
    num(p->total_cost);
    integer(p->valid_initial);
    integer(p->valid_final);
    integer(p->valid_personal_best);
    integer(p->iterations);
    line += planner::to_string(p->stop_reason);
    line += ',';
    num(p->wall_ms);
  } else {
    // No plan this cycle: the plan columns stay empty (cost terms, total, 4 counts, the stop
    // reason, plan_ms).
    line.append(planner::kNumCostTerms + 7, ',');
  }
  num(row.min_clearance_m);
  if (row.plan != nullptr) {
    line += row.plan->status == planner::PlanStatus::kFallback ? '1' : '0';
  }
  line += ',';
  append_csv_field(line, row.stop_line);
  line += ',';
  line += std::to_string(row.obstacles);
  line += '\n';
  csv_ << line << std::flush;
  if (!csv_) throw SimulationError(csv_path_ + ": write failed");
}

void Recorder::write_summary(const Summary& s) const {
  nlohmann::json j;
  j["scenario"] = s.scenario;
  j["seed"] = s.seed;
  j["driver"] = s.driver;
  j["outcome"] = outcome_name(s.outcome);
  j["goal_reached"] = s.goal_reached;
  j["travel_time_s"] = or_null(s.travel_time_s);
  j["arrival_speed_mps"] = or_null(s.arrival_speed_mps);
  j["destination"] = destination_json(s.destination);
  j["stuck"] = stuck_json(s.stuck);
  j["sim_time_s"] = s.sim_time_s;
  j["distance_m"] = s.distance_m;
  j["mean_speed_mps"] = s.mean_speed_mps;
  j["collisions"] = s.collisions;
  j["min_clearance_m"] = s.min_clearance_m;  // NaN: null
  nlohmann::json events = nlohmann::json::array();
  for (const SafetyEvent& e : s.events) {
    events.push_back({{"kind", outcome_name(e.kind)},
                      {"other", e.other_id},
                      {"start_s", e.time_s},
                      {"end_s", e.end_time_s},
                      {"max_overlap_m2", e.max_overlap_m2}});
  }
  j["events"] = events;
  j["max_abs_accel_mps2"] = s.max_abs_accel_mps2;
  j["rms_jerk_mps3"] = s.rms_jerk_mps3;
  std::vector<double> ms;
  std::copy_if(s.plan_ms.begin(), s.plan_ms.end(), std::back_inserter(ms),
               [](double v) { return !std::isnan(v); });
  j["plan_ms"] = {{"mean", mean(ms)},
                  {"p50", percentile(ms, 50.0)},
                  {"p95", percentile(ms, 95.0)},
                  {"p99", percentile(ms, 99.0)},
                  {"max", ms.empty() ? 0.0 : *std::max_element(ms.begin(), ms.end())},
                  {"count", ms.size()}};
  j["cycles"] = s.cycles;
  j["fallback_cycles"] = s.fallback_cycles;
  j["budget_exceeded_cycles"] = s.budget_exceeded_cycles;
  j["off_network_cycles"] = s.off_network_cycles;
  j["wall_s"] = s.wall_s;
  nlohmann::json timing = nlohmann::json::object();
  for (std::size_t p = 0; p < kNumPhases; ++p) {
    timing[phase_name(static_cast<Phase>(p))] = s.timing_s[p];
  }
  j["timing_s"] = timing;
  // nlohmann writes a non-finite number as null, so does an unknown factor (wall_s <= 0).
  j["real_time_factor"] =
      s.wall_s > 0.0 ? nlohmann::json(s.sim_time_s / s.wall_s) : nlohmann::json(nullptr);
  j["swarmdrive_version"] = s.swarmdrive_version;
  j["sumo_version"] = s.sumo_version;
  j["message"] = s.message;
  j["notices"] = s.notices;

  const fs::path final_path = fs::path(dir_) / run_files::kSummary;
  const fs::path tmp_path = fs::path(dir_) / run_files::kSummaryTmp;
  {
    std::ofstream out(tmp_path, std::ios::out | std::ios::trunc | std::ios::binary);
    if (!out) {
      throw SimulationError(tmp_path.string() + ": cannot open for writing (" +
                            std::strerror(errno) + ")");
    }
    out << j.dump(2) << '\n';
    out.close();
    if (!out) throw SimulationError(tmp_path.string() + ": write failed");
  }
  std::error_code ec;
  fs::rename(tmp_path, final_path, ec);
  if (ec) {
    throw SimulationError(final_path.string() + ": cannot rename " + tmp_path.string() + " (" +
                          ec.message() + ")");
  }
}

double percentile(std::vector<double> values, double p) {
  if (!(p >= 0.0 && p <= 100.0)) {
    throw std::invalid_argument("percentile: p must be in [0, 100], got " + std::to_string(p));
  }
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return std::isnan(v); }),
               values.end());
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double rank = p / 100.0 * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(rank));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  const double frac = rank - static_cast<double>(lo);
  // frac == 0 returns the rank's value exactly (no 0 · inf = nan for infinite neighbours).
  return frac == 0.0 ? values[lo] : values[lo] + frac * (values[hi] - values[lo]);
}

}  // namespace swarmdrive::sim
