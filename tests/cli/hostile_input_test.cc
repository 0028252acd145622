// Hostile and careless inputs to the wingman binary: each gets one error line
// naming what was wrong, a non-zero exit, within seconds, and writes nothing.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/cli_support.h"

namespace wingman::testing {
namespace {

namespace fs = std::filesystem;

// Every command runs under `timeout`: a hang fails the test (exit 124) instead of stalling it.
constexpr const char* kTimeout = "timeout -s KILL 30 ";

struct Case {
  std::string args, expected;
};

void ExpectOneLineErrors(const std::vector<Case>& cases, const fs::path& out) {
  for (const Case& c : cases) {
    const Result r = RunWingman(c.args + " --out " + out.string(), kTimeout);
    EXPECT_NE(r.code, 0) << c.args;
    EXPECT_NE(r.code, 124) << c.args << ": timed out";
    EXPECT_NE(r.code, 137) << c.args << ": killed";
    EXPECT_EQ(CountLines(r.output), 1) << c.args << ": " << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.args << ": " << r.output;
    EXPECT_EQ(r.output.find("terminate called"), std::string::npos) << c.args;
  }
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "winrates.json"));
}

TEST(HostileInput, NumbersAreStrict) {
  const fs::path out = TempDir("numbers");
  ExpectOneLineErrors(
      {
          {"simulate --seed -1", "--seed: '-1' is not a non-negative base-10 integer"},
          {"simulate --seed 0x10", "'0x10' is not a non-negative base-10 integer"},
          {"simulate --seed 7x", "'7x' is not"},
          {"simulate --seed 18446744073709551616", "--seed"},
          {"simulate --time-limit 1e9", "at most 3600"},
          {"simulate --time-limit nan", "'nan' is not a finite decimal number"},
          {"simulate --time-limit 0x10", "'0x10' is not a finite decimal number"},
          {"simulate --set learner.batch_size=0x40", "expected an integer in base 10"},
          {"simulate --set learner.seed=-1", "out of range"},
          {"simulate --set flight.substep_s=inf", "expected a number in decimal notation"},
          {"eval --episodes 5x", "'5x' is not a base-10 integer"},
          {"eval --jobs 200000", "--jobs 200000: expected 0 (one per core) to 256"},
          {"eval --episodes 0", "--episodes 0: expected 1 to"},
          {"eval --time-limits 60,1e9", "up to 3600"},
          {"eval --scenarios 2v1,2v2,2v1", "--scenarios: 2v1 is listed twice"},
          {"eval --time-limits 60,180,60", "--time-limits: 60 is listed twice"},
          {"eval --seed 18446744073709551610 --episodes 100", "seed + episodes must stay below 2^64"},
      },
      out);
}

TEST(HostileInput, ALeadingZeroIsDecimalNotOctal) {
  const fs::path out = TempDir("octal");
  const Result r = RunWingman("simulate --scenario 1v1 --seed 010 --time-limit 5 --out " + out.string(), kTimeout);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(nlohmann::json::parse(Slurp(out / "summary.json"))["seed"], 10);
  fs::remove_all(out);
}

TEST(HostileInput, SpecialFilesAreRefusedNotRead) {
  const fs::path out = TempDir("files");
  const fs::path dir = TempDir("files_in");
  fs::create_directories(dir);
  const fs::path fifo = dir / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const fs::path tiny = dir / "tiny.pt";
  std::ofstream(tiny) << "not a model";
  std::vector<Case> cases = {
      {"simulate --config /dev/zero", "/dev/zero: not a regular file"},
      {"simulate --config " + fifo.string(), fifo.string() + ": not a regular file"},
      {"simulate --config " + dir.string(), "not a regular file"},
  };
#ifdef WINGMAN_WITH_TORCH  // model-flown policies need LibTorch
  cases.push_back({"simulate --red pursuit:/dev/zero", "/dev/zero: not a regular file"});
  cases.push_back({"simulate --red pursuit:" + fifo.string(), "not a regular file"});
  cases.push_back({"simulate --red pursuit:" + tiny.string(), "not a Wingman model file"});
  cases.push_back(
      {"eval --red team-paper:" + tiny.string() + "," + tiny.string() + " --episodes 2", "not a Wingman model file"});
#endif
  ExpectOneLineErrors(cases, out);
  fs::remove_all(dir);
}

TEST(HostileInput, ErrorsInsideEvalWorkersEndTheRunWithOneLine) {
  // two blues cannot be placed 9 km apart in a 10 m box: every worker's first episode throws
  const fs::path out = TempDir("workers");
  const Result r = RunWingman(
      "eval --scenarios 2v2 --time-limits 5 --episodes 4 --jobs 3 --red matrix --blue matrix "
      "--set init.vacuum_x_m=1 --set init.vacuum_y_m=1 --set init.vacuum_z_m=1 --set init.box_x_m=10 "
      "--set init.box_y_m=10 --set init.box_z_m=10 --set init.min_separation_m=9000 --out " +
          out.string(),
      kTimeout);
  EXPECT_EQ(r.output.find("terminate called"), std::string::npos) << r.output;
  EXPECT_NE(r.code, 0) << r.output;
  EXPECT_NE(r.code, 124) << "timed out";
  // progress lines may come before it (the workers race), but the error is one line, the last
  const std::size_t error = r.output.find("wingman eval: error: episode failed: 2v2 seed ");
  ASSERT_NE(error, std::string::npos) << r.output;
  EXPECT_EQ(r.output.find('\n', error), r.output.size() - 1) << r.output;
  EXPECT_NE(r.output.find("could not place a blue UAV", error), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "winrates.json"));
  fs::remove_all(out);
}

TEST(HostileInput, AnUnknownSimdKernelStopsBeforeAnyWork) {
  const fs::path out = TempDir("simd");
  const Result r = RunWingman("eval --scenarios 1v1 --episodes 1 --out " + out.string(), "WINGMAN_SIMD=sse9 ");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_EQ(r.output,
            "wingman: error: WINGMAN_SIMD: unknown SIMD kernel 'sse9'; expected one of best, scalar, avx2, avx512\n");
  EXPECT_FALSE(fs::exists(out));
  // the scalar reference is always there
  EXPECT_EQ(RunWingman("eval --scenarios 1v1 --episodes 1 --out " + out.string(), "WINGMAN_SIMD=scalar ").code, 0);
  fs::remove_all(out);
}

TEST(HostileInput, SixteenVersusSixteenWithTheTeamFinishesInSeconds) {
  // the bait allocation enumerated orderings of the free blues; now it is exact and polynomial
  const fs::path out = TempDir("large");
  for (const char* scenario : {"8v16", "16v16"}) {
#ifdef WINGMAN_WITH_TORCH
    const std::string red =
        "team-paper:" WINGMAN_SOURCE_DIR "/models/team-pursuit.pt," WINGMAN_SOURCE_DIR "/models/team-bait.pt";
#else
    const std::string red = "matrix";  // no models without LibTorch: the matrix game at the same size
#endif
    const Result r = RunWingman(
        std::string("simulate --scenario ") + scenario + " --red " + red + " --time-limit 20 --out " + out.string(),
        "timeout -s KILL 20 ");
    EXPECT_EQ(r.code, 0) << scenario << ": " << r.output;
  }
  fs::remove_all(out);
}

}  // namespace
}  // namespace wingman::testing
