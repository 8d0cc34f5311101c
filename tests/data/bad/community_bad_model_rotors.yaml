# expect: broken_model.yaml:7:3: a model needs 3 to 8 rotors, got 2
duration: 10
arena: {size: [4, 4, 4]}
communities:
  - {name: a, model: models/broken_model.yaml, count: 2, start: [1, 1, 1], goal: [3, 3, 3]}
