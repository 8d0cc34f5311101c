# expect: 2:7: the world's name 'a\x00b' must be 1-64 bytes of UTF-8 without control characters, '/' or '\', and not '.' or '..' (see 'Names' in docs/world-format.md): it contains a NUL byte at byte 2
name: "a\0b"
duration: 1
arena: {size: [4, 4, 4]}
