#pragma once
// The statistics of a run's attempts (DESIGN §5): rates with 95% Wilson intervals, the paper's
// Detect SR and Grasp SR, tasks and Task SR for the in-situ protocols, and the cluster-robust
// variance of a rate whose attempts come in chained groups.

#include <string>
#include <vector>

#include "scooter/experiment/attempt_line.hpp"

namespace scooter::experiment {

/// A rate with its 95% Wilson score interval.
struct Rate {
  int successes = 0, trials = 0;
  double value() const { return trials ? static_cast<double>(successes) / trials : 0; }
  double low() const;
  double high() const;
};

/// "92.3% (96/104) [87.0, 95.6]": the rate, its counts and its interval in percent.
std::string percent(const Rate& r);

/// The paper's two rates: Detect SR over all attempts, Grasp SR over the detected ones.
struct Rates {
  Rate detect, grasp;
};
void tally(Rates& r, const AttemptLine& a);
/// Over the attempts of `mode` (8.4's "auto" or "manual"; empty: all).
Rates rates(const std::vector<AttemptLine>& attempts, const std::string& mode = "");

/// Attempts of `mode` whose failure is `failure`, over that mode's attempts.
Rate failureRate(const std::vector<AttemptLine>& attempts, const std::string& mode,
                 const std::string& failure);

/// Tasks (one object each) of an 8.2 or 8.3 run: their attempts, in (trial, task) order.
std::vector<std::vector<const AttemptLine*>> tasks(const std::vector<AttemptLine>& attempts);
/// Task SR: a task succeeds by its last line's verdict (8.3: a pick that held is not yet a task
/// done), or, where no line gives one, when any attempt put the object in the basket.
Rate taskRate(const std::vector<AttemptLine>& attempts);

/// Per group of chained attempts (8.2's and 8.3's tasks): one rate's successes and trials.
using Clusters = std::vector<Rate>;
/// Detect SR's and Grasp SR's counts per task.
std::pair<Clusters, Clusters> perTask(const std::vector<AttemptLine>& attempts);
/// The variance of a rate's estimate sum(y) / sum(n) over clusters of attempts: the
/// cluster-robust (sandwich) form k / (k - 1) * sum (y_i - p n_i)^2 / N^2; one attempt per
/// cluster gives the binomial p (1 - p) / N back, up to k / (k - 1).
double clusteredVariance(const Clusters& clusters);

}  // namespace scooter::experiment
