# expect: 2:7: the world's name 'w\x1b[2J' must be 1-64 bytes of UTF-8 without control characters
name: "w\e[2J"
duration: 1
arena: {size: [4, 4, 4]}
