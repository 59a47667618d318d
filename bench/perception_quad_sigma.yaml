# config/perception.yaml with the detector's Gaussian pre-filter (bench/stage_bench --perception,
# eval_perception --quad-sigma 0.8): what docs/perf.md measures against the default on noisy frames.
detector:
  quad_sigma: 0.8
