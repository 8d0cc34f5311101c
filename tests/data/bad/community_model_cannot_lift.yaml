# expect: 5:22: cannot lift itself
duration: 10
arena: {size: [4, 4, 4]}
communities:
  - {name: a, model: models/weak_model.yaml, count: 2, start: [1, 1, 1], goal: [3, 3, 3]}
