# expect: 4:51: a sensor's look_at must differ from its position
duration: 1
arena: {size: [4, 4, 4]}
sensors: [{name: k, position: [2, 2, 3], look_at: [2, 2, 3]}]
