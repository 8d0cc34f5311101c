# expect: 4:31: a sensor must be inside the arena (0, 0, 0) .. [4, 4, 4], go
duration: 1
arena: {size: [4, 4, 4]}
sensors: [{name: k, position: [2, 2, 5], look_at: [2, 2, 0]}]
