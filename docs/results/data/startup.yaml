title: 'What a fresh pile process costs beyond the pile: fast_smoke as a fresh rundir.launch against the
  same pile in a warm process, alternating (CPU seconds, medians of 7; the other checkout''s start-up
  against this code''s warm pile)'
command: python -m bench.startup --breakdown --bytecode --repeat 7 --compare OTHER_CHECKOUT
source: the command's printed table
measured:
  date: '2026-12-24'
  git_revision: b6ae143
  machine: 2 vCPUs, AMD EPYC, shared (load 5)
origin: recorded
