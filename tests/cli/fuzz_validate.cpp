// The long fuzzing run (scripts/fuzz.sh mutants): N seeded mutants of the paper scenarios, each validated
// as `hybridnav validate` does, with its wall time. Prints a summary: how many were valid, how
// many refused, the slowest, every unlocated error and every mutant over the time budget. A
// crash or a hang shows as the mutant written to CURRENT before it is validated.
//
//   fuzz_validate SOURCE_DIR COUNT SEED BUDGET_S CURRENT

#include "scenario_mutator.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iostream>

int main(int argc, char** argv) {
  if (argc != 6) {
    std::cerr << "usage: fuzz_validate SOURCE_DIR COUNT SEED BUDGET_S CURRENT\n";
    return 2;
  }
  const std::string source = argv[1];
  const long count = std::atol(argv[2]);
  const auto seed = static_cast<std::uint64_t>(std::strtoull(argv[3], nullptr, 10));
  const double budget = std::atof(argv[4]);
  const std::string current = argv[5];
  hybridnav::fuzz::ScenarioMutator mutator(hybridnav::fuzz::paper_scenarios(source), seed);
  long valid = 0, refused = 0, unlocated = 0, over_budget = 0;
  double slowest = 0.0, total = 0.0;
  std::string slowest_what;
  std::vector<double> times;
  for (long i = 0; i < count; ++i) {
    const hybridnav::fuzz::Mutant m = mutator.next();
    {
      std::ofstream cur(current, std::ios::trunc);
      cur << "# mutant " << i << ": " << m.what << "\n" << m.text;
    }
    const hybridnav::fuzz::Verdict v = hybridnav::fuzz::validate_mutant(m);
    (v.valid ? valid : refused) += 1;
    total += v.seconds;
    times.push_back(v.seconds);
    if (v.seconds > slowest) {
      slowest = v.seconds;
      slowest_what = m.what;
    }
    if (v.seconds > budget) {
      ++over_budget;
      std::cout << "OVER BUDGET " << v.seconds << " s: mutant " << i << ": " << m.what << "\n";
    }
    for (const auto& u : v.unlocated) {
      ++unlocated;
      std::cout << "UNLOCATED mutant " << i << ": " << m.what << "\n  " << u << "\n";
    }
    if ((i + 1) % 1000 == 0) std::cerr << "fuzz: " << i + 1 << " / " << count << "\n";
  }
  std::sort(times.begin(), times.end());
  const auto quantile = [&](double q) {
    return times.empty() ? 0.0 : times[static_cast<std::size_t>(q * (times.size() - 1))];
  };
  std::printf("mutants %ld (seed %llu): valid %ld, refused %ld; unlocated errors %ld; over %.1f s: %ld\n", count,
              static_cast<unsigned long long>(seed), valid, refused, unlocated, budget, over_budget);
  std::printf("wall time per mutant: median %.4f s, 99th percentile %.4f s, slowest %.3f s (%s); total %.1f s\n",
              quantile(0.5), quantile(0.99), slowest, slowest_what.c_str(), total);
  std::remove(current.c_str());
  return unlocated == 0 && over_budget == 0 ? 0 : 1;
}
