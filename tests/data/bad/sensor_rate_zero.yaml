# expect: 4:68: 'rate' must be in (0, 120] Hz, got 0
duration: 1
arena: {size: [4, 4, 4]}
sensors: [{name: k, position: [2, 2, 3], look_at: [2, 2, 0], rate: 0}]
