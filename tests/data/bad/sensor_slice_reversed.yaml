# expect: 4:78: 'obstacle_slice' must be [near, far] with near < far
duration: 1
arena: {size: [4, 4, 4]}
sensors: [{name: k, position: [2, 2, 3], look_at: [2, 2, 0], obstacle_slice: [2.0, 2.0]}]
