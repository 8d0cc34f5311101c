# expect: 4:78: 'vehicle_slice' must be in [0.8, 4] m, got 0.5
duration: 1
arena: {size: [4, 4, 4]}
sensors: [{name: k, position: [2, 2, 3], look_at: [2, 2, 0], vehicle_slice: [0.5, 2.0]}]
