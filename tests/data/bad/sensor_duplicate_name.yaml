# expect: 5:18: duplicate sensor name 'k'
duration: 1
arena: {size: [4, 4, 4]}
sensors: [{name: k, position: [2, 2, 3], look_at: [2, 2, 0]},
          {name: k, position: [1, 2, 3], look_at: [1, 2, 0]}]
