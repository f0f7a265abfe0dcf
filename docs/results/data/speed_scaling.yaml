title: 'Cost per particle-step of our engine against N: CPU ns of the timed steps on the settled block
  (one thread, cell order), each scheme from the same settled state; measured beside other jobs (load
  4-6 on 2 cores: the caches shared), so the large-N rows carry their neighbours'' memory traffic too'
command: python -m bench.speed --only scaling --dashpot both --sizes 1000 10000 100000 1000000 --steps
  4000 1000 300 100 --warmup-steps 200
source: results/bench/speed.csv
cost: about 6 min of CPU (the 10^6 block settled for 0.05 s first)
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
