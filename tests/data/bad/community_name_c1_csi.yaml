# expect: 5:12: a community's name 'a\xc2\x9b2J' must be 1-64 bytes of UTF-8 without control characters, '/' or '\', and not '.' or '..' (see 'Names' in docs/world-format.md): it contains a control character at byte 2
duration: 10
arena: {size: [4, 4, 4]}
communities:
  - {name: "a\u009b2J", model: crazyflie2, count: 1, start: [1, 1, 1], goal: [3, 3, 3]}
