# 8.1 over two seeds, the committed parameters against the detector's min_score at 0.2 (at 0.3
# the mustard bottle's best grasps, scored 0.24-0.29, were dropped). Run it here with
#   build/scooter-twin sweep run sweeps/isolation_min_score.yaml --jobs 2
# or on a cluster with scripts/slurm-sweep sweeps/isolation_min_score.yaml; then
#   build/scooter-twin sweep report results/sweeps/isolation_min_score
out: results/sweeps/isolation_min_score
protocols:
  isolation: {trials: 15}
seeds: [1, 2]
params:
  stack: ../params/stack.yaml
  min_score_020: min_score_020.yaml
trials_per_shard: 5
