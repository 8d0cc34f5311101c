# expect: 2:11: 'duration' must be > 0 s, got -3
duration: -3
arena: {size: [4, 4, 4]}
