# expect: 2:7: 'a\x00b' must be a single safe file name (it names the output folder out/<name>/): it contains a NUL byte
name: "a\0b"
duration: 1
arena: {size: [4, 4, 4]}
