title: 'The parts of a fresh smoke pile''s start-up: each part''s CPU in a fresh process (bench/startup_stages.py)
  against the same part of the warm pile (ms of CPU, medians of 7)'
command: python -m bench.startup --breakdown --bytecode --repeat 7 --compare OTHER_CHECKOUT
source: results/bench/startup_parts.csv
measured:
  date: '2026-12-24'
  git_revision: b6ae143
  machine: 2 vCPUs, AMD EPYC, shared (load 5)
origin: copied
