// One list of run-folder file names: scripts/run_files.py (the Python scripts' names) must hold
// exactly the names of include/swarmdrive/common/run_files.hpp, constant for constant.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "swarmdrive/common/run_files.hpp"

namespace {

namespace run_files = swarmdrive::run_files;

const std::string kPython = std::string(SWARMDRIVE_SOURCE_DIR) + "/scripts/run_files.py";

/// The module's text.
std::string python_text() {
  std::ifstream in(kPython);
  EXPECT_TRUE(in) << kPython << ": cannot read it";
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

/// NAME = "value" lines of the module.
std::map<std::string, std::string> python_constants() {
  std::map<std::string, std::string> c;
  std::istringstream in(python_text());
  const std::regex line(R"re(^([A-Z_]+) = "([^"]*)"\s*(#.*)?$)re");
  std::smatch m;
  for (std::string l; std::getline(in, l);) {
    if (std::regex_match(l, m, line)) c[m[1]] = m[2];
  }
  return c;
}

/// The names of the module's ALL tuple, in order.
std::vector<std::string> python_all() {
  const std::string text = python_text();
  const std::regex all(R"(\nALL = \(([^)]*)\))");
  std::smatch m;
  if (!std::regex_search(text, m, all)) return {};
  std::vector<std::string> names;
  const std::string list = m[1];
  const std::regex name(R"([A-Z_]+)");
  for (auto it = std::sregex_iterator(list.begin(), list.end(), name); it != std::sregex_iterator();
       ++it) {
    names.push_back(it->str());
  }
  return names;
}

/// Every C++ constant with the Python name it has in scripts/run_files.py.
const std::map<std::string, std::string>& cpp_constants() {
  static const std::map<std::string, std::string> c = {
      {"SUMMARY", run_files::kSummary},
      {"SUMMARY_TMP", run_files::kSummaryTmp},
      {"CYCLES", run_files::kCycles},
      {"TRIPINFO", run_files::kTripinfo},
      {"COLLISIONS", run_files::kCollisions},
      {"FCD", run_files::kFcd},
      {"SUMO_LOG", run_files::kSumoLog},
      {"SNAPSHOTS_DIR", run_files::kSnapshotsDir},
      {"NO_TELEPORT_TYPE", run_files::kNoTeleportType},
  };
  return c;
}

TEST(RunFiles, ThePythonModuleSpellsEveryNameAsTheHeaderDoes) {
  std::map<std::string, std::string> py = python_constants();
  ASSERT_FALSE(py.empty()) << kPython << ": no NAME = \"value\" line";
  EXPECT_EQ(py.erase("FCD_CHECK"), 1U) << "check_fcd.py's own output name is gone";
  EXPECT_EQ(py, cpp_constants()) << kPython << " and run_files.hpp list different names";
}

TEST(RunFiles, ThePythonListOfAllFilesIsTheHeadersInItsOrder) {
  const std::map<std::string, std::string> py = python_constants();
  std::vector<std::string> py_all;
  for (const std::string& name : python_all()) {
    ASSERT_EQ(py.count(name), 1U) << "ALL names " << name << ", which is not a constant";
    py_all.push_back(py.at(name));
  }
  const std::vector<std::string> cpp_all(run_files::kAll.begin(), run_files::kAll.end());
  EXPECT_EQ(py_all, cpp_all);
}

TEST(RunFiles, EveryHeaderConstantIsInTheTestsTable) {
  // kAll plus the snapshots folder is every constant of the header: a new one must be added to
  // cpp_constants() (and so to the Python module) for this test to pass.
  std::vector<std::string> header(run_files::kAll.begin(), run_files::kAll.end());
  header.emplace_back(run_files::kSnapshotsDir);
  std::vector<std::string> table;
  for (const auto& [name, value] : cpp_constants()) table.push_back(value);
  std::sort(header.begin(), header.end());
  std::sort(table.begin(), table.end());
  EXPECT_EQ(table, header);
}

}  // namespace
