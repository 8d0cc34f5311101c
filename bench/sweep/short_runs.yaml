# make bench: the local backend's throughput. 20 short runs (about 0.12 s each) of one small
# world; tools/bench-sweep.sh runs it with --jobs 1 and --jobs 2 (target: >= 1.8x).
worlds: [short_world.yaml]
seeds: {from: 1, to: 20}
metrics: [success, path_ratio]
