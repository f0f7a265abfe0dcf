title: 'The same settled blocks with their particles shuffled in memory (no re-sort within the timed steps):
  CPU ns per particle-step, one thread, against the cell-ordered rows above'
command: python -m bench.speed --only scaling --dashpot both --order random --sizes 10000 100000 --steps
  1000 300 --warmup-steps 200
source: results/bench/speed_order.csv
cost: about 2 min of CPU
measured:
  date: '2026-12-24'
  git_revision: 1c3a9e4
  machine: 2 vCPUs, AMD EPYC
origin: copied
pivot:
  index:
  - n_particles
  columns: scheme
  values: cpu_ns_per_particle_step
formats:
  explicit: '{:.1f}'
  implicit, dt 1e-06 s: '{:.1f}'
  implicit, dt 2.11e-05 s: '{:.1f}'
