# expect: not_a_model.txt:1:1: must be a map of keys, got a single value
duration: 1
arena: {size: [4, 4, 4]}
communities:
  - {name: a, model: models/not_a_model.txt, count: 1, start: [1, 1, 1], goal: [3, 3, 3]}
