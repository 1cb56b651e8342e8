// swarmdrive::InputError carries source, key and message as fields; what() is composed from them
// (so code that names an input differently changes fields, never parses message text).
#include <gtest/gtest.h>

#include <string>

#include "swarmdrive/common/error.hpp"

namespace {

using swarmdrive::InputError;

TEST(CommonInputError, WhatIsSourceKeyMessageEachLeftOutWhenEmpty) {
  const InputError full("a.ini", "sim.duration", "must be > 0 s, got -1");
  EXPECT_STREQ(full.what(), "a.ini: sim.duration: must be > 0 s, got -1");
  EXPECT_EQ(full.source(), "a.ini");
  EXPECT_EQ(full.key(), "sim.duration");
  EXPECT_EQ(full.message(), "must be > 0 s, got -1");
  EXPECT_STREQ(InputError("", "planner.dt", "expected a number").what(),
               "planner.dt: expected a number");
  EXPECT_STREQ(InputError("command line", "", "unknown key 'x'").what(),
               "command line: unknown key 'x'");
  EXPECT_STREQ(InputError("", "", "plain").what(), "plain");
}

TEST(CommonInputError, MessageOnlyFormHasNoSourceOrKey) {
  const InputError e("f.json: field 'x': expected a number");
  EXPECT_STREQ(e.what(), "f.json: field 'x': expected a number");
  EXPECT_TRUE(e.source().empty());
  EXPECT_TRUE(e.key().empty());
  EXPECT_EQ(e.message(), e.what());
}

TEST(CommonInputError, WithSourceNamesWhereTheInputCameFrom) {
  const InputError keyed("", "planner.particles", "expected an integer, got 'x'");
  const InputError from_file = keyed.with_source("s.ini");
  EXPECT_STREQ(from_file.what(), "s.ini: planner.particles: expected an integer, got 'x'");
  EXPECT_EQ(from_file.source(), "s.ini");
  EXPECT_EQ(from_file.key(), "planner.particles");
  EXPECT_EQ(from_file.message(), "expected an integer, got 'x'");
  // An error that already has a source keeps it in its text.
  const InputError twice = from_file.with_source("sweep.ini");
  EXPECT_STREQ(twice.what(), "sweep.ini: s.ini: planner.particles: expected an integer, got 'x'");
  EXPECT_EQ(twice.source(), "sweep.ini");
  // Still an InputError for the CLI's exit code 2.
  EXPECT_THROW(throw from_file, InputError);
}

}  // namespace
