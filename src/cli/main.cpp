// The swarmdrive command line (docs/cli.md): `swarmdrive plan SNAPSHOT.json [options]`.
// Exit codes: 0 ok, 2 invalid input (one-line message on stderr), 3 internal or simulation failure.
#include <algorithm>
#include <boost/program_options.hpp>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "run_command.hpp"
#include "swarmdrive/common/error.hpp"
#include "swarmdrive/common/exit_code.hpp"
#include "swarmdrive/common/version.hpp"
#include "swarmdrive/planner/plan_json.hpp"
#include "swarmdrive/planner/planner.hpp"
#include "swarmdrive/sim/options_binding.hpp"
#include "swarmdrive/sim/recorder.hpp"
#include "swarmdrive/world/snapshot_json.hpp"
#include "sweep_command.hpp"

namespace swarmdrive::cli {

using sim::add_planner_options;
using sim::load_planner_config;
using sim::parse_option_value;
using sim::to_input_error;
using sim::validate_options;

namespace {

namespace po = boost::program_options;

constexpr int kExitOk = to_int(ExitCode::kOk);
constexpr int kExitInput = to_int(ExitCode::kInvalidInput);  ///< usage, options, config, snapshot
constexpr int kExitInternal = to_int(ExitCode::kFailure);    ///< internal or simulation failure

constexpr const char* kUsage =
    "usage: swarmdrive --help | --version\n"
    "       swarmdrive plan SNAPSHOT.json [--planner.<key> VALUE ...] [--threads N] [--seed N]\n"
    "                       [--repeat N] [--out PLAN.json] [--swarms] [--config FILE.ini]\n"
    "       swarmdrive run SCENARIO.ini|FILE.sumocfg [options]   (swarmdrive run --help)\n"
    "       swarmdrive sweep SWEEP.ini [--jobs N] [--out DIR] [--timeout S] [--dry-run]\n"
    "                        [--report-only] [--backend local|slurm [--slurm.<key> VALUE ...]\n"
    "                        [--no-wait] [--collect]]   (swarmdrive sweep --help)\n";

constexpr const char* kCommands =
    "commands:\n"
    "  run     co-simulate a scenario with SUMO; writes cycles.csv and summary.json to the run\n"
    "          folder (docs/outputs.md); exit 0 completed, 1 safety violation, 3 failure\n"
    "  sweep   run scenarios x densities x seeds x drivers x key values as run processes;\n"
    "          writes jobs.csv and report.md (docs/sweeps.md); exit 0 every job ran, 3 not\n"
    "  plan    plan one cycle for a snapshot (docs/snapshot.md); prints\n"
    "          {\"plan\", \"timing_ms\", \"threads\", \"seed\"} as one JSON line on stdout\n"
    "\n"
    "exit codes: 0 ok, 2 invalid input, 3 internal or simulation failure (docs/cli.md)\n";

/// Boost's unix style without abbreviations: "--planner.part" must not mean planner.particles.
constexpr int kStyle = po::command_line_style::unix_style ^ po::command_line_style::allow_guessing;

/// The options of `plan` (not the planner keys); `out`, `config`, `threads` and `seed` count
/// only if given (variables_map::count).
struct PlanArgs {
  std::vector<std::string> snapshot;  ///< positional arguments; exactly one is expected
  std::string out;
  std::string config;
  std::string threads;
  std::string seed;
  std::string repeat = "1";
  bool swarms = false;
  bool help = false;
};

po::options_description plan_description(PlanArgs& a) {
  po::options_description d("plan options", 110, 60);
  auto add = d.add_options();
  add("help,h", po::bool_switch(&a.help), "show this help");
  add("out", po::value(&a.out)->value_name("PLAN.json"), "also write the JSON output to this file");
  add("threads", po::value(&a.threads)->value_name("N"),
      "evaluation threads (shorthand for --planner.threads)");
  add("seed", po::value(&a.seed)->value_name("N"), "PSO seed (shorthand for --planner.seed)");
  add("repeat", po::value(&a.repeat)->value_name("N")->default_value("1"),
      "plan N times, each with a fresh planner (cold start); timing_ms summarises them");
  add("swarms", po::bool_switch(&a.swarms),
      "include every particle's poses (initial_swarm, final_swarm) in the plan");
  add("config", po::value(&a.config)->value_name("FILE.ini"),
      "read planner keys from the file's [planner] section (other sections are ignored); "
      "command-line keys take precedence");
  return d;
}

/// The planner keys, bound to `options` (which must outlive the parse).
po::options_description planner_description(planner::Options& options) {
  po::options_description d("planner options (also [planner] keys of config files: particles = 60)",
                            110, 60);
  add_planner_options(d, options);
  return d;
}

/// --config's value, found before the real parse (its keys become the defaults).
std::optional<std::string> find_config(const std::vector<std::string>& args) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--config" && i + 1 < args.size()) return args[i + 1];
    if (args[i].rfind("--config=", 0) == 0) return args[i].substr(9);
  }
  return std::nullopt;
}

void print_help(std::ostream& os, const po::options_description& plan,
                const po::options_description& planner_keys) {
  os << kUsage << '\n' << kCommands << '\n' << plan << '\n' << planner_keys;
}

nlohmann::json timing_json(std::vector<double> ms) {
  std::sort(ms.begin(), ms.end());
  double sum = 0.0;
  for (const double v : ms) sum += v;
  return {{"mean", sum / static_cast<double>(ms.size())},
          {"p50", sim::percentile(ms, 50.0)},
          {"p99", sim::percentile(ms, 99.0)},
          {"max", ms.back()},
          {"repeats", ms.size()}};
}

