/// Helpers of the Bridge implementations that need no SUMO header (bridge_support.hpp).
#include "bridge_support.hpp"

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <filesystem>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/sumo/start_error.hpp"

namespace swarmdrive::sumo::detail {

void rethrow_as_simulation_error(std::string_view call, std::string_view id) {
  const auto context = [&] {
    std::string s = "sumo: ";
    s.append(call).append("(").append(id).append(")");
    return s;
  };
  try {
    throw;
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw SimulationError(context() + ": " + e.what());
  } catch (...) {
    throw SimulationError(context() + ": unknown exception");
  }
}

namespace {

std::string join_command_line(const std::vector<std::string>& cmd) {
  std::string s;
  for (const auto& a : cmd) {
    if (!s.empty()) {
      s += ' ';
    }
    s += a.find(' ') == std::string::npos ? a : "'" + a + "'";
  }
  return s;
}

struct FileOption {
  std::string_view short_name, long_name, what;
  bool list;
};

/// InputError unless every file of `value` (one, or a comma-separated list) exists.
void check_files(const FileOption& o, std::string_view value, const std::string& cmdline) {
  std::vector<std::string> files;
  if (o.list) {
    std::size_t start = 0;
    while (start <= value.size()) {
      const std::size_t end = std::min(value.find(',', start), value.size());
      if (end > start) {
        files.emplace_back(value.substr(start, end - start));
      }
      start = end + 1;
    }
  } else {
    files.emplace_back(value);
  }
  for (const auto& f : files) {
    std::error_code ec;
    if (!std::filesystem::exists(f, ec)) {
      throw InputError("sumo: " + std::string(o.what) + " (" + std::string(o.short_name) +
                       ") does not exist: " + f + " (command line: " + cmdline + ")");
    }
  }
}

void check_input_files(const std::vector<std::string>& args, const std::string& cmdline) {
  static constexpr FileOption kOptions[] = {
      {"-c", "--configuration-file", "configuration file", false},
      {"-n", "--net-file", "net file", false},
      {"-r", "--route-files", "route file", true},
      {"-a", "--additional-files", "additional file", true},
  };
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    for (const auto& o : kOptions) {
      if (a == o.short_name || a == o.long_name) {
        if (i + 1 >= args.size()) {
          throw InputError("sumo: option " + std::string(a) +
                           " needs a value (command line: " + cmdline + ")");
        }
        check_files(o, args[i + 1], cmdline);
      } else if (a.size() > o.long_name.size() && a.substr(0, o.long_name.size()) == o.long_name &&
                 a[o.long_name.size()] == '=') {
        check_files(o, a.substr(o.long_name.size() + 1), cmdline);
      }
    }
  }
}

}  // namespace

StartCommand start_command(const Bridge::Options& options) {
  StartCommand c;
  c.cmd.reserve(options.args.size() + 1);
  c.cmd.emplace_back(options.gui ? "sumo-gui" : "sumo");
  c.cmd.insert(c.cmd.end(), options.args.begin(), options.args.end());
  c.cmdline = join_command_line(c.cmd);
  check_input_files(options.args, c.cmdline);
  return c;
}

void rethrow_start_failure(const std::string& cmdline) {
  try {
    throw;
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw StartError(e.what(), cmdline);
  } catch (...) {
    throw StartError("unknown exception", cmdline);
  }
}

std::string sumo_error_lines(const std::string& text) {
  std::string out;
  bool in_error = false;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) {
      end = text.size();
    }
    std::string line = text.substr(start, end - start);
    start = end + 1;
    if (line.rfind("Error:", 0) == 0) {
      in_error = true;
    } else if (!(in_error && !line.empty() && line[0] == ' ')) {
      in_error = false;
      continue;
    }
    const auto first = line.find_first_not_of(' ');
    if (first == std::string::npos) {
      continue;
    }
    if (!out.empty()) {
      out += line[0] == ' ' ? " " : "; ";
    }
    out += line.substr(first);
  }
  return out;
}

std::string sumo_home_for_schemas() {
  if (const char* home = std::getenv("SUMO_HOME"); home != nullptr) {
    return home;
  }
  return std::filesystem::exists("/usr/share/sumo/data/xsd") ? "/usr/share/sumo" : "";
}

}  // namespace swarmdrive::sumo::detail
