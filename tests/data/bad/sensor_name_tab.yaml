# expect: 4:18: a sensor's name 'a\x09b' must be 1-64 bytes of UTF-8 without control characters
duration: 1
arena: {size: [4, 4, 4]}
sensors: [{name: "a\tb", position: [2, 2, 3], look_at: [2, 2, 0]}]
