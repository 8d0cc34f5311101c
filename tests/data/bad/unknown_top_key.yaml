# expect: 3:1: unknown key 'durration' in the world; did you mean 'duration'?
arena: {size: [4, 4, 4]}
durration: 10
