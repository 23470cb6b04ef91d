# Local runs on a laptop: 2 cores, a job start costs ~8 ms with these scheduler settings.
cores: 2
scheduler: greedy
max-jobs-per-timespan: "10000/1s"
rerun-incomplete: true
keep-going: false
printshellcmds: false
show-failed-logs: true
