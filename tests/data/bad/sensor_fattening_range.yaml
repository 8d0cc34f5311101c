# expect: 4:81: 'edge_fattening_px' must be in [0, 2], got 3
duration: 1
arena: {size: [4, 4, 4]}
sensors: [{name: k, position: [2, 2, 3], look_at: [2, 2, 0], edge_fattening_px: 3}]
