#pragma once
// Shared by the modules that plan with OMPL (the arm's joint planner, the twin's driving routes):
// uniform sampling of a real vector space from our own seeded generator. OMPL's samplers draw
// from a process-wide seed sequence, which would tie a path to whatever planned before it (and,
// with trials on several threads, to their timing). Included only by .cpp files.

#include <ompl/base/StateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <algorithm>
#include <cstdint>
#include <random>

namespace scooter::ompl_seeded {

class SeededSampler : public ompl::base::StateSampler {
 public:
  SeededSampler(const ompl::base::StateSpace* space, std::uint64_t seed)
      : ompl::base::StateSampler(space), gen_(seed) {}

  void sampleUniform(ompl::base::State* state) override {
    const auto& b = bounds();
    auto* v = values(state);
    for (std::size_t i = 0; i < b.low.size(); ++i)
      v[i] = std::uniform_real_distribution<double>(b.low[i], b.high[i])(gen_);
  }
  void sampleUniformNear(ompl::base::State* state, const ompl::base::State* near,
                         double distance) override {
    const auto& b = bounds();
    auto* v = values(state);
    const double* n = near->as<ompl::base::RealVectorStateSpace::StateType>()->values;
    for (std::size_t i = 0; i < b.low.size(); ++i)
      v[i] = std::uniform_real_distribution<double>(std::max(b.low[i], n[i] - distance),
                                                    std::min(b.high[i], n[i] + distance))(gen_);
  }
  void sampleGaussian(ompl::base::State* state, const ompl::base::State* mean,
                      double stddev) override {
    const auto& b = bounds();
    auto* v = values(state);
    const double* m = mean->as<ompl::base::RealVectorStateSpace::StateType>()->values;
    for (std::size_t i = 0; i < b.low.size(); ++i)
      v[i] = std::clamp(std::normal_distribution<double>(m[i], stddev)(gen_), b.low[i], b.high[i]);
  }

 private:
  const ompl::base::RealVectorBounds& bounds() const {
    return space_->as<ompl::base::RealVectorStateSpace>()->getBounds();
  }
  static double* values(ompl::base::State* s) {
    return s->as<ompl::base::RealVectorStateSpace::StateType>()->values;
  }

  std::mt19937_64 gen_;
};

}  // namespace scooter::ompl_seeded
