// Inputs that crashed the snapshot reader (world::load_snapshot), kept in
// tests/fuzz/regressions/snapshot_json/ (the fuzz target tests/fuzz/fuzz_snapshot_json.cpp runs
// them too): each must now give a clear one-line InputError naming the file and the place.
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/world/snapshot_json.hpp"

namespace swarmdrive::world {
namespace {

namespace fs = std::filesystem;

struct Regression {
  const char* file;                ///< in tests/fuzz/regressions/snapshot_json/
  std::vector<std::string> parts;  ///< every one must be in the message
};

class SnapshotFuzzRegression : public ::testing::TestWithParam<Regression> {};

TEST_P(SnapshotFuzzRegression, GivesAClearError) {
  const Regression& r = GetParam();
  const std::string path =
      (fs::path(SWARMDRIVE_SOURCE_DIR) / "tests/fuzz/regressions/snapshot_json" / r.file).string();
  ASSERT_TRUE(fs::is_regular_file(path)) << path;
  try {
    (void)load_snapshot(path);
    FAIL() << r.file << " loaded without an error";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(path + ": ", 0), 0U) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    for (const std::string& p : r.parts) {
      EXPECT_NE(message.find(p), std::string::npos) << p << " / " << message;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Inputs, SnapshotFuzzRegression,
    ::testing::Values(
        // {"schema": [[[...100000 levels...]]]}: the error message dump()ed the value, recursing
        // once per level, and overflowed the stack (segfault of `swarmdrive plan`).
        Regression{"deep_schema.json", {"/schema/0/0/0", "nested deeper than 32 levels"}},
        // 41 levels below /ego: rejected by the depth limit before the schema walk.
        Regression{"nested_41_levels.json", {"/ego/0/0", "nested deeper than 32 levels"}}),
    [](const auto& p) {
      std::string name = p.param.file;
      for (char& ch : name) {
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      }
      return name;
    });

// snapshot_from_json on an in-memory document: a structured schema value is named by its type
// (no dump() of it), a scalar one is shown.
TEST(SnapshotFuzzRegression, StructuredSchemaIsNamedByItsType) {
  nlohmann::json deep = nlohmann::json::array();
  for (int k = 0; k < 100000; ++k) deep = nlohmann::json::array({std::move(deep)});
  const nlohmann::json doc = {{"schema", std::move(deep)}};
  try {
    (void)snapshot_from_json(doc);
    FAIL() << "loaded";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "snapshot: /schema: expected \"swarmdrive.snapshot/1\", got array");
  }
}

}  // namespace
}  // namespace swarmdrive::world
