# expect: 5:12: a community's name 'a\x00b' must be 1-64 bytes of UTF-8 without control characters, '/' or '\', and not '.' or '..' (see 'Names' in docs/world-format.md): it contains a NUL byte at byte 2
duration: 10
arena: {size: [4, 4, 4]}
communities:
  - {name: "a\0b", model: crazyflie2, count: 1, start: [1, 1, 1], goal: [3, 3, 3]}
