worlds: [tiny.yaml]
grid:
  name: [alpha, beta]
  duration: [2, -3]
seeds: [1]
