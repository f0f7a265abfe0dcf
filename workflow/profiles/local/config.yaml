# Local default: 2 cores, keep going past a failed pile, print shell commands.
cores: 2
keep-going: true
printshellcmds: true
rerun-triggers: [mtime, params, input, software-env, code]
