# expect: 4:51: a sensor's look_at must lie within the arena grown by its largest side
duration: 1
arena: {size: [4, 4, 4]}
sensors: [{name: s, position: [2, 2, 3], look_at: [1e308, -1e308, 0]}]
