// The Slurm executor: submit, wait, collect (slurm_executor.hpp).
#include "swarmdrive/sweep/slurm_executor.hpp"

#include <pthread.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/common/text.hpp"
#include "swarmdrive/sweep/command.hpp"
#include "swarmdrive/sweep/files.hpp"
#include "swarmdrive/sweep/progress.hpp"
#include "swarmdrive/sweep/runner.hpp"

namespace swarmdrive::sweep {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

constexpr double kCommandTimeoutS = 120.0;  ///< a Slurm command that hangs longer has failed
constexpr double kCancelWaitS = 60.0;       ///< after scancel, beyond kill_grace_s

/// The states `scontrol show job` knows; `gone`: the controller does not know the job (any
/// more). False if scontrol failed otherwise.
bool poll_scontrol(const std::string& job_id, TaskStates& states, bool& gone, std::string& why) {
  const std::vector<std::string> argv = {"scontrol", "show", "job", "-o", job_id};
  const CommandOutput r = run_command(argv, kCommandTimeoutS);
  gone = false;
  if (r.started && r.exit_code == 0) {
    states = parse_scontrol(r.out, job_id);
    return true;
  }
  if (r.started && r.err.find("Invalid job id") != std::string::npos) {
    gone = true;
    return true;
  }
  why = describe_failure(argv, r);
  return false;
}

/// "3 pending, 2 running, 3 ended" for the tasks 0..n-1 (unknown ones count as pending).
std::string counts(const TaskStates& states, std::size_t n) {
  std::size_t active = 0;
  std::size_t running = 0;
  std::size_t ended = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto it = states.find(i);
    if (it == states.end() || it->second.state == "PENDING") {
      ++active;
    } else if (is_active_state(it->second.state)) {
      ++running;
    } else {
      ++ended;
    }
  }
  return std::to_string(active) + " pending, " + std::to_string(running) + " running, " +
         std::to_string(ended) + "/" + std::to_string(n) + " ended";
}

bool all_ended(const TaskStates& states, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    const auto it = states.find(i);
    if (it == states.end() || is_active_state(it->second.state)) return false;
  }
  return true;
}

bool any_active(const TaskStates& states) {
  for (const auto& [i, s] : states) {
    if (is_active_state(s.state)) return true;
  }
  return false;
}

/// SIGINT, SIGTERM and SIGHUP blocked while waiting, taken with sigtimedwait.
class WaitSignals {
 public:
  WaitSignals() {
    sigemptyset(&set_);
    for (const int s : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&set_, s);
    pthread_sigmask(SIG_BLOCK, &set_, &old_);
  }
  ~WaitSignals() {
    timespec zero{0, 0};
    while (sigtimedwait(&set_, nullptr, &zero) > 0) {
    }
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }
  WaitSignals(const WaitSignals&) = delete;
  WaitSignals& operator=(const WaitSignals&) = delete;
  /// Sleeps up to `s` seconds; true if a signal came.
  bool sleep(double s) const {
    timespec t{static_cast<time_t>(s),
               static_cast<long>((s - static_cast<double>(static_cast<time_t>(s))) * 1e9)};
    return sigtimedwait(&set_, nullptr, &t) > 0;
  }

 private:
  sigset_t set_{};
  sigset_t old_{};
};

}  // namespace

Submission prepare_submission(const Grid& grid, const std::vector<JobResult>& state,
                              const SlurmSweep& sweep) {
  Submission s;
  s.tasks.sweep_file = sweep.sweep_file;
  s.tasks.out_dir = sweep.out_dir;
  s.tasks.executable = sweep.child_executable;
  s.tasks.timeout_s = sweep.timeout_s;
  s.tasks.kill_grace_s = sweep.kill_grace_s;
  for (std::size_t i = 0; i < grid.jobs.size(); ++i) {
    if (state[i].status != Status::ok) s.tasks.jobs.push_back(grid.jobs[i]);
  }
  const BatchScript b{sweep.sweep_name, sweep.out_dir, sweep.executable,
                      task_list_path(sweep.out_dir), s.tasks.jobs.size()};
  if (!s.tasks.jobs.empty()) s.script = batch_script(b, sweep.slurm);
  s.sbatch = sbatch_command(sweep.slurm, script_path(sweep.out_dir));
  return s;
}

