# expect: 2:7: expected a non-negative integer for 'seed', got '-1'
seed: -1
duration: 10
arena: {size: [4, 4, 4]}
