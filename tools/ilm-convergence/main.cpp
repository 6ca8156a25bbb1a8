// ilm-convergence: how often ILM and the ICP baseline converge to the true pose from a wrong
// guess (paper, "ILM vs ICP"), for each matching mode and guess offset. Noiseless frames from
// random poses on the AdultSize field seeing at least 4 landmarks; guess offset uniform in
// +-OFFSET per axis and +-0.5 rad; 8 iterations; outlier dropping off (it is not part of the
// comparison). Deterministic for a given --seed.
//
//   ilm-convergence [--trials N] [--seed S]
#include <CLI/CLI.hpp>
#include <iostream>
#include <random>

#include "ilm/core/estimation/iterative_solver.hpp"
#include "ilm/sim/camera.hpp"

int main(int argc, char** argv) {
  using namespace ilm;
  CLI::App app{"Convergence rate of ILM and ICP from wrong initial guesses."};
  int trials = 1000;
  unsigned seed = 5;
  app.add_option("--trials", trials, "frames per cell")->check(CLI::Range(1, 1000000));
  app.add_option("--seed", seed, "random seed");
  CLI11_PARSE(app, argc, argv);

  const FieldMap map = FieldMap::from_dimensions(FieldDimensions::adult_size());
  sim::DetectionNoise noiseless;
  noiseless.position_noise = 0.0;
  std::cout << "| matching | guess offset | ILM converged | ICP converged |\n|---|---|---|---|\n";
  const std::pair<MatchingMode, const char*> modes[] = {{MatchingMode::Separate, "separate"},
                                                        {MatchingMode::Identical, "identical"},
                                                        {MatchingMode::Both, "both"}};
  for (const auto& [mode, name] : modes) {
    IlmConfig ilm_config;
    ilm_config.max_iterations = 8;
    ilm_config.outliers.enabled = false;
    ilm_config.matching = mode;
    IlmConfig icp_config = ilm_config;
    icp_config.association = Association::NearestNeighbour;
    IterativeSolver ilm(map, ilm_config), icp(map, icp_config);
    for (const double offset : {1.0, 2.0, 3.0}) {
      std::mt19937 rng(seed);
      std::uniform_real_distribution<double> ux(-6.5, 6.5), uy(-4.0, 4.0), ut(-M_PI, M_PI);
      std::uniform_real_distribution<double> shift(-offset, offset), turn(-0.5, 0.5);
      int ilm_ok = 0, icp_ok = 0;
      for (int k = 0; k < trials; ++k) {
        Pose2 truth;
        std::vector<Observation> frame;
        do {
          truth = {ux(rng), uy(rng), ut(rng)};
          frame = sim::observations_of(sim::observe(map, truth, {}, noiseless, rng));
        } while (frame.size() < 4);
        const Pose2 guess{truth.x + shift(rng), truth.y + shift(rng), wrap_angle(truth.theta + turn(rng))};
        ilm_ok += position_distance(ilm.solve(frame, guess).pose, truth) < 1e-6 ? 1 : 0;
        icp_ok += position_distance(icp.solve(frame, guess).pose, truth) < 1e-6 ? 1 : 0;
      }
      std::cout << "| " << name << " | +-" << offset << " m | " << 100.0 * ilm_ok / trials << " % | "
                << 100.0 * icp_ok / trials << " % |\n";
    }
  }
  return 0;
}