std::string last_job_id(const std::string& out_dir) {
  std::ifstream in(job_id_path(out_dir));
  std::string id;
  std::getline(in, id);
  return std::string(text::trim(id));
}

std::string submit(const Submission& s, const SlurmSweep& sweep) {
  if (find_program("sbatch").empty()) {
    throw Error(
        "sbatch: not found on PATH (--backend slurm needs the Slurm client commands sbatch, "
        "scontrol and scancel; load them, e.g. 'module load slurm', or use --backend local)");
  }
  if (const std::string previous = last_job_id(sweep.out_dir); !previous.empty()) {
    TaskStates states;
    bool gone = false;
    std::string why;
    if (poll_scontrol(previous, states, gone, why) && !gone && any_active(states)) {
      throw InputError(sweep.out_dir + ": Slurm job " + previous +
                       " of this output folder is still active (wait for it, or scancel " +
                       previous + ")");
    }
  }
  std::error_code ec;
  fs::create_directories(slurm_dir(sweep.out_dir), ec);
  fs::create_directories(slurm_log_dir(sweep.out_dir), ec);
  if (ec) throw Error(slurm_log_dir(sweep.out_dir) + ": cannot create (" + ec.message() + ")");
  // A record always belongs to this submission's task: an old failed one must not stand for it.
  for (const Job& job : s.tasks.jobs) fs::remove(record_path(sweep.out_dir, job), ec);
  write_file_atomic(task_list_path(sweep.out_dir), task_list_json(s.tasks));
  write_file_atomic(script_path(sweep.out_dir), s.script);
  fs::remove(job_id_path(sweep.out_dir), ec);
  const CommandOutput r = run_command(s.sbatch, kCommandTimeoutS);
  // --parsable: "<id>" or "<id>;<cluster>"
  const std::string id(text::trim(std::string_view(r.out).substr(0, r.out.find_first_of(";\n"))));
  if (!r.started || r.exit_code != 0 || id.empty() ||
      id.find_first_not_of("0123456789") != std::string::npos) {
    throw Error("the sweep was not submitted: " + describe_failure(s.sbatch, r));
  }
  write_file_atomic(job_id_path(sweep.out_dir), id + '\n');
  return id;
}

TaskStates query_states(const std::string& job_id, std::string* source) {
  const CommandOutput a = run_command(
      {"sacct", "-j", job_id, "-P", "-n", "--format=JobID,State,ExitCode"}, kCommandTimeoutS);
  if (a.started && a.exit_code == 0) {
    TaskStates s = parse_sacct(a.out, job_id);
    if (!s.empty()) {
      if (source != nullptr) *source = "sacct";
      return s;
    }
  }
  TaskStates s;
  bool gone = false;
  std::string why;
  if (poll_scontrol(job_id, s, gone, why) && !gone && !s.empty()) {
    if (source != nullptr) *source = "scontrol";
    return s;
  }
  if (source != nullptr) source->clear();
  return {};
}

std::string states_path(const std::string& out_dir) {
  return (fs::path(slurm_dir(out_dir)) / "states.json").string();
}

void save_states(const std::string& out_dir, const std::string& job_id, const TaskStates& states) {
  nlohmann::json tasks = nlohmann::json::object();
  for (const auto& [i, st] : states) tasks[std::to_string(i)] = {st.state, st.exit_code};
  write_file_atomic(states_path(out_dir),
                    nlohmann::json({{"job_id", job_id}, {"tasks", tasks}}).dump(2) + '\n');
}

TaskStates saved_states(const std::string& out_dir, const std::string& job_id) {
  const nlohmann::json j = read_json_file(states_path(out_dir));
  TaskStates states;
  try {
    if (!j.is_object() || j.value("job_id", "") != job_id) return states;
    for (const auto& [key, v] : j.at("tasks").items()) {
      states[std::stoul(key)] = {v.at(0).get<std::string>(), v.at(1).get<std::string>()};
    }
  } catch (const std::exception&) {
    return {};
  }
  return states;
}

