title: What numba's cache load of each jitted function costs at its first call in a fresh smoke pile,
  in the order of the first calls (ms of CPU, medians of 7)
command: python -m bench.startup --breakdown --bytecode --repeat 7 --compare OTHER_CHECKOUT
source: results/bench/startup_loads.csv
measured:
  date: '2026-12-24'
  git_revision: b6ae143
  machine: 2 vCPUs, AMD EPYC, shared (load 5)
origin: copied
