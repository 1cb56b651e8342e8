// Slurm task states and how they combine with the job records (slurm_state.hpp).
#include "swarmdrive/sweep/slurm_state.hpp"

#include <set>
#include <sstream>

#include "swarmdrive/common/text.hpp"

namespace swarmdrive::sweep {

namespace {

bool parse_index(const std::string& s, std::size_t& out) {
  if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos) {
    return false;
  }
  out = std::stoul(s);
  return true;
}

/// The value of "Key=" in a `scontrol -o` line ("" if absent).
std::string field(const std::string& line, const std::string& key) {
  std::size_t pos = 0;
  while ((pos = line.find(key + "=", pos)) != std::string::npos) {
    if (pos == 0 || line[pos - 1] == ' ') {
      const std::size_t begin = pos + key.size() + 1;
      return line.substr(begin, line.find(' ', begin) - begin);
    }
    pos += key.size();
  }
  return {};
}

std::string first_word(const std::string& s) {
  const std::string t(text::trim(s));
  return t.substr(0, t.find(' '));
}

}  // namespace

bool expand_task_ids(const std::string& text_in, std::vector<std::size_t>& out) {
  std::string text = text_in;
  if (!text.empty() && text.front() == '[' && text.back() == ']') {
    text = text.substr(1, text.size() - 2);
  }
  text = text.substr(0, text.find('%'));
  if (text.empty()) return false;
  std::vector<std::size_t> ids;
  for (const std::string& part : text::split(text, ',')) {
    const std::size_t dash = part.find('-');
    std::size_t a = 0;
    std::size_t b = 0;
    if (dash == std::string::npos) {
      if (!parse_index(part, a)) return false;
      b = a;
    } else if (!parse_index(part.substr(0, dash), a) || !parse_index(part.substr(dash + 1), b) ||
               b < a || b - a > 1000000) {
      return false;
    }
    for (std::size_t i = a; i <= b; ++i) ids.push_back(i);
  }
  out.insert(out.end(), ids.begin(), ids.end());
  return true;
}

TaskStates parse_sacct(const std::string& text, const std::string& job_id) {
  TaskStates states;
  std::istringstream in(text);
  std::string line;
  const std::string prefix = job_id + "_";
  while (std::getline(in, line)) {
    const std::vector<std::string> f = text::split(line, '|');
    if (f.size() < 2 || f[0].rfind(prefix, 0) != 0) continue;
    const std::string task = f[0].substr(prefix.size());
    if (task.find('.') != std::string::npos) continue;  // a step: ID_i.batch, ID_i.extern
    std::vector<std::size_t> ids;
    if (!expand_task_ids(task, ids)) continue;
    for (const std::size_t i : ids) {
      states[i] = {first_word(f[1]), f.size() > 2 ? f[2] : std::string()};
    }
  }
  return states;
}

TaskStates parse_scontrol(const std::string& text, const std::string& job_id) {
  TaskStates states;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (field(line, "ArrayJobId") != job_id) continue;
    std::vector<std::size_t> ids;
    if (!expand_task_ids(field(line, "ArrayTaskId"), ids)) continue;
    const TaskState s{field(line, "JobState"), field(line, "ExitCode")};
    if (s.state.empty()) continue;
    for (const std::size_t i : ids) states[i] = s;
  }
  return states;
}

bool is_active_state(const std::string& state) {
  static const std::set<std::string> ended = {
      "COMPLETED", "FAILED",   "TIMEOUT",   "CANCELLED", "NODE_FAIL",   "OUT_OF_MEMORY",
      "BOOT_FAIL", "DEADLINE", "PREEMPTED", "REVOKED",   "SPECIAL_EXIT"};
  return ended.count(state) == 0;
}

JobResult recorded_result(const nlohmann::json& record, const std::vector<std::string>& args,
                          const std::string& job_dir) {
  if (auto ok = resumable_result(record, args, job_dir)) {
    ok->skipped = false;
    return *ok;
  }
  JobResult r;
  if (!record.is_object() || !record.contains("args") || record["args"] != nlohmann::json(args)) {
    return r;
  }
  const std::optional<Status> st = status_from_string(record.value("status", ""));
  // "running", or "ok" without a complete summary (the folder was removed): not ended.
  r.status = st && *st != Status::ok ? *st : Status::pending;
  if (record.contains("exit_code") && record["exit_code"].is_number_integer()) {
    r.exit_code = record["exit_code"].get<int>();
  }
  if (record.contains("wall_s") && record["wall_s"].is_number()) {
    r.wall_s = record["wall_s"].get<double>();
  }
  return r;
}

void merge_task_state(JobResult& r, const TaskState* s) {
  if (s == nullptr) return;
  r.slurm_state = s->state;
  if (r.status == Status::ok) return;
  if (s->state == "TIMEOUT" || s->state == "DEADLINE") {
    r.status = Status::timeout;
  } else if (s->state == "CANCELLED" || s->state == "PREEMPTED") {
    r.status = Status::interrupted;
  } else if (is_active_state(s->state)) {
    // still with Slurm: pending unless its record already ended (COMPLETING)
  } else if (r.status == Status::pending) {
    r.status = Status::failed;  // ended without recording an end: killed, or never started
  }
}

}  // namespace swarmdrive::sweep
