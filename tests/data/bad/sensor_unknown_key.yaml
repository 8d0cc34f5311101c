# expect: 4:62: unknown key 'rte' in a sensor; did you mean 'rate'?
duration: 1
arena: {size: [4, 4, 4]}
sensors: [{name: k, position: [2, 2, 3], look_at: [2, 2, 0], rte: 30}]