TaskStates current_states(const std::string& out_dir, const std::string& job_id,
                          std::string* source) {
  std::string from;
  TaskStates states = query_states(job_id, &from);
  if (!states.empty()) {
    save_states(out_dir, job_id, states);
  } else {
    states = saved_states(out_dir, job_id);
    from = states.empty() ? "" : "states.json";
  }
  if (source != nullptr) *source = from;
  return states;
}

namespace {

/// The first interrupt while waiting: scancel, and a line saying whether it worked.
void cancel_array(const std::string& job_id, std::ostream& progress) {
  const std::vector<std::string> argv = {"scancel", job_id};
  const CommandOutput r = run_command(argv, kCommandTimeoutS);
  progress << "sweep: interrupted: "
           << (r.started && r.exit_code == 0 ? "cancelled Slurm job " + job_id
                                             : describe_failure(argv, r))
           << " (again to stop waiting for its tasks)\n"
           << std::flush;
}

/// The states after the wait: sacct (accounting) is authoritative; scontrol's answer only adds
/// to the last poll's `states`.
void add_final_states(const std::string& job_id, TaskStates& states) {
  std::string source;
  const TaskStates final_states = query_states(job_id, &source);
  if (source == "sacct") {
    states = final_states;
  } else {
    for (const auto& [i, s] : final_states) states[i] = s;
  }
}

}  // namespace

WaitResult wait_for_array(const std::string& job_id, std::size_t n, const SlurmSweep& sweep,
                          std::ostream& progress,
                          const std::function<void(const TaskStates&)>& on_change) {
  WaitResult w;
  const WaitSignals signals;
  const Clock::time_point start = Clock::now();
  std::optional<Clock::time_point> cancelled;
  std::string last_line;
  std::string last_error;
  const auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  while (true) {
    TaskStates states;
    bool gone = false;
    std::string why;
    if (poll_scontrol(job_id, states, gone, why)) {
      last_error.clear();
      if (gone) break;  // ended longer than MinJobAge ago: w.states holds the last answer
      for (auto& [i, s] : states) w.states[i] = s;
      const std::string line = counts(w.states, n);
      if (line != last_line) {
        progress << "sweep: Slurm job " << job_id << ": " << line << ", "
                 << format_duration(elapsed()) << '\n'
                 << std::flush;
        last_line = line;
        if (on_change) on_change(w.states);
      }
      if (all_ended(w.states, n)) break;
    } else if (why != last_error) {
      progress << "sweep: " << why << " (retrying)\n" << std::flush;
      last_error = why;
    }
    if (cancelled && elapsed() > std::chrono::duration<double>(*cancelled - start).count() +
                                     sweep.kill_grace_s + kCancelWaitS) {
      break;
    }
    if (!cancelled && sweep.slurm.wait_timeout_s > 0.0 && elapsed() > sweep.slurm.wait_timeout_s) {
      progress << "sweep: stopped waiting after " << format_duration(sweep.slurm.wait_timeout_s)
               << "; Slurm job " << job_id << " goes on (collect later with --collect)\n";
      w.gave_up = true;
      return w;
    }
    if (signals.sleep(cancelled ? 1.0 : sweep.slurm.poll_s)) {
      if (cancelled) break;  // a second interrupt: stop waiting at once
      w.interrupted = true;
      cancelled = Clock::now();
      cancel_array(job_id, progress);
    }
  }
  add_final_states(job_id, w.states);
  return w;
}

std::vector<JobResult> collect_results(const Grid& grid, const std::string& out_dir,
                                       const TaskList* tasks, const TaskStates& states) {
  std::map<std::string, std::size_t> task_of;
  if (tasks != nullptr) {
    for (std::size_t i = 0; i < tasks->jobs.size(); ++i) task_of[tasks->jobs[i].name] = i;
  }
  std::vector<JobResult> results(grid.jobs.size());
  for (std::size_t i = 0; i < grid.jobs.size(); ++i) {
    const Job& job = grid.jobs[i];
    const std::string dir = job_dir(out_dir, job);
    results[i] = recorded_result(read_json_file(record_path(out_dir, job)), job.run_args(dir), dir);
    const auto t = task_of.find(job.name);
    if (t == task_of.end()) continue;
    const auto s = states.find(t->second);
    merge_task_state(results[i], s == states.end() ? nullptr : &s->second);
  }
  return results;
}

}  // namespace swarmdrive::sweep
