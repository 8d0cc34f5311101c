# expect: 5:12: a community's name 'abc\xe2\x80\xaefdp.exe' must be 1-64 bytes of UTF-8 without control characters, '/' or '\', and not '.' or '..' (see 'Names' in docs/world-format.md): it contains a control character at byte 4
duration: 10
arena: {size: [4, 4, 4]}
communities:
  - {name: "abc\u202Efdp.exe", model: crazyflie2, count: 1, start: [1, 1, 1], goal: [3, 3, 3]}
