# expect: 2:1: missing required key 'duration' in the world
arena: {size: [4, 4, 4]}
