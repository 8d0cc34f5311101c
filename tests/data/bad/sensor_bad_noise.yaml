# expect: 4:69: unknown value 'realstic' for 'noise'; did you mean 'realisti
duration: 1
arena: {size: [4, 4, 4]}
sensors: [{name: k, position: [2, 2, 3], look_at: [2, 2, 0], noise: realstic}]
