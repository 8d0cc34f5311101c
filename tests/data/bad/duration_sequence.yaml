# expect: 2:11: expected a number for 'duration', got a sequence
duration: [1, 2]
arena: {size: [4, 4, 4]}
