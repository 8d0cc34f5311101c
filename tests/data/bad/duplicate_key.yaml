# expect: 4:1: duplicate key 'duration'
duration: 10
arena: {size: [4, 4, 4]}
duration: 20
