# expect: 5:20: a camera's name 'cam\x1b]0;pwned\x07' must be 1-64 bytes of UTF-8 without control characters
duration: 10
arena: {size: [4, 4, 4]}
render:
  cameras: [{name: "cam\e]0;pwned\a", position: [1, 1, 1], look_at: [2, 2, 2]}]
