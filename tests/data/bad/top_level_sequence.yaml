# expect: 2:1: must be a map of keys, got a sequence
- duration: 10
- arena: {size: [1, 1, 1]}
