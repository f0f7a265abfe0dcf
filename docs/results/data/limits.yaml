title: What is weak, with the measurement behind each
command: the command of the page each row names
source: the tables of the page each row names
measured:
  date: '2026-12-25'
  git_revision: 3d65b60
  machine: 2 vCPUs, AMD EPYC, shared with other jobs
origin: recorded
