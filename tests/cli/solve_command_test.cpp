// The CLI as a user runs it: exit codes, the JSON summary and the CSV.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <sys/wait.h>

#include "results_schema/results_reader.hpp"

namespace {

int RunCli(const std::string& args) {
  const std::string cmd = std::string(CAVOPT_BINARY) + " " + args + " > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::filesystem::path TempDir() {
  auto d = std::filesystem::temp_directory_path() / ("cavopt_cli_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

TEST(SolveCommand, WritesJsonAndCsvAndExitsZeroOnConvergence) {
  const auto dir = TempDir();
  const auto json_path = dir / "s.json", csv_path = dir / "s.csv";
  ASSERT_EQ(RunCli("solve --nodes 30 --verify --verify-step 0.01 --json " + json_path.string() +
                " --csv " + csv_path.string()),
            0);
  std::ifstream jf(json_path);
  const nlohmann::json j = nlohmann::json::parse(jf);
  for (const char* key : {"converged", "status", "cost_J", "term1", "term2", "term3", "tf_s",
                          "alpha_max_deg", "heat_load_mj_m2", "max_crosstrack_km", "max_q_kpa",
                          "max_accel_g", "iterations", "solve_seconds", "max_violation",
                          "e_pos_m", "e_speed_mps"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_EQ(j["nodes"].get<int>(), 30);
  EXPECT_LE(j["max_violation"].get<double>(), 1e-6);
  EXPECT_NEAR(j["parameters"]["q_min_kpa"].get<double>(), 11.97, 1e-12);
  EXPECT_TRUE(j["parameters"]["heat_load_max_mj_m2"].is_null());

  std::ifstream cf(csv_path);
  std::string header, line;
  std::getline(cf, header);
  EXPECT_EQ(header.rfind("t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,alpha_deg,sigma_deg,u_alpha_deg_s,u_sigma_deg_s,altitude_km", 0), 0u);
  int rows = 0;
  std::string last;
  while (std::getline(cf, line)) {
    ++rows;
    last = line;
  }
  EXPECT_EQ(rows, 30);
  // The last row's time is tf, altitude ~0 (the target is 0.256 m above Re).
  std::stringstream ss(last);
  std::string cell;
  std::getline(ss, cell, ',');
  EXPECT_NEAR(std::stod(cell), j["tf_s"].get<double>(), 1e-9);
  std::filesystem::remove_all(dir);
}

TEST(SolveCommand, BadArgumentsExitTwo) {
  EXPECT_EQ(RunCli("solve --nodes 2"), 2);
  EXPECT_EQ(RunCli("solve --k1 -3"), 2);
  EXPECT_EQ(RunCli("solve --q-min-kpa 500"), 2);  // above the entry dynamic pressure
  EXPECT_EQ(RunCli("frobnicate"), 2);
}

// --starts: each guess start solved and recorded; the answer is the best.
// (q_min = 23.94 kPa at M = 30 has several optima: the guess finds one,
// low_late a lower one, measured.)
TEST(SolveCommand, SeveralStartsKeepTheBestConvergedOne) {
  const auto dir = TempDir() / "starts";
  std::filesystem::create_directories(dir);
  const auto db = dir / "s.db", json_path = dir / "s.json";
  ASSERT_EQ(RunCli("solve --nodes 30 --q-min-kpa 23.94 --starts guess,low_late --db " + db.string() +
                   " --json " + json_path.string()),
            0);
  std::ifstream jf(json_path);
  const double json_J = nlohmann::json::parse(jf)["cost_J"].get<double>();
  const cavopt::ResultsReader r(db.string());
  const auto attempts = r.Attempts();
  ASSERT_EQ(attempts.size(), 2u);
  EXPECT_EQ(attempts[0].start, "guess");
  EXPECT_EQ(attempts[1].start, "low_late");
  double best = 1e300;
  for (const auto& a : attempts) {
    ASSERT_TRUE(a.converged && a.cost_J);
    best = std::min(best, *a.cost_J);
  }
  const auto sol = r.Solution(attempts[0].job_id);
  ASSERT_TRUE(sol && sol->converged);
  EXPECT_EQ(sol->metrics.cost_J, best);
  EXPECT_EQ(json_J, best);
  EXPECT_LE(sol->max_violation, 1e-6);
  EXPECT_GE(sol->metrics.min_q_kpa, 23.94 - 1e-6);
  EXPECT_EQ(RunCli("solve --nodes 30 --starts guess,mirror"), 2);  // not a start
  std::filesystem::remove_all(dir);
}

TEST(SolveCommand, NonConvergenceExitsOne) {
  EXPECT_EQ(RunCli("solve --nodes 25 --max-iter 3"), 1);
}

// Issue 32 item 6: `--mesh adaptive` alone starts from 81 nodes in 10
// segments (no refinement pass allowed here: the final mesh is the start).
TEST(SolveCommand, AdaptiveMeshWithoutSizesStartsFromEightyOneNodesInTenSegments) {
  const auto dir = TempDir();
  const auto json_path = dir / "start.json";
  RunCli("solve --mesh adaptive --mesh-max-passes 0 --json " + json_path.string());
  std::ifstream jf(json_path);
  const nlohmann::json j = nlohmann::json::parse(jf);
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_EQ(j["nodes"].get<int>(), 81);
  EXPECT_EQ(j["mesh"]["segments"].size(), 10u);
  EXPECT_EQ(j["stages"].back()["linear_solver"].get<std::string>(), "cavopt");  // ours there
  std::filesystem::remove_all(dir);
}

// A converged solve on an adaptive mesh whose estimate stays above the
// tolerance (no refinement pass allowed) is not an answer: exit 1, and the
// JSON says why.
TEST(SolveCommand, AdaptiveMeshAboveItsToleranceExitsOne) {
  const auto dir = TempDir();
  const auto json_path = dir / "unmet.json";
  EXPECT_EQ(RunCli("solve --mesh adaptive --nodes 30 --segments 3 --mesh-tolerance 1e-12"
                   " --mesh-max-passes 0 --json " + json_path.string()),
            1);
  std::ifstream jf(json_path);
  const nlohmann::json j = nlohmann::json::parse(jf);
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_FALSE(j["mesh_tolerance_met"].get<bool>());
  EXPECT_GT(j["mesh_max_error"].get<double>(), 1e-12);
  std::filesystem::remove_all(dir);
}

}  // namespace