/// --threads, --seed (each instead of its planner.* key) into `options`, validated; returns
/// --repeat.
int apply_plan_args(const PlanArgs& a, const po::variables_map& vm, planner::Options& options) {
  if (vm.count("threads") != 0) {
    if (!vm["planner.threads"].defaulted()) {
      throw InputError("--threads: give either --threads or --planner.threads");
    }
    options.threads = parse_option_value<int>("--threads", a.threads);
  }
  if (vm.count("seed") != 0) {
    if (!vm["planner.seed"].defaulted()) {
      throw InputError("--seed: give either --seed or --planner.seed");
    }
    options.pso.seed = parse_option_value<std::uint64_t>("--seed", a.seed);
  }
  const int repeat = parse_option_value<int>("--repeat", a.repeat);
  if (repeat < 1) throw InputError("--repeat: expected an integer >= 1, got '" + a.repeat + "'");
  validate_options(options);
  return repeat;
}

/// Plans `snapshot` `repeat` times with a fresh planner each time (cold start, independent
/// repeats); returns the first plan, each planning's wall time in `times_ms` (ms).
planner::Plan plan_repeatedly(const world::Snapshot& snapshot, const planner::Options& options,
                              bool swarms, int repeat, std::vector<double>& times_ms) {
  std::optional<planner::Plan> first;
  for (int r = 0; r < repeat; ++r) {
    planner::Planner planner(options);
    const auto t0 = std::chrono::steady_clock::now();
    planner::Plan cycle = planner.plan(snapshot, swarms);
    const auto t1 = std::chrono::steady_clock::now();
    times_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    if (!first) first = std::move(cycle);
  }
  return std::move(*first);
}

int run_plan(const std::vector<std::string>& args) {
  planner::Options options;
  if (const auto config = find_config(args)) {
    options = load_planner_config(*config, options, /*other_sections_allowed=*/true);
  }

  PlanArgs a;
  po::options_description plan = plan_description(a);
  const po::options_description planner_keys = planner_description(options);
  po::options_description hidden;
  hidden.add_options()("snapshot", po::value<std::vector<std::string>>(&a.snapshot));
  po::options_description all;
  all.add(plan).add(planner_keys).add(hidden);
  po::positional_options_description positional;
  positional.add("snapshot", -1);

  po::variables_map vm;
  po::store(po::command_line_parser(args).options(all).positional(positional).style(kStyle).run(),
            vm);
  po::notify(vm);
  if (a.help) {
    print_help(std::cout, plan, planner_keys);
    return kExitOk;
  }
  if (a.snapshot.empty()) throw InputError("plan: expected a snapshot file (SNAPSHOT.json)");
  if (a.snapshot.size() > 1) {
    throw InputError(a.snapshot[1] + ": unexpected argument (plan takes one SNAPSHOT.json)");
  }
  const int repeat = apply_plan_args(a, vm, options);

  // Open the output first: a bad --out path fails before the (possibly long) planning.
  const bool write_out = vm.count("out") != 0;
  std::ofstream out_file;
  if (write_out) {
    out_file.open(a.out, std::ios::binary | std::ios::trunc);
    if (!out_file) {
      throw InputError(a.out + ": cannot open for writing (" + std::strerror(errno) + ")");
    }
  }

  const world::Snapshot snapshot = world::load_snapshot(a.snapshot.front());
  std::vector<double> times_ms;
  const planner::Plan first = plan_repeatedly(snapshot, options, a.swarms, repeat, times_ms);

  const nlohmann::json result = {
      {"plan", planner::plan_to_json(first, a.swarms)},
      {"timing_ms", timing_json(times_ms)},
      {"threads", options.threads},
      {"seed", options.pso.seed},
  };
  const std::string text = result.dump() + '\n';
  std::cout << text << std::flush;
  if (write_out) {
    out_file << text;
    out_file.close();
    if (!out_file) throw Error(a.out + ": cannot write file");
  }
  return kExitOk;
}

int run(const std::vector<std::string>& args) {
  if (args.empty()) {
    std::cerr << kUsage;
    throw InputError("expected a command (plan) or --help");
  }
  const std::string& command = args.front();
  if (command == "--help" || command == "-h" || command == "help") {
    PlanArgs a;
    planner::Options defaults;
    print_help(std::cout, plan_description(a), planner_description(defaults));
    return kExitOk;
  }
  if (command == "--version") {
    std::cout << "swarmdrive " << swarmdrive::kVersion << '\n';
    return kExitOk;
  }
  if (command == "plan") return run_plan({args.begin() + 1, args.end()});
  if (command == "run") return run_scenario_command({args.begin() + 1, args.end()});
  if (command == "sweep") return sweep_command({args.begin() + 1, args.end()});
  if (command.rfind('-', 0) == 0) throw InputError(command + ": unknown option");
  throw InputError(command + ": unknown command (expected run, sweep or plan)");
}

void print_error(const std::string& message) {
  std::cerr << "swarmdrive: error: " << message << '\n';
}

}  // namespace
}  // namespace swarmdrive::cli

int main(int argc, char** argv) {
  namespace cli = swarmdrive::cli;
  try {
    return cli::run(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const swarmdrive::InputError& e) {
    cli::print_error(e.what());
    return cli::kExitInput;
  } catch (const boost::program_options::error& e) {
    cli::print_error(cli::to_input_error(e, "").what());
    return cli::kExitInput;
  } catch (const swarmdrive::Error& e) {
    cli::print_error(e.what());
    return cli::kExitInternal;
  } catch (const std::exception& e) {
    cli::print_error(std::string("internal error: ") + e.what());
    return cli::kExitInternal;
  }
}
