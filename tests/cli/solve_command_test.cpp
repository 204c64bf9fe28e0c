// The CLI as a user runs it: exit codes, the JSON summary and the CSV.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <sys/wait.h>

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

TEST(SolveCommand, NonConvergenceExitsOne) {
  EXPECT_EQ(RunCli("solve --nodes 25 --max-iter 3"), 1);
}

}  // namespace
