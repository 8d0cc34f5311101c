# expect: broken_model.yaml:3:7: 'mass' must be > 0 kg, got -0.5
duration: 10
arena: {size: [4, 4, 4]}
communities:
  - {name: a, model: models/broken_model.yaml, count: 2, start: [1, 1, 1], goal: [3, 3, 3]}
