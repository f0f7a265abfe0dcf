title: 'The engine''s speed goals, whole processes alternating seed by seed: ours at the fast setting
  (onset scheme, 0.4 of its bound, 3 sweeps, one thread) as a fresh rundir.launch, LIGGGHTS at its reference
  dt as a fresh rundir.launch; medians of the settled piles; met or not by the CPU ratio'
command: python -m bench.goals --only smoke paper large5000 --ranks 1; python -m bench.goals --only large1e5
  --liggghts-window-s 0.005; python -m bench.goals --summary-of GOALS_CSV...
source: results/bench/goals_summary.csv
cost: about 40 min of CPU (LIGGGHTS' paper piles 144-192 s each, ours' 10^5 pile 684 s); the 10^5 row
  of ours transcribed from the command's printed row (the run stopped at LIGGGHTS' refusal before writing
  its table)
measured:
  date: '2026-12-24'
  git_revision: 571d86b
  machine: 2 vCPUs, AMD EPYC
origin: copied
columns:
- goal
- measure
- ours_settled
- ours_wall_s
- ours_cpu_s
- liggghts_ranks
- liggghts_settled
- liggghts_wall_s
- liggghts_cpu_s
- ratio_wall
- ratio_cpu
- goal_value
- met
formats:
  ours_wall_s: '{:.2f}'
  ours_cpu_s: '{:.2f}'
  liggghts_wall_s: '{:.1f}'
  liggghts_cpu_s: '{:.1f}'
  ratio_wall: '{:.1f}'
  ratio_cpu: '{:.1f}'
  goal_value: '{:g}'
