title: Whole piles to rest, ours at the fast setting (onset scheme, 0.4 of the bound, 3 sweeps) against
  LIGGGHTS at its best
command: 'python -m rundir.worker --socket S & then per pile STRESSDIP_WORKER=S python -m rundir.submit
  --engine ours --scene config/scenes/paper_mono.yaml --seed N --out DIR --quiet --set particles.inertia=sphere
  --set numerics.snapshots=false --set numerics.dashpot=implicit_onset --set numerics.dashpot_sweeps=3
  --set numerics.dt_s=2.11166e-05 --set numerics.threads=2; LIGGGHTS: STRESSDIP_MPI_RANKS=2 python -m
  rundir.launch --engine liggghts --scene config/scenes/paper_mono.yaml --seed N --out DIR --quiet --set
  particles.inertia=sphere --set numerics.dt_s=1e-6 --set numerics.snapshots=false; smoke: --scene config/scenes/fast_smoke.yaml
  against --engine liggghts --scene config/scenes/smoke_mono.yaml; alternating seed by seed, whole processes'
source: the wall time of each process (/usr/bin/time)
measured:
  date: '2026-12-21'
  git_revision: d7e5f75
  machine: 2 vCPUs, Intel(R) Xeon(R) Processor, shared with other jobs
origin: recorded
