title: 'What bounds the step at large N: one core''s stream bandwidth (numpy copy of 512 MiB) against
  the bytes of the state an explicit step touches per particle (P, force buffer, REF, the pair and touching
  lists), and the bytes per particle-step the measured CPU time would stream at that bandwidth'
command: python -m bench.memory_floor --n 10000 --steps 1000; python -m bench.memory_floor --n 1000000
  --steps 100
source: results/bench/memory_floor.csv
cost: about 4 min of CPU (the 10^6 block settled first)
measured:
  date: '2026-12-24'
  git_revision: 1c3a9e4
  machine: 2 vCPUs, AMD EPYC
origin: copied
columns:
- n_particles
- stream_gb_s
- cpu_ns_per_particle_step
- pairs_per_particle
- touching_per_particle
- state_bytes_per_particle
- implied_bytes_per_particle_step
- implied_over_state
