// The Slurm backend's options, shell words and batch script (slurm.hpp).
#include "swarmdrive/sweep/slurm.hpp"

#include <algorithm>
#include <filesystem>
#include <regex>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/common/text.hpp"

namespace swarmdrive::sweep {
namespace fs = std::filesystem;

const std::vector<std::string>& slurm_option_names() {
  static const std::vector<std::string> n = {"partition", "time", "max-parallel", "extra",
                                             "setup",     "poll", "wait-timeout"};
  return n;
}

bool valid_slurm_time(const std::string& text) {
  static const std::regex re(R"(\d+(:\d+){0,2}|\d+-\d+(:\d+){0,2}|UNLIMITED|INFINITE)");
  return std::regex_match(text, re);
}

void set_slurm_option(SlurmOptions& o, const std::string& key_in, const std::string& value,
                      const std::string& what) {
  std::string key = key_in;
  std::replace(key.begin(), key.end(), '_', '-');
  const std::string v(text::trim(value));
  const auto bad = [&](const std::string& expected) {
    return InputError(what + ": expected " + expected + ", got '" + value + "'");
  };
  if (key == "partition") {
    if (v.empty() || v.find_first_of(" \t\n'\"") != std::string::npos) {
      throw bad("a partition name");
    }
    o.partition = v;
  } else if (key == "time") {
    if (!valid_slurm_time(v)) {
      throw bad("a Slurm time limit (M, M:S, H:M:S, D-H, D-H:M, D-H:M:S or UNLIMITED)");
    }
    o.time = v;
  } else if (key == "max-parallel") {
    const std::optional<double> n = text::parse_number<double>(v);
    if (!n || *n < 1.0 || *n != static_cast<double>(static_cast<long>(*n)) || *n > 1e6) {
      throw bad("an integer >= 1");
    }
    o.max_parallel = static_cast<int>(*n);
  } else if (key == "extra") {
    o.extra = split_shell_words(v, what);
  } else if (key == "setup") {
    if (v.empty() || v.find('\n') != std::string::npos) throw bad("one non-empty shell line");
    o.setup.push_back(v);
  } else if (key == "poll" || key == "wait-timeout") {
    const std::optional<double> s = text::parse_number<double>(v);
    const bool zero_ok = key == "wait-timeout";
    if (!s || *s < 0.0 || (!zero_ok && *s == 0.0)) {
      throw bad(zero_ok ? "seconds >= 0 (0: none)" : "seconds > 0");
    }
    (zero_ok ? o.wait_timeout_s : o.poll_s) = *s;
  } else {
    std::string names;
    for (const std::string& n : slurm_option_names()) names += (names.empty() ? "" : ", ") + n;
    throw InputError(what + ": unknown Slurm option (expected " + names + ")");
  }
}

std::vector<std::string> split_shell_words(const std::string& text, const std::string& what) {
  std::vector<std::string> words;
  std::string word;
  bool in_word = false;
  char quote = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (quote == '\'') {
      if (ch == '\'') {
        quote = 0;
      } else {
        word += ch;
      }
    } else if (quote == '"') {
      if (ch == '"') {
        quote = 0;
      } else if (ch == '\\' && i + 1 < text.size() &&
                 std::string("\"\\$`").find(text[i + 1]) != std::string::npos) {
        word += text[++i];
      } else {
        word += ch;
      }
    } else if (ch == ' ' || ch == '\t' || ch == '\n') {
      if (in_word) words.push_back(word);
      word.clear();
      in_word = false;
    } else {
      in_word = true;
      if (ch == '\'' || ch == '"') {
        quote = ch;
      } else if (ch == '\\' && i + 1 < text.size()) {
        word += text[++i];
      } else {
        word += ch;
      }
    }
  }
  if (quote != 0) {
    throw InputError(what + ": unclosed " + (quote == '\'' ? "single" : "double") + " quote in '" +
                     text + "'");
  }
  if (in_word) words.push_back(word);
  return words;
}

std::string shell_quote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                        "0123456789_-+=./,:@%") == std::string::npos) {
    return s;
  }
  std::string q = "'";
  for (const char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

std::string batch_script(const BatchScript& b, const SlurmOptions& o) {
  std::string s = "#!/bin/bash\n";
  s += "# swarmdrive sweep " + b.sweep_name + ": " + std::to_string(b.tasks) +
       " jobs as one Slurm job array; task i runs job i of " + b.task_list + " (docs/sweeps.md)\n";
  const std::string name = "swarmdrive-" + b.sweep_name;
  s += "#SBATCH --job-name=" + shell_quote(name) + "\n";
  s += "#SBATCH --array=0-" + std::to_string(b.tasks - 1) +
       (o.max_parallel > 0 ? "%" + std::to_string(o.max_parallel) : std::string()) + "\n";
  s += "#SBATCH --ntasks=1\n";
  s += "#SBATCH --output=" + shell_quote(slurm_log_dir(b.out_dir) + "/%A_%a.out") + "\n";
  s += "#SBATCH --chdir=" + shell_quote(b.out_dir) + "\n";
  if (!o.partition.empty()) s += "#SBATCH --partition=" + o.partition + "\n";
  if (!o.time.empty()) s += "#SBATCH --time=" + o.time + "\n";
  for (const std::string& line : o.setup) s += line + "\n";
  s += "exec " + shell_quote(b.executable) + " sweep --slurm-task " + shell_quote(b.task_list) +
       " --task-index \"$SLURM_ARRAY_TASK_ID\"\n";
  return s;
}

std::vector<std::string> sbatch_command(const SlurmOptions& o, const std::string& script) {
  std::vector<std::string> argv = {"sbatch", "--parsable"};
  argv.insert(argv.end(), o.extra.begin(), o.extra.end());
  argv.push_back(script);
  return argv;
}

std::string slurm_dir(const std::string& out) {
  return (fs::path(out) / "slurm").string();
}
std::string task_list_path(const std::string& out) {
  return (fs::path(out) / "slurm" / "tasks.json").string();
}
std::string script_path(const std::string& out) {
  return (fs::path(out) / "slurm" / "sweep.sbatch").string();
}
std::string job_id_path(const std::string& out) {
  return (fs::path(out) / "slurm" / "job_id").string();
}
std::string slurm_log_dir(const std::string& out) {
  return (fs::path(out) / "logs" / "slurm").string();
}

}  // namespace swarmdrive::sweep
